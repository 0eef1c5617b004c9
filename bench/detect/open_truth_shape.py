#!/usr/bin/env python3
"""What the benchmark's true holes of an open scan look like (docs/detect.md, session 5,
"Interior holes of open scans"): per scored loop, its rim size, mean radius (the matcher's
yardstick) in spacings, elongation (PCA of the rim: sqrt(l1/l0) of the two largest
eigenvalues), the rim's spread across its own plane (sqrt(l2), in s: a depth step between two
sheets shows up here), the distance from the true centre to the nearest sample (is the centre
in empty space or on a surface?), the rim's median 6th-neighbour distance, the share of the rim
in the detected border and, when a holes.json is given, the nearest detected centre in true
radii. (truth.json lists a loop's vertices sorted, not in loop order: perimeters, areas and
empty radii inside the loop are open_truth_loops.py's, which rebuilds the mesh.)

usage: open_truth_shape.py CASE_DIR [holes.json]
"""

import json
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "fidelity"))
import plyio  # noqa: E402


def main():
    cdir = sys.argv[1]
    truth = json.load(open(os.path.join(cdir, "truth.json")))
    xyz = plyio.read_ply(os.path.join(cdir, "input.ply")).xyz()
    s = truth["spacing"]
    kd = cKDTree(xyz)
    det = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else None
    border = np.array(det.get("border", []), int) if det else np.zeros(0, int)
    hole_pts = {}
    if det:
        for j, h in enumerate(det.get("holes", [])):
            for i in h.get("boundary", []):
                hole_pts[i] = j
    print(f"{truth['name']}: {len(xyz)} points, s {s:.5g}, {len(truth['holes'])} scored")
    k6 = kd.query(xyz, k=7)[0][:, 6]
    print("id  rim  r/s   elong  depth/s  empty/r  s6rim/s  rim_on_border  det_near(r)")
    for h in truth["holes"]:
        rim = np.asarray(h["rim"], int)
        p = xyz[rim]
        c = np.asarray(h["center"])
        r = h["radius"]
        ev, evec = np.linalg.eigh(np.cov((p - c).T))
        elong = float(np.sqrt(ev[2] / max(ev[1], 1e-30)))
        depth = float(np.sqrt(max(ev[0], 0)))
        d0 = kd.query(c)[0]
        s6rim = float(np.median(k6[rim]))
        on_border = float(np.isin(rim, border).mean()) if len(border) else 0.0
        near = ""
        if det and det.get("holes"):
            dc = np.array([d["center"] for d in det["holes"]])
            dd = np.linalg.norm(dc - c, axis=1)
            near = f"{dd.min() / r:.2f} (hole {int(dd.argmin())})"
        print(f"{h['id']:2d} {len(rim):4d} {r / s:6.1f} {elong:6.1f} {depth / s:7.2f} "
              f"{d0 / r:7.2f} {s6rim / s:8.2f} {on_border:10.2f}   {near}")


if __name__ == "__main__":
    main()
