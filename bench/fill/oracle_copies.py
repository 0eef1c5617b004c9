#!/usr/bin/env python3
"""How good could a copy be? An oracle for the context fill (docs/fill.md, "Session 13").

For each true hole of a benchmark case (a directory written by bench/fidelity: input.ply,
truth.json, truth.npz, mesh_normals.npy), every source centre on a voxel cover of the holed
input (cell r / 2, at least 2 r + band from the hole) is aligned to the hole by its band
(points within r + band of the centre, beyond r): each band's mean normal and principal frame,
24 rotations about the normal and their mirror images, then point-to-point ICP from the three
best starts. The copy is the source's points within r of its centre, moved rigidly (no warp).
Scored against the removed truth: dist = mean distance of copied points that land in the hole
to the nearest true point, over s; uncovered = removed true points farther than 1.5 s from any
copied or band point. Printed per hole: the best source by band RMS (what a band-matching
selector would take), the best of its ten best, and the oracle (best by truth) over all.

Usage: /usr/bin/python3 bench/fill/oracle_copies.py CASE_DIR [HOLE_IDS] [BAND_SPACINGS]
"""
import json
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "fidelity"))
import plyio  # noqa: E402


def frame(pts, nrm):
    c = pts.mean(0)
    n = nrm.mean(0)
    n /= np.linalg.norm(n)
    x = pts - c
    x = x - np.outer(x @ n, n)
    e1 = np.linalg.svd(x, full_matrices=False)[2][0]
    e1 = e1 - (e1 @ n) * n
    e1 /= np.linalg.norm(e1)
    return c, np.stack([e1, np.cross(n, e1), n])


def best_fit(a, b):
    ca, cb = a.mean(0), b.mean(0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.eye(3)
    d[2, 2] = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ d @ u.T
    return r, cb - r @ ca


def turn(k, mirror):
    t = 2 * np.pi * k / 24
    rz = np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])
    return rz @ np.diag([1, mirror, 1])


def main():
    cdir = sys.argv[1]
    only = [int(x) for x in sys.argv[2].split(",")] if len(sys.argv) > 2 else None
    band_s = float(sys.argv[3]) if len(sys.argv) > 3 else 6.0
    truth = json.load(open(os.path.join(cdir, "truth.json")))
    s = truth["spacing"]
    pos = plyio.read_ply(os.path.join(cdir, "input.ply")).xyz()
    nrm = np.load(os.path.join(cdir, "mesh_normals.npy"))
    npz = np.load(os.path.join(cdir, "truth.npz"))
    kd = cKDTree(pos)
    for h in truth["holes"]:
        if only is not None and h["id"] not in only:
            continue
        c, r = np.array(h["center"]), h["radius"]
        band = np.array(kd.query_ball_point(c, r + band_s * s))
        hb = pos[band]
        kd_hb = cKDTree(hb)
        ch, fh = frame(hb, nrm[band])
        removed = npz["removed_xyz"][npz["removed_hole"] == h["id"]]
        kd_truth = cKDTree(np.vstack([removed, hb]))
        key = np.floor(pos / (r / 2)).astype(np.int64)
        first = np.unique(key, axis=0, return_index=True)[1]
        rows = []
        for ci in sorted(i for i in first if np.linalg.norm(pos[i] - c) > 2 * r + band_s * s):
            idx = np.array(kd.query_ball_point(pos[ci], r + band_s * s))
            d = np.linalg.norm(pos[idx] - pos[ci], axis=1)
            sb, si = idx[d > r], idx[d <= r]
            if len(sb) < 0.5 * len(band) or len(si) < 10:
                continue
            cs, fs = frame(pos[sb], nrm[sb])
            local = (pos[sb] - cs) @ fs.T
            starts = []
            for m in (1, -1):
                for k in range(24):
                    x = local @ turn(k, m).T @ fh + ch
                    starts.append((np.sqrt(np.mean(kd_hb.query(x)[0] ** 2)), m, k, x))
            starts.sort(key=lambda t: t[0])
            best = None
            for _, m, k, x in starts[:3]:
                y = x.copy()
                for _ in range(12):
                    dd, j = kd_hb.query(y)
                    ok = dd < 3 * s
                    if ok.sum() < 20:
                        break
                    rr, tt = best_fit(y[ok], hb[j[ok]])
                    y = y @ rr.T + tt
                rms = np.sqrt(np.mean(np.minimum(kd_hb.query(y)[0], 3 * s) ** 2))
                if best is None or rms < best[0]:
                    best = (rms, m, k, *best_fit(x, y))
            rms, m, k, rr, tt = best
            copy = ((pos[si] - cs) @ fs.T) @ turn(k, m).T @ fh + ch
            copy = copy @ rr.T + tt
            inside = np.linalg.norm(copy - c, axis=1) < r
            dist = np.mean(kd_truth.query(copy[inside])[0]) / s if inside.any() else np.inf
            unc = np.mean(cKDTree(np.vstack([copy, hb])).query(removed)[0] > 1.5 * s)
            rows.append((rms / s, dist, unc, ci))
        rows = np.array(rows)
        order = np.argsort(rows[:, 0])
        rank = {int(j): n for n, j in enumerate(order)}

        def say(what, j):
            print(f"  {what}: band RMS {rows[j, 0]:.2f} s, dist {rows[j, 1]:.2f} s, uncovered "
                  f"{100 * rows[j, 2]:.1f} % (band rank {rank[int(j)]}, centre "
                  f"{np.round(pos[int(rows[j, 3])], 4).tolist()})")

        print(f"{os.path.basename(cdir.rstrip('/'))} hole {h['id']}: {len(rows)} sources")
        say("best by band", order[0])
        top = order[:10]
        say("best of the band's top 10 by truth", top[np.argmin(rows[top, 2])])
        say("oracle (least uncovered)", int(np.argmin(rows[:, 2])))


if __name__ == "__main__":
    main()
