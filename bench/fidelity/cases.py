"""Builds the benchmark cases with a known answer (seeded, reproducible).

Each case is a folder holding
  input.ply         the point set handed to every method (binary PLY, no faces)
  truth.json        spacing s, true holes (centre, radius, normal, rim indices into input.ply), border
  truth.npz         removed true points (xyz, clean and as-noised, rgb, hole id), truth surface mesh,
                    the full reference cloud for the detail metric
  holes_truth.json  the true holes in scanmend's holes.json format (handed to `scanmend fill --holes`)
  mesh_holed.off    the mesh with the holes removed (input of the CGAL peer), fill cases only
"""

import json
import os

import numpy as np
from scipy.spatial import Delaunay, cKDTree

import meshutil
import plyio

PHOTO = "/usr/share/backgrounds/Bridge_by_Sander_Klootwijk.jpg"


class Source:
    """A source surface: points (file order), optional colours/normals, triangles, boundary."""

    def __init__(self, xyz, faces, rgb=None, nrm=None, avoid=None):
        self.xyz, self.faces, self.rgb, self.nrm = xyz, faces, rgb, nrm
        self.n = len(xyz)
        self.s = meshutil.mean_spacing(xyz)
        self.diag = float(np.linalg.norm(xyz.max(0) - xyz.min(0)))
        self.loops = meshutil.boundary_loops(self.n, faces)
        self.graph = meshutil.vertex_graph(self.n, faces)
        self.edge_index = meshutil.EdgeIndex(self.n, faces)
        self.vn = meshutil.vertex_normals(xyz, faces)
        self.kd = cKDTree(xyz)
        bverts = np.concatenate(self.loops) if self.loops else np.zeros(0, np.int64)
        if avoid is not None:  # more vertices holes must keep away from (depth jumps)
            bverts = np.unique(np.concatenate([bverts, avoid]))
        self.bkd = cKDTree(xyz[bverts]) if len(bverts) else None


def load_source(data_dir, name):
    """A model of the data folder with its exact duplicate vertices merged (the first occurrence
    kept, faces remapped, collapsed faces dropped), as every method would read it: scanmend
    merges them on reading, and a case's input must be the same point set for everyone."""
    p = plyio.read_ply(os.path.join(data_dir, name + ".ply"))
    xyz, faces = p.xyz(), p.faces
    key = np.ascontiguousarray(xyz.astype(np.float32)).view(np.dtype((np.void, 12))).ravel()
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    if len(first) == len(xyz):
        return Source(xyz, faces, p.colors(), p.normals())
    keep = np.sort(first)
    new_of_first = np.full(len(xyz), -1)
    new_of_first[keep] = np.arange(len(keep))
    remap = new_of_first[first[inverse]]
    f = remap[faces] if faces is not None and len(faces) else faces
    if f is not None and len(f):
        f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    sub = lambda a: None if a is None else a[keep]  # noqa: E731
    return Source(xyz[keep], f, sub(p.colors()), sub(p.normals()))


def kinect_source(data_dir):
    """The Kinect frame has no faces: build a local surface by a Delaunay triangulation of its
    image-plane projection (x/z, y/z), keeping triangles whose image-plane edges are shorter
    than 2.5 pixels (the frame's outline and its real holes stay open). Triangles with a 3-D
    edge longer than 6 x the median spacing span depth jumps: holes are kept away from them."""
    p = plyio.read_ply(os.path.join(data_dir, "kinect_tabletop_rgb.ply"))
    xyz = p.xyz()
    uv = xyz[:, :2] / xyz[:, 2:3]
    tri = Delaunay(uv).simplices.astype(np.int64)

    def longest(pts):
        return np.stack([np.linalg.norm(pts[tri[:, a]] - pts[tri[:, b]], axis=1)
                         for a, b in ((0, 1), (1, 2), (2, 0))], 1).max(1)

    duv, _ = cKDTree(uv).query(uv, k=2)
    d3, _ = cKDTree(xyz).query(xyz, k=2)
    keep = longest(uv) < 2.5 * np.median(duv[:, 1])
    jump = keep & (longest(xyz) > 6.0 * np.median(d3[:, 1]))
    return Source(xyz, tri[keep], p.colors(), None, avoid=np.unique(tri[jump]))


def photo_texture(src):
    """Projects a real photograph on the model along its thinnest bounding-box axis (planar
    projection, bilinear lookup), giving real colour detail."""
    import matplotlib.image as mpimg
    img = mpimg.imread(PHOTO).astype(np.float64)
    if img.max() > 1.0:
        img /= 255.0
    img = img[..., :3]
    lo, hi = src.xyz.min(0), src.xyz.max(0)
    axis = int(np.argmin(hi - lo))
    a, b = [k for k in range(3) if k != axis]
    u = (src.xyz[:, a] - lo[a]) / (hi[a] - lo[a]) * (img.shape[1] - 1)
    v = (1.0 - (src.xyz[:, b] - lo[b]) / (hi[b] - lo[b])) * (img.shape[0] - 1)
    u0, v0 = np.floor(u).astype(int), np.floor(v).astype(int)
    u1, v1 = np.minimum(u0 + 1, img.shape[1] - 1), np.minimum(v0 + 1, img.shape[0] - 1)
    fu, fv = (u - u0)[:, None], (v - v0)[:, None]
    return ((1 - fu) * (1 - fv) * img[v0, u0] + fu * (1 - fv) * img[v0, u1] +
            (1 - fu) * fv * img[v1, u0] + fu * fv * img[v1, u1])


def punch_holes(src, n_holes, seed, rmin=0.02, rmax=0.07, margin=0.03, tries=3000):
    """Ball holes of radius rmin..rmax x diagonal centred on random surface vertices; kept only
    if disc-like, disjoint from the other balls by margin x diagonal, and (open surfaces) at
    least margin x diagonal away from the surface's own boundary."""
    rng = np.random.default_rng(seed)
    holes, taken = [], np.zeros(src.n, bool)
    for _ in range(tries):
        if len(holes) == n_holes:
            break
        c = int(rng.integers(src.n))
        r = float(rng.uniform(rmin, rmax) * src.diag)
        if any(np.linalg.norm(src.xyz[c] - h["center"]) < r + h["radius"] + margin * src.diag
               for h in holes):
            continue
        if src.bkd is not None and src.bkd.query(src.xyz[c])[0] < r + margin * src.diag:
            continue
        removed = meshutil.try_ball_hole(src.xyz, src.edge_index, src.graph, c, r, src.kd)
        if removed is None or taken[removed].any():
            continue
        taken[removed] = True
        holes.append({"center": src.xyz[c].copy(), "radius": r, "normal": src.vn[c].copy(),
                      "removed": removed})
    if len(holes) < n_holes:
        raise RuntimeError(f"only {len(holes)} of {n_holes} disc-like holes found")
    return holes


def half_source(src, side, axis=None):
    """One half of a source surface, cut at the median along its longest bounding-box axis
    (side 0: below, 1: above): two scans of the same material for the donor cases. Faces with a
    vertex on the other side are dropped, so the cut becomes a border holes keep away from."""
    if axis is None:
        axis = int(np.argmax(src.xyz.max(0) - src.xyz.min(0)))
    cut = float(np.median(src.xyz[:, axis]))
    keep = (src.xyz[:, axis] < cut) if side == 0 else (src.xyz[:, axis] >= cut)
    index = np.full(src.n, -1)
    index[keep] = np.arange(int(keep.sum()))
    faces = index[src.faces[keep[src.faces].all(1)]]
    sub = lambda a: None if a is None else a[keep]  # noqa: E731
    return Source(src.xyz[keep], faces, sub(src.rgb), sub(src.nrm))


def rescan_source(src, seed, angle_deg=70.0):
    """A second scan of the same surface: the mesh resampled (area-weighted, seeded, as many
    points as it has vertices, colours interpolated barycentrically) and moved to another pose
    (turned angle_deg about a tilted axis and shifted by two diagonals): the donor that covers
    the input's holes, as an overlapping scan would."""
    x, f = src.xyz, src.faces
    a = 0.5 * np.linalg.norm(np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]]), axis=1)
    rng = np.random.default_rng(seed)
    t = rng.choice(len(f), src.n, p=a / a.sum())
    r1, r2 = np.sqrt(rng.random(src.n)), rng.random(src.n)
    w = np.stack([1 - r1, r1 * (1 - r2), r1 * r2], 1)
    pts = np.einsum("nk,nkd->nd", w, x[f[t]])
    rgb = None if src.rgb is None else np.einsum("nk,nkd->nd", w, src.rgb[f[t]])
    axis = np.array([0.3, 1.0, 0.5]) / np.linalg.norm([0.3, 1.0, 0.5])
    th = np.radians(angle_deg)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
    c = pts.mean(0)
    moved = (pts - c) @ R.T + c + np.array([2.0 * src.diag, 0.5 * src.diag, 0.0])
    import types
    return types.SimpleNamespace(xyz=moved, nrm=None, rgb=rgb, n=len(moved))


def write_source(path, src, comment):
    """The whole source as a point set (a donor file)."""
    plyio.write_ply(path, src.xyz, src.nrm, src.rgb, comment=comment)


def _write_off(path, xyz, faces):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(xyz)} {len(faces)} 0\n")
        np.savetxt(f, xyz, fmt="%.9g")
        np.savetxt(f, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")


def _holes_json(n, s, holes, border=()):
    return {"points": int(n), "spacing": s, "border": [int(i) for i in border],
            "holes": [{"id": h["id"], "center": list(map(float, h["center"])),
                       "radius": float(h["radius"]), "normal": list(map(float, h["normal"])),
                       "area": float(np.pi * h["radius"] ** 2), "confidence": 1.0,
                       "boundary": [int(i) for i in h["rim"]]} for h in holes]}


def build_fill_case(out, src, name, seed, n_holes=4, noise=0.0, kind="geometry", rmin=0.02,
                    rmax=0.07, orient="mesh", margin=0.03):
    """Punched-hole case: input = kept vertices (file order), optionally noised by
    N(0, (noise x s)^2) per coordinate; truth = removed vertices and the clean mesh."""
    os.makedirs(out, exist_ok=True)
    holes = punch_holes(src, n_holes, seed, rmin, rmax, margin)
    mask = np.zeros(src.n, bool)
    hole_of = np.full(src.n, -1)
    for i, h in enumerate(holes):
        h["id"] = i
        mask[h["removed"]] = True
        hole_of[h["removed"]] = i
    kept = np.flatnonzero(~mask)
    new_index = np.full(src.n, -1)
    new_index[kept] = np.arange(len(kept))
    rng = np.random.default_rng(seed + 1000)
    noisy = src.xyz + (rng.normal(0, noise * src.s, src.xyz.shape) if noise > 0 else 0.0)
    for h in holes:
        h["rim"] = np.sort(new_index[meshutil.rim_of(src.faces, hole_of == h["id"])])
    kept_faces = src.faces[~mask[src.faces].any(1)]
    x_in = noisy[kept]
    # s of the clean kept points, so that clean and noised cases share one scale (the noise is
    # defined in it too); Gaussian noise would shrink the measured NN spacing.
    s_in = meshutil.mean_spacing(src.xyz[kept])
    rgb_in = src.rgb[kept] if src.rgb is not None else None
    nrm_in = src.nrm[kept] if src.nrm is not None else None
    plyio.write_ply(os.path.join(out, "input.ply"), x_in, nrm_in, rgb_in,
                    comment=f"scanmend benchmark case {name}")
    # CGAL peer: the (clean or noised) mesh with the holes removed, unreferenced vertices kept.
    _write_off(os.path.join(out, "mesh_holed.off"), x_in, new_index[kept_faces])
    rem = np.flatnonzero(mask)
    # The true normals of the kept points: the Poisson peer's oracle orientation.
    np.save(os.path.join(out, "mesh_normals.npy"), src.vn[kept].astype(np.float32))
    np.savez_compressed(
        os.path.join(out, "truth.npz"), removed_xyz=src.xyz[rem], removed_xyz_noisy=noisy[rem],
        removed_hole=hole_of[rem],
        removed_rgb=src.rgb[rem] if src.rgb is not None else np.zeros((0, 3)),
        mesh_xyz=src.xyz, mesh_faces=src.faces, full_xyz=noisy)
    border = []
    source_holes = []
    if src.loops:
        big = max(src.loops, key=len)
        border = [int(i) for i in new_index[big] if i >= 0]
        # The holes the source had before the punching (a real scan's own, the dragon's 407):
        # in the input too, but without a true surface to score a fill of them on.
        for loop in src.loops:
            if loop is big:
                continue
            p = src.xyz[loop]
            c = p.mean(0)
            source_holes.append({"center": list(map(float, c)),
                                 "radius": float(np.linalg.norm(p - c, axis=1).mean())})
    truth = {"name": name, "kind": kind, "points": int(len(kept)), "spacing": s_in,
             "diag": src.diag, "noise_sigma_over_s": noise, "has_color": src.rgb is not None,
             "orient": orient, "seed": seed,
             "holes": [{"id": h["id"], "center": list(map(float, h["center"])),
                        "radius": h["radius"], "normal": list(map(float, h["normal"])),
                        "rim": [int(i) for i in h["rim"]], "removed": int(len(h["removed"]))}
                       for h in holes],
             "border_rim": border, "minor_holes": [], "source_holes": source_holes}
    json.dump(truth, open(os.path.join(out, "truth.json"), "w"))
    json.dump(_holes_json(len(kept), s_in, holes, border),
              open(os.path.join(out, "holes_truth.json"), "w"))
    return truth


def depth_jump_share(src, loop):
    """The share of a boundary loop's perimeter in depth-jump edges (3-D length > 6 x the median
    nearest-neighbour distance, kinect_source's threshold): 1 for an occlusion outline, whose
    rim runs along a silhouette and the surface behind it, 0 for a hole in one surface."""
    be = meshutil.boundary_edges(src.faces)
    inloop = np.isin(be, loop).all(1)
    e = be[inloop]
    if len(e) == 0:
        return 0.0
    d = np.linalg.norm(src.xyz[e[:, 0]] - src.xyz[e[:, 1]], axis=1)
    jump = 6.0 * np.median(src.kd.query(src.xyz, k=2)[0][:, 1])
    return float(d[d > jump].sum() / d.sum())


def build_real_case(out, src, name, kind="real", min_radius_over_s=1.5, max_jump_share=0.6):
    """Real holes (no known fill): the input as it is; true holes = the mesh's boundary loops,
    the longest loop of an open scan is its border; loops whose mean radius is below
    min_radius_over_s x s are listed as minor and not scored. Loops of an open scan with at
    least max_jump_share of their perimeter in depth jumps are occlusion outlines (a foreground
    silhouette and the surface behind it, their "centre" in the air between the two): listed,
    not scored, and detections near them still count as false (docs/benchmark.md).
    Intact closed models: 0 holes."""
    os.makedirs(out, exist_ok=True)
    plyio.write_ply(os.path.join(out, "input.ply"), src.xyz, src.nrm, src.rgb,
                    comment=f"scanmend benchmark case {name}")
    loops = sorted(src.loops, key=len, reverse=True)
    border = []
    if kind == "open" and loops:
        border, loops = loops[0], loops[1:]
    holes, minor, occlusion = [], [], []
    for l in loops:
        p = src.xyz[l]
        c = p.mean(0)
        r = float(np.linalg.norm(p - c, axis=1).mean())
        ev, evec = np.linalg.eigh(np.cov((p - c).T))
        h = {"center": list(map(float, c)), "radius": r, "normal": list(map(float, evec[:, 0])),
             "rim": [int(i) for i in l]}
        if r < min_radius_over_s * src.s:
            minor.append(h)
        elif kind == "open" and depth_jump_share(src, l) >= max_jump_share:
            occlusion.append(h)
        else:
            holes.append(h)
    for i, h in enumerate(holes):
        h["id"] = i
    truth = {"name": name, "kind": kind, "points": src.n, "spacing": src.s, "diag": src.diag,
             "has_color": src.rgb is not None, "holes": holes,
             "border_rim": [int(i) for i in border], "minor_holes": minor,
             "occlusion_loops": occlusion}
    json.dump(truth, open(os.path.join(out, "truth.json"), "w"))
    return truth


def resample_mesh(src_ply, n, seed, out, n_holes=0, hole_radius=0.03, holes_out=None):
    """Area-weighted uniform resampling of a mesh's surface, seeded. With n_holes > 0, the
    points within hole_radius x diagonal of n_holes mesh vertices (drawn with the same seed, so
    the same holes at every size, at least 3 radii apart) are removed, and the true holes are
    written to holes_out in scanmend's holes.json format (rim: the kept points within 2 s of the
    ball). Returns the number of points written."""
    p = plyio.read_ply(src_ply)
    x, f = p.xyz(), p.faces
    a = 0.5 * np.linalg.norm(np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]]), axis=1)
    rng = np.random.default_rng(seed)
    t = rng.choice(len(f), n, p=a / a.sum())
    r1, r2 = np.sqrt(rng.random(n)), rng.random(n)
    pts = ((1 - r1)[:, None] * x[f[t, 0]] + (r1 * (1 - r2))[:, None] * x[f[t, 1]] +
           (r1 * r2)[:, None] * x[f[t, 2]])
    if n_holes == 0:
        plyio.write_ply(out, pts, comment=f"dragon resampled at {n} points, seed {seed}")
        return n
    r = hole_radius * float(np.linalg.norm(x.max(0) - x.min(0)))
    centres = []
    for c in rng.permutation(len(x)):
        if all(np.linalg.norm(x[c] - d) > 3 * r for d in centres):
            centres.append(x[c])
        if len(centres) == n_holes:
            break
    kd = cKDTree(pts)
    drop = np.zeros(n, bool)
    for c in centres:
        drop[kd.query_ball_point(c, r)] = True
    kept = pts[~drop]
    kd = cKDTree(kept)
    s = float(kd.query(kept, k=2)[0][:, 1].mean())
    holes = []
    for i, c in enumerate(centres):
        rim = [j for j in kd.query_ball_point(c, r + 2 * s)]
        holes.append({"id": i, "center": c, "radius": r, "normal": np.zeros(3),
                      "rim": np.sort(np.asarray(rim, np.int64))})
    plyio.write_ply(out, kept, comment=f"dragon resampled at {n} points, seed {seed}, "
                    f"{n_holes} ball holes of radius {hole_radius} x diagonal")
    json.dump(_holes_json(len(kept), s, holes), open(holes_out, "w"))
    return len(kept)
