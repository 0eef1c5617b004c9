#!/usr/bin/python3
"""Colour baselines: the removed true points' own positions (oracle geometry, so only their
colour is scored), coloured with (a) the colour of the nearest rim point and (b) the mean rim
colour of their hole. The rim is the hole's boundary from HOLES.json.

usage: colour_baselines.py INPUT.ply HOLES.json TRUTH.npz --nearest N.ply --mean M.ply [--stats s.json]"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fidelity"))
import plyio  # noqa: E402
from stages import Stages  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("holes")
    ap.add_argument("truth")
    ap.add_argument("--nearest", required=True)
    ap.add_argument("--mean", required=True)
    ap.add_argument("--stats")
    a = ap.parse_args()
    st = Stages()
    st.start("read")
    from scipy.spatial import cKDTree
    ply = plyio.read_ply(a.input)
    xyz, rgb = ply.xyz(), ply.colors()
    if rgb is None:
        sys.exit(f"{a.input}: no colours")
    holes = json.load(open(a.holes))["holes"]
    t = np.load(a.truth)
    q, qh = t["removed_xyz"], t["removed_hole"]
    st.start("colour")
    near, mean = np.zeros((len(q), 3)), np.zeros((len(q), 3))
    for h in holes:
        rim = np.asarray(h["boundary"], int)
        sel = qh == h["id"]
        _, j = cKDTree(xyz[rim]).query(q[sel])
        near[sel] = rgb[rim][j]
        mean[sel] = rgb[rim].mean(0)
    st.start("write")
    plyio.write_ply(a.nearest, q, colors=near, extra={"hole_id": qh.astype(np.int32)})
    plyio.write_ply(a.mean, q, colors=mean, extra={"hole_id": qh.astype(np.int32)})
    st.write(a.stats, params={"positions": "removed true points (oracle)"}, version="n/a")


if __name__ == "__main__":
    main()
