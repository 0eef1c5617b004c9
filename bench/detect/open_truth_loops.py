#!/usr/bin/env python3
"""The benchmark's true holes of an open scan as mesh boundary loops (docs/detect.md,
session 5): rebuilds the case's source mesh as bench/fidelity/cases.py does (room_fragment_rgb:
its own faces; kinect_tabletop_rgb: the image-plane Delaunay) and prints per scored loop its
true perimeter (sum of its boundary edges), the share of that perimeter in depth-jump edges
(3-D length > 6 x the median nearest-neighbour distance, the threshold cases.kinect_source
uses), the loop's vector area in its plane, its mean width (2 area / perimeter), and the
depth step between its rim's two depth clusters (largest gap in the sorted distances from
the camera at the origin; Kinect only), all in s.

usage: open_truth_loops.py CASE_DIR {room_fragment_rgb|kinect_tabletop_rgb} [DATA_DIR]
"""

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "fidelity"))
import cases  # noqa: E402
import meshutil  # noqa: E402


def order_loop(verts, edges):
    """Walks the loop's boundary edges from its first vertex; returns the visited cycle."""
    adj = {}
    for a, b in edges:
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)
    start = verts[0]
    order, prev, cur = [start], None, start
    while True:
        nxt = [v for v in adj[cur] if v != prev]
        if not nxt or nxt[0] == start:
            break
        prev, cur = cur, nxt[0]
        if cur in order:
            break
        order.append(cur)
    return np.asarray(order)


def main():
    cdir, name = sys.argv[1], sys.argv[2]
    data = sys.argv[3] if len(sys.argv) > 3 else os.environ.get("SCANMEND_DATA",
                                                                 "/work/shared/data")
    truth = json.load(open(os.path.join(cdir, "truth.json")))
    src = cases.kinect_source(data) if name.startswith("kinect") else cases.load_source(data, name)
    xyz, s = src.xyz, truth["spacing"]
    be = meshutil.boundary_edges(src.faces)
    d3 = np.linalg.norm(xyz[be[:, 0]] - xyz[be[:, 1]], axis=1)
    jump = 6.0 * np.median(src.kd.query(xyz, k=2)[0][:, 1])
    print(f"{name}: s {s:.5g}, jump edge > {jump / s:.2f} s")
    s6 = float(np.median(src.kd.query(xyz, k=7)[0][:, 6]))
    rng = np.random.default_rng(1)
    print(f"s6 = {s6 / s:.2f} s; empty = largest distance to a vertex from the loop's surface "
          "(fan from its centroid, 4000 samples), in s6")
    print("id  rim  r/s   perim/s  jump%   area/s2  width/s  depthstep/s  empty/s6  cycle")
    for h in truth["holes"]:
        rim = np.asarray(h["rim"])
        sel = np.isin(be[:, 0], rim) & np.isin(be[:, 1], rim)
        per = d3[sel].sum()
        jf = d3[sel][d3[sel] > jump].sum() / max(per, 1e-30)
        cyc = order_loop(list(rim), be[sel])
        p = xyz[cyc] - xyz[cyc].mean(0)
        area = 0.5 * np.linalg.norm(np.cross(p, np.roll(p, -1, axis=0)).sum(0))
        q = xyz[cyc]
        c0 = q.mean(0)
        k = rng.integers(len(q), size=4000)
        r1, r2 = np.sqrt(rng.random(4000)), rng.random(4000)
        a_, b_ = q[k], q[(k + 1) % len(q)]
        smp = (1 - r1)[:, None] * c0 + (r1 * (1 - r2))[:, None] * a_ + (r1 * r2)[:, None] * b_
        empty = float(src.kd.query(smp)[0].max()) / s6
        dist = np.sort(np.linalg.norm(xyz[rim], axis=1))
        step = float(np.diff(dist).max()) if len(dist) > 1 else 0.0
        print(f"{h['id']:2d} {len(rim):4d} {h['radius'] / s:6.1f} {per / s:8.1f} {100 * jf:5.0f} "
              f"{area / s ** 2:9.1f} {2 * area / max(per, 1e-30) / s:7.2f} {step / s:9.1f} {empty:8.2f}"
              f"   {len(cyc)}/{len(rim)}")


if __name__ == "__main__":
    main()
