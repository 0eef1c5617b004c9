#!/usr/bin/python3
"""Detection peer: Open3D's compute_boundary_points (open3d.t.geometry.PointCloud, PCL-style
angle-gap test), its boundary points grouped into holes.

usage: o3d_boundary.py INPUT.ply -o holes.json [--stats stats.json]

Normals: estimated by Open3D (30 nearest neighbours; the test needs normals, not orientation).
Boundary test: radius = 6 s, max_nn = 30, angle threshold 90 degrees (Open3D's defaults for the
last two; s = the input's mean NN spacing). Grouping: boundary points closer than 4 s are
linked, each connected group of at least 6 points is one hole, with the group's centroid as
centre, mean distance to it as radius and the PCA normal. Open3D has no notion of a scan's outer
border, so every group is reported as a hole. The radius and the linking distance were chosen
as the best hole F-score of radius {3, 4, 6} s x linking {4, 6} s on the clean punched bunny. Writes scanmend's holes.json format."""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fidelity"))
import plyio  # noqa: E402
from stages import Stages  # noqa: E402

PARAMS = {"radius_s": 6.0, "max_nn": 30, "angle_threshold": 90.0, "normals_knn": 30,
          "link_s": 4.0, "min_points": 6}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--stats")
    ap.add_argument("--radius-s", type=float, default=PARAMS["radius_s"])
    ap.add_argument("--link-s", type=float, default=PARAMS["link_s"])
    a = ap.parse_args()
    PARAMS["radius_s"], PARAMS["link_s"] = a.radius_s, a.link_s
    st = Stages()
    st.start("read")
    import open3d as o3d
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree
    xyz = plyio.read_ply(a.input).xyz()
    kd = cKDTree(xyz)
    s = float(kd.query(xyz, k=2)[0][:, 1].mean())
    pc = o3d.t.geometry.PointCloud(o3d.core.Tensor(xyz.astype(np.float32)))
    st.start("normals")
    pc.estimate_normals(max_nn=PARAMS["normals_knn"])
    st.start("boundary")
    _, mask = pc.compute_boundary_points(PARAMS["radius_s"] * s, PARAMS["max_nn"],
                                         PARAMS["angle_threshold"])
    st.start("group")
    idx = np.flatnonzero(mask.numpy())
    holes = []
    if len(idx):
        pairs = cKDTree(xyz[idx]).query_pairs(PARAMS["link_s"] * s, output_type="ndarray")
        g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(idx),) * 2)
        _, lab = connected_components(g, directed=False)
        for l in np.unique(lab):
            members = idx[lab == l]
            if len(members) < PARAMS["min_points"]:
                continue
            p = xyz[members]
            c = p.mean(0)
            r = float(np.linalg.norm(p - c, axis=1).mean())
            nrm = np.linalg.eigh(np.cov((p - c).T))[1][:, 0]
            holes.append({"center": c.tolist(), "radius": r, "normal": nrm.tolist(),
                          "area": float(np.pi * r * r), "confidence": float(len(members)),
                          "boundary": members.tolist()})
    holes.sort(key=lambda h: -len(h["boundary"]))
    for i, h in enumerate(holes):
        h["id"] = i
    st.stop()
    json.dump({"points": len(xyz), "spacing": s, "holes": holes, "border": [],
               "boundary_points": int(len(idx))}, open(a.output, "w"))
    st.write(a.stats, params=PARAMS, version=o3d.__version__)


if __name__ == "__main__":
    main()
