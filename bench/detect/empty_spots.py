#!/usr/bin/env python3
"""Vertex-free spots of a mesh: how wide a gap its vertices leave without any hole.

A point-set detector sees only the vertices. Where a mesh is coarsely tessellated, the surface
between its vertices is a gap of the point set; a punched hole narrower than those gaps cannot be
told from them by width. This measures them: the surface is sampled (area-weighted, seeded), each
sample's distance to the nearest vertex is its "empty radius", and the samples with an empty
radius >= --min (in units of s6, the median 6th-neighbour distance of the vertices, the detector's
spacing) are grouped into spots (samples closer than s6 are one spot). Per spot: the largest empty
radius / s6, and the same radius / the median 6th-neighbour distance of the vertices within that
radius + 2 s6 (the local sampling). docs/detect.md, "rocker_arm hole 2", uses it.

Usage: empty_spots.py MESH.ply [--min 1.5] [--samples 2000000] [--seed 1]
(binary little-endian PLY with float x y z and triangle faces)
"""
import argparse

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


def read_mesh(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in header if l.startswith("element face")).split()[2])
    props = []
    for line in header:
        if line.startswith("element face"):
            break
        if line.startswith("property"):
            props.append(line.split())
    types = {"float": "<f4", "double": "<f8", "uchar": "u1", "int": "<i4"}
    vdt = np.dtype([(p[2], types[p[1]]) for p in props])
    v = np.frombuffer(data[end:end + nv * vdt.itemsize], dtype=vdt)
    verts = np.stack([v["x"], v["y"], v["z"]], 1).astype(float)
    off = end + nv * vdt.itemsize
    fdt = np.dtype([("n", "u1"), ("v", "<i4", 3)])
    f = np.frombuffer(data[off:off + nf * fdt.itemsize], dtype=fdt)
    if not (f["n"] == 3).all():
        raise SystemExit("only triangle meshes are supported")
    return verts, f["v"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--min", type=float, default=1.5)
    ap.add_argument("--samples", type=int, default=2_000_000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    V, F = read_mesh(a.mesh)
    tree = cKDTree(V)
    s6v = tree.query(V, 7)[0][:, 6]
    s6 = float(np.median(s6v))
    rng = np.random.default_rng(a.seed)
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    area = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    fi = rng.choice(len(F), a.samples, p=area / area.sum())
    u = rng.random((a.samples, 2))
    flip = u.sum(1) > 1
    u[flip] = 1 - u[flip]
    q = V[F[fi, 0]] + u[:, :1] * e1[fi] + u[:, 1:] * e2[fi]
    d = tree.query(q)[0] / s6
    print(f"{a.mesh}: {len(V)} vertices, s6 {s6:.5f}; empty radius / s6: max {d.max():.2f}, "
          f"p99.9 {np.quantile(d, 0.999):.2f}")
    big, db = q[d >= a.min], d[d >= a.min]
    if not len(big):
        return
    pairs = cKDTree(big).query_pairs(s6, output_type="ndarray")
    g = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(big),) * 2)
    n, label = connected_components(g, directed=False)
    spots = []
    for k in range(n):
        j = int(np.argmax(np.where(label == k, db, -1)))
        near = tree.query_ball_point(big[j], db[j] * s6 + 2 * s6)
        spots.append((db[j], db[j] * s6 / float(np.median(s6v[near]))))
    spots.sort(key=lambda t: -t[0])
    print(f"{n} spots with empty radius >= {a.min} s6 (largest first; radius / global s6, "
          f"/ local s6):")
    print("  " + ", ".join(f"{g:.2f} / {l:.2f}" for g, l in spots))


if __name__ == "__main__":
    main()
