#!/usr/bin/python3
"""Open3D's compute_boundary_points on the punched clouds written by `detect_eval --dump DIR`,
scored like detect_eval's boundary precision/recall (Open3D finds boundary points, not holes).

    /usr/bin/python3 bench/detect/open3d_boundary.py DIR
"""
import glob
import sys

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree


def main(folder):
    for path in sorted(glob.glob(folder + "/*.ply")):
        lines = open(path[:-4] + ".truth").read().split("\n")
        s = float(lines[0])
        removed = []
        for line in lines[1:]:
            if not line.strip():
                continue
            v = [float(x) for x in line.split()]
            count = int(v[4])
            removed.append(np.array(v[5:5 + 3 * count]).reshape(-1, 3))
        removed = np.concatenate(removed)
        pcd = o3d.t.io.read_point_cloud(path)
        pcd.estimate_normals(max_nn=16)
        # Open3D's defaults (radius from the spacing, 30 neighbours, 90° angle).
        boundary, _ = pcd.compute_boundary_points(4.0 * s, 30, 90.0)
        b = boundary.point.positions.numpy()
        pts = pcd.point.positions.numpy()
        rt = cKDTree(removed)
        prec = float(np.mean(rt.query(b)[0] <= 2 * s)) if len(b) else 0.0
        rim = pts[rt.query(pts)[0] <= 1.5 * s]
        rec = float(np.mean(cKDTree(b).query(rim)[0] <= 2 * s)) if len(b) and len(rim) else 0.0
        print("%s: open3d boundary points %d precision %.3f recall %.3f" %
              (path.split("/")[-1], len(b), prec, rec))


if __name__ == "__main__":
    main(sys.argv[1])
