"""The benchmark's metrics (see docs/benchmark.md). s = the input's mean NN spacing."""

import numpy as np
from scipy.spatial import cKDTree


# ---------------------------------------------------------------- colour
def srgb_to_lab(rgb):
    """sRGB in [0,1] -> linear -> XYZ (D65) -> CIELAB."""
    c = np.asarray(rgb, np.float64)
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    m = np.array([[0.4124564, 0.3575761, 0.1804375],
                  [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    xyz = lin @ m.T / np.array([0.95047, 1.0, 1.08883])
    e = 216 / 24389
    f = np.where(xyz > e, np.cbrt(xyz), (24389 / 27 * xyz + 16) / 116)
    return np.stack([116 * f[:, 1] - 16, 500 * (f[:, 0] - f[:, 1]), 200 * (f[:, 1] - f[:, 2])], 1)


def delta_e76(rgb_a, rgb_b):
    return np.linalg.norm(srgb_to_lab(rgb_a) - srgb_to_lab(rgb_b), axis=1)


# ---------------------------------------------------------------- detection
def match_holes(true_holes, det_holes, minor=()):
    """One-to-one matching: a detected centre within half a true hole's radius of its centre,
    closest pairs first. Detections on a minor (unscored) real hole are ignored."""
    pairs = []
    for i, t in enumerate(true_holes):
        for j, d in enumerate(det_holes):
            dist = np.linalg.norm(np.asarray(t["center"]) - np.asarray(d["center"]))
            if dist < 0.5 * t["radius"]:
                pairs.append((dist, i, j))
    pairs.sort()
    ti, dj, matches = set(), set(), []
    for dist, i, j in pairs:
        if i not in ti and j not in dj:
            ti.add(i), dj.add(j)
            matches.append((i, j, dist))
    ignored = set()
    for j, d in enumerate(det_holes):
        if j in dj:
            continue
        for m in minor:
            if np.linalg.norm(np.asarray(m["center"]) - np.asarray(d["center"])) < max(
                    m["radius"], 0.0) + 0.5 * max(d["radius"], 0.0):
                ignored.add(j)
                break
    return matches, ignored


def detection_metrics(truth, det, xyz):
    """truth: truth.json dict; det: holes.json dict; xyz: input points."""
    s = truth["spacing"]
    th, dh = truth["holes"], det.get("holes", [])
    matches, ignored = match_holes(th, dh, truth.get("minor_holes", []))
    scored = len(dh) - len(ignored)
    out = {"true_holes": len(th), "detected": len(dh), "matched": len(matches),
           "ignored_minor": len(ignored), "false_positives": scored - len(matches),
           "recall": len(matches) / len(th) if th else None,
           "precision": (len(matches) / scored if scored else (1.0 if not th else None))}
    rim = np.array(sorted({i for h in th + truth.get("minor_holes", []) for i in h["rim"]}), int)
    dpts = np.array(sorted({i for j, h in enumerate(dh) if j not in ignored
                            for i in h.get("boundary", [])}), int)
    if len(dpts) and len(rim):
        out["boundary_precision"] = float(
            np.mean(cKDTree(xyz[rim]).query(xyz[dpts])[0] <= 2 * s))
    elif len(dpts):
        out["boundary_precision"] = 0.0
    else:
        out["boundary_precision"] = None if not len(rim) else None
    strue = np.array(sorted({i for h in th for i in h["rim"]}), int)
    if len(strue):
        out["boundary_recall"] = (float(np.mean(cKDTree(xyz[dpts]).query(xyz[strue])[0] <= 2 * s))
                                  if len(dpts) else 0.0)
    else:
        out["boundary_recall"] = None
    tb = np.asarray(truth.get("border_rim", []), int)
    db = np.asarray(det.get("border", []), int)
    if len(tb):
        out["border_recall"] = (float(np.mean(cKDTree(xyz[db]).query(xyz[tb])[0] <= 2 * s))
                                if len(db) else 0.0)
    out["per_hole"] = [{"true_id": th[i]["id"], "det_id": dh[j].get("id", j),
                        "centre_error_over_r": float(dist / th[i]["radius"])}
                       for i, j, dist in matches]
    return out


# ---------------------------------------------------------------- fill
def surface_variation(points, queries, k=16):
    """lambda0 / (lambda0+lambda1+lambda2) of the k nearest points of `points` to each query."""
    if len(queries) == 0:
        return np.zeros(0)
    _, idx = cKDTree(points).query(queries, k=min(k, len(points)))
    nb = points[idx]
    nb = nb - nb.mean(1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", nb, nb)
    ev = np.linalg.eigvalsh(cov)
    return ev[:, 0] / np.maximum(ev.sum(1), 1e-300)


def areal_density(points, kd, queries, k=8):
    """Median of k / (π d_k²) over the queries (points of `points`, self skipped): points per
    unit area of the surface around them, whatever the sampling's pattern."""
    if len(queries) == 0:
        return None
    dk = kd.query(queries, k=k + 1)[0][:, -1]
    return float(np.median(k / (np.pi * np.maximum(dk, 1e-300) ** 2)))


def _plane_step(query, ref_pts, ref_kd, k=8, skip_self=False):
    """|distance| of each query to the PCA plane of its k nearest reference points."""
    kk = k + 1 if skip_self else k
    _, idx = ref_kd.query(query, k=kk)
    if skip_self:
        idx = idx[:, 1:]
    nb = ref_pts[idx]
    c = nb.mean(1)
    d = nb - c[:, None]
    _, vec = np.linalg.eigh(np.einsum("nki,nkj->nij", d, d))
    nrm = vec[:, :, 0]
    return np.abs(np.sum((query - c) * nrm, 1))


def _colour_step(query_rgb, query_xyz, ref_rgb, ref_kd, k=4, skip_self=False):
    kk = k + 1 if skip_self else k
    _, idx = ref_kd.query(query_xyz, k=kk)
    if skip_self:
        idx = idx[:, 1:]
    return delta_e76(query_rgb, ref_rgb[idx].mean(1))


class FillContext:
    """Everything about one case the fill metrics need, built once per case."""

    def __init__(self, truth, npz, in_xyz, in_rgb):
        self.truth, self.s = truth, truth["spacing"]
        self.in_xyz, self.in_rgb = in_xyz, in_rgb
        self.in_kd = cKDTree(in_xyz)
        self.in_nn_median = float(np.median(self.in_kd.query(in_xyz, k=2)[0][:, 1]))
        self.rem_xyz, self.rem_hole = npz["removed_xyz"], npz["removed_hole"]
        self.rem_noisy = npz["removed_xyz_noisy"]
        self.rem_rgb = npz["removed_rgb"] if len(npz["removed_rgb"]) else None
        self.full_xyz = npz["full_xyz"]
        # Point-to-triangle distance in numpy: Open3D 0.16's RaycastingScene.compute_distance
        # (Debian build) aborts on an Eigen assertion on the dragon's mesh; on the bunny both
        # agree to 4e-8.
        self.mesh_xyz, self.mesh_faces = npz["mesh_xyz"], npz["mesh_faces"]
        self.tri_tree = cKDTree(self.mesh_xyz[self.mesh_faces].mean(1))
        # Reference levels among input points at the true rims (seam) and of the removed truth
        # (detail), per hole.
        self.ref = {}
        self.truth_xyz = np.concatenate([in_xyz, self.rem_noisy]) if len(self.rem_noisy) else in_xyz
        self.truth_kd = cKDTree(self.truth_xyz)
        for h in truth["holes"]:
            rim = np.asarray(h["rim"], int)
            sel = self.rem_hole == h["id"]
            r = {"detail": float(surface_variation(self.full_xyz, self.rem_noisy[sel]).mean())}
            if len(rim) >= 3:
                r["seam_pos"] = float(_plane_step(in_xyz[rim], in_xyz, self.in_kd,
                                                  skip_self=True).mean() / self.s)
            # The same measure as the fill's seam, taken on the removed true points (as scanned,
            # with the case's noise) within 2 s of an input point: what a perfect fill scores.
            # New points up to 2 s inside the rim see a one-sided neighbourhood, farther away
            # than a rim point's own neighbours, so curvature alone makes their step larger
            # than the input rim's.
            near = self.in_kd.query(self.rem_noisy[sel])[0] <= 2 * self.s
            if near.any():
                r["seam_truth"] = float(_plane_step(self.rem_noisy[sel][near], in_xyz,
                                                    self.in_kd).mean() / self.s)
                if in_rgb is not None:
                    r["seam_col"] = float(_colour_step(in_rgb[rim], in_xyz[rim], in_rgb,
                                                       self.in_kd, skip_self=True).mean())
            # Two-sided step (seam2): the same points against the whole cloud around them, the
            # removed truth in place, so a perfect fill scores the surface's own level; the input
            # level: input points 2-4 s outside the hole against their input neighbours.
            if near.any():
                r["seam2_truth"] = float(_plane_step(self.rem_noisy[sel][near], self.truth_xyz,
                                                     self.truth_kd, skip_self=True).mean() / self.s)
            d_in = cKDTree(self.rem_noisy[sel]).query(in_xyz)[0] if sel.any() else None
            ring = (d_in > 2 * self.s) & (d_in <= 4 * self.s) if d_in is not None else None
            if ring is not None and ring.sum() >= 3:
                r["seam2_input"] = float(_plane_step(in_xyz[ring], in_xyz, self.in_kd,
                                                     skip_self=True).mean() / self.s)
            self.ref[h["id"]] = r
        self.detail_all = float(surface_variation(self.full_xyz, self.rem_noisy).mean()) \
            if len(self.rem_noisy) else None

    def distance_to_truth(self, pts):
        if len(pts) == 0:
            return np.zeros(0)
        return mesh_distance(self.mesh_xyz, self.mesh_faces, pts, tree=self.tri_tree)


def true_hole_of(truth, xyz, reach=1.5):
    """For each point, the id of the true hole it lies in: the one of least distance to its centre
    over its radius, when that is at most `reach`; -1 elsewhere."""
    holes = truth["holes"]
    if not holes or len(xyz) == 0:
        return np.full(len(xyz), -1, np.int64)
    c = np.array([h["center"] for h in holes], float)
    r = np.array([h["radius"] for h in holes], float)
    rel = np.linalg.norm(xyz[:, None, :] - c[None, :, :], axis=2) / r[None, :]
    best = rel.argmin(1)
    ids = np.array([h["id"] for h in holes], np.int64)[best]
    return np.where(rel[np.arange(len(xyz)), best] <= reach, ids, -1)


def in_source_hole(truth, xyz, reach=1.5):
    """For each point, whether it lies within `reach` radii of the centre of one of the holes the
    case's source had before its holes were punched (truth["source_holes"])."""
    holes = truth.get("source_holes", [])
    inside = np.zeros(len(xyz), bool)
    for h in holes:
        inside |= np.linalg.norm(xyz - np.asarray(h["center"]), axis=1) <= reach * h["radius"]
    return inside


def fill_metrics(ctx, new_xyz, new_rgb, new_hole, geometry=True):
    """Per-hole and pooled fill metrics of one method's new points (positions, colours or None,
    hole ids). geometry=False for the colour baselines (oracle positions)."""
    s = ctx.s
    out_xyz = np.concatenate([ctx.in_xyz, new_xyz]) if len(new_xyz) else ctx.in_xyz
    out_kd = cKDTree(out_xyz)
    out_rgb = None
    if new_rgb is not None and ctx.in_rgb is not None and ctx.rem_rgb is not None:
        out_rgb = np.concatenate([ctx.in_rgb, new_rgb]) if len(new_xyz) else ctx.in_rgb
    rows = []
    for h in ctx.truth["holes"] + [None]:
        if h is None:
            sel_new = np.ones(len(new_xyz), bool)
            sel_rem = np.ones(len(ctx.rem_xyz), bool)
            hid, ref = "all", None
        else:
            hid = h["id"]
            sel_new, sel_rem = new_hole == hid, ctx.rem_hole == hid
            ref = ctx.ref[hid]
        q, rem = new_xyz[sel_new], ctx.rem_xyz[sel_rem]
        r = {"hole": hid, "new_points": int(len(q)), "removed_points": int(len(rem))}
        if geometry:
            r["coverage_miss"] = float(np.mean(out_kd.query(rem)[0] > 1.5 * s)) if len(rem) else None
        # Truth-side ΔE: every removed true point against the colour of the output point nearest
        # it, new or input. A region left open is scored by the rim colour beside it, so unlike
        # the mean over new points this cannot be lowered by not covering where colour is hard.
        if out_rgb is not None and len(rem):
            _, j = out_kd.query(rem)
            r["color_de_truth"] = float(delta_e76(out_rgb[j], ctx.rem_rgb[sel_rem]).mean())
        if len(q) == 0:
            rows.append(r)
            continue
        if geometry:
            d = ctx.distance_to_truth(q) / s
            r["dist_mean"], r["dist_p95"] = float(d.mean()), float(np.percentile(d, 95))
            nn = out_kd.query(q, k=2)[0][:, 1]
            r["density"] = float(np.median(nn) / ctx.in_nn_median)
            # Points per area inside the hole (new points > 2 s from the input) over the truth's
            # there: a regular lattice at the input's median NN spacing is denser than an
            # irregular scan sampling with the same median spacing.
            inner = q[ctx.in_kd.query(q)[0] > 2 * s]
            rin = ctx.rem_noisy[sel_rem]
            rin = rin[ctx.in_kd.query(rin)[0] > 2 * s] if len(rin) else rin
            if len(inner) >= 10 and len(rin) >= 10:
                r["density_areal"] = (areal_density(out_xyz, out_kd, inner) /
                                      areal_density(ctx.truth_xyz, ctx.truth_kd, rin))
            dv = surface_variation(out_xyz, q)
            if ref is not None:
                r["detail"] = float(dv.mean() / max(ref["detail"], 1e-300))
            else:
                r["detail"] = float(dv.mean() / max(ctx.detail_all, 1e-300))
            near_rim = ctx.in_kd.query(q)[0] <= 2 * s
            if near_rim.any():
                step = _plane_step(q[near_rim], ctx.in_xyz, ctx.in_kd).mean() / s
                r["seam_pos"] = float(step)
                refv = (ref["seam_pos"] if ref is not None else
                        np.mean([ctx.ref[k].get("seam_pos", np.nan) for k in ctx.ref]))
                r["seam_pos_ref"] = float(refv)
                truthv = (ref.get("seam_truth") if ref is not None else
                          np.nanmean([ctx.ref[k].get("seam_truth", np.nan) for k in ctx.ref]))
                r["seam_pos_truth"] = None if truthv is None else float(truthv)
                r["seam2_pos"] = float(_plane_step(q[near_rim], out_xyz, out_kd,
                                                   skip_self=True).mean() / s)
                for key in ("seam2_truth", "seam2_input"):
                    v = (ref.get(key) if ref is not None else
                         np.nanmean([ctx.ref[k].get(key, np.nan) for k in ctx.ref]))
                    r[key] = None if v is None or not np.isfinite(v) else float(v)
        if new_rgb is not None and ctx.rem_rgb is not None and len(rem):
            _, j = cKDTree(rem).query(q)
            r["color_de"] = float(delta_e76(new_rgb[sel_new], ctx.rem_rgb[sel_rem][j]).mean())
            near_rim = ctx.in_kd.query(q)[0] <= 2 * s
            if near_rim.any() and ctx.in_rgb is not None:
                r["seam_col"] = float(_colour_step(new_rgb[sel_new][near_rim], q[near_rim],
                                                   ctx.in_rgb, ctx.in_kd).mean())
                refv = (ref.get("seam_col") if ref is not None else
                        np.mean([ctx.ref[k].get("seam_col", np.nan) for k in ctx.ref]))
                r["seam_col_ref"] = None if refv is None else float(refv)
        rows.append(r)
    return rows


def point_triangle_distance(p, a, b, c):
    """Exact distance of points p (N,3) to triangles (a, b, c) (N,3 each), Ericson's
    closest-point-on-triangle regions, vectorized."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.sum(ab * ap, 1), np.sum(ac * ap, 1)
    bp = p - b
    d3, d4 = np.sum(ab * bp, 1), np.sum(ac * bp, 1)
    cp = p - c
    d5, d6 = np.sum(ab * cp, 1), np.sum(ac * cp, 1)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    den = va + vb + vc
    den = np.where(np.abs(den) < 1e-300, 1e-300, den)
    v, w = vb / den, vc / den
    q = a + ab * v[:, None] + ac * w[:, None]  # interior
    e_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    t = d1 / np.where(d1 - d3 == 0, 1e-300, d1 - d3)
    q = np.where(e_ab[:, None], a + ab * t[:, None], q)
    e_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    t = d2 / np.where(d2 - d6 == 0, 1e-300, d2 - d6)
    q = np.where(e_ac[:, None], a + ac * t[:, None], q)
    e_bc = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
    t = (d4 - d3) / np.where((d4 - d3) + (d5 - d6) == 0, 1e-300, (d4 - d3) + (d5 - d6))
    q = np.where(e_bc[:, None], b + (c - b) * t[:, None], q)
    q = np.where(((d1 <= 0) & (d2 <= 0))[:, None], a, q)
    q = np.where(((d3 >= 0) & (d4 <= d3))[:, None], b, q)
    q = np.where(((d6 >= 0) & (d5 <= d6))[:, None], c, q)
    return np.linalg.norm(p - q, axis=1)


def mesh_distance(xyz, faces, pts, k=16, tree=None):
    """Distance of pts to a triangle mesh: exact point-triangle distance to the k triangles
    with the nearest centroids (exact for meshes of small, regular triangles)."""
    cen = xyz[faces].mean(1)
    tree = tree or cKDTree(cen)
    _, idx = tree.query(pts, k=min(k, len(faces)))
    best = np.full(len(pts), np.inf)
    for j in range(idx.shape[1]):
        f = faces[idx[:, j]]
        best = np.minimum(best, point_triangle_distance(pts, xyz[f[:, 0]], xyz[f[:, 1]],
                                                        xyz[f[:, 2]]))
    return best
