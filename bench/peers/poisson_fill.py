#!/usr/bin/python3
"""Screened Poisson peer (Open3D create_from_point_cloud_poisson) sampled inside the holes.

usage: poisson_fill.py INPUT.ply HOLES.json -o NEW.ply [--stats stats.json]
                       [--orient tangent|camera|file|mesh] [--reference-normals N.npy]

Normals are estimated (30 nearest neighbours) and oriented consistently: flipped to agree with
the true mesh's vertex normals (`mesh`, an oracle, for the punched closed models: the peer gets
the best orientation there is, and Open3D's tangent-plane MST, `tangent`, took 150 s on the
dragon), towards the camera at the origin for the single-view Kinect frame, and flipped to agree
with the file's normals for the RGB-D fragment. The reconstruction
runs at depth 9 (scale 1.1, no linear fit) on all points, with their colours. "Inside a hole"
means: Poisson-surface points within the hole's radius + 2 s of its centre AND farther than
1.0 s from every input point (s = mean NN spacing). The surface there is sampled by Poisson-disk
sample elimination at the input's own density (points per unit area measured on the input from
the distance to the 16th neighbour). NEW.ply holds only the new points, with `int hole_id`."""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fidelity"))
import plyio  # noqa: E402
from stages import Stages  # noqa: E402

PARAMS = {"depth": 9, "scale": 1.1, "linear_fit": False, "width": 0, "normals_knn": 30,
          "orient_knn": 16, "inside_margin_s": 2.0, "min_gap_s": 1.0, "density_knn": 16}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("holes")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--stats")
    ap.add_argument("--orient", default="tangent", choices=["tangent", "camera", "file", "mesh"])
    ap.add_argument("--reference-normals", help="(N, 3) .npy of true normals, for --orient mesh")
    a = ap.parse_args()
    st = Stages()
    st.start("read")
    import open3d as o3d
    from scipy.spatial import cKDTree
    ply = plyio.read_ply(a.input)
    xyz, rgb, fnrm = ply.xyz(), ply.colors(), ply.normals()
    holes = json.load(open(a.holes))["holes"]
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz))
    if rgb is not None:
        pc.colors = o3d.utility.Vector3dVector(rgb)
    st.start("normals")
    pc.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(PARAMS["normals_knn"]))
    st.start("orient")
    if a.orient == "camera":
        pc.orient_normals_towards_camera_location(np.zeros(3))
    elif (a.orient == "file" and fnrm is not None) or a.orient == "mesh":
        ref = fnrm if a.orient == "file" else np.load(a.reference_normals)
        n = np.asarray(pc.normals)
        flip = np.sum(n * ref, axis=1) < 0
        n[flip] *= -1
        pc.normals = o3d.utility.Vector3dVector(n)
    else:
        pc.orient_normals_consistent_tangent_plane(PARAMS["orient_knn"])
    st.start("poisson")
    mesh, _ = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(
        pc, depth=PARAMS["depth"], width=PARAMS["width"], scale=PARAMS["scale"],
        linear_fit=PARAMS["linear_fit"])
    st.start("sample")
    kd = cKDTree(xyz)
    d, _ = kd.query(xyz, k=2)
    s = float(d[:, 1].mean())
    dk, _ = kd.query(xyz, k=PARAMS["density_knn"] + 1)
    rho = float(np.median(PARAMS["density_knn"] / (np.pi * dk[:, -1] ** 2)))
    V, F = np.asarray(mesh.vertices), np.asarray(mesh.triangles)
    VC = np.asarray(mesh.vertex_colors) if mesh.has_vertex_colors() else None
    out_xyz, out_rgb, out_id = [], [], []
    for h in holes:
        c, r = np.asarray(h["center"]), float(h["radius"]) + PARAMS["inside_margin_s"] * s
        near = np.linalg.norm(V - c, axis=1) < r
        fsel = F[near[F].any(1)]
        if len(fsel) == 0:
            continue
        used, inv = np.unique(fsel, return_inverse=True)
        sub = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V[used]),
                                        o3d.utility.Vector3iVector(inv.reshape(-1, 3)))
        if VC is not None:
            sub.vertex_colors = o3d.utility.Vector3dVector(VC[used])
        n_samples = max(int(round(rho * sub.get_surface_area())), 1)
        o3d.utility.random.seed(int(h["id"]) + 1)
        smp = sub.sample_points_poisson_disk(n_samples)
        p = np.asarray(smp.points)
        keep = (np.linalg.norm(p - c, axis=1) < r) & (kd.query(p)[0] > PARAMS["min_gap_s"] * s)
        out_xyz.append(p[keep])
        out_id.append(np.full(int(keep.sum()), int(h["id"]), np.int32))
        if VC is not None:
            out_rgb.append(np.asarray(smp.colors)[keep])
    st.stop()
    P = np.concatenate(out_xyz) if out_xyz else np.zeros((0, 3))
    ids = np.concatenate(out_id) if out_id else np.zeros(0, np.int32)
    C = np.concatenate(out_rgb) if out_rgb else None
    plyio.write_ply(a.output, P, colors=C, extra={"hole_id": ids}, comment="poisson peer fill")
    st.write(a.stats, params=dict(PARAMS, orient=a.orient), version=o3d.__version__,
             mesh_vertices=len(V), spacing=s, density=rho)


if __name__ == "__main__":
    main()
