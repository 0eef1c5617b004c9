"""Regenerates samples/room_wall_holes.ply and room_wall_holes_truth.ply from the team's copy of
room_fragment_rgb.ply (Open3D TestData ColoredICP/frag_115.ply, MIT): the points within 0.8 of
the midpoint of two spots on the wall, with a ball of radius 0.12 punched out around each (one on
a junction of the tape lines, one on the plain wall). Positions and colours only: the demo starts
from raw, unoriented points.

usage: /usr/bin/python3 samples/make_room_sample.py [../shared/data/room_fragment_rgb.ply]"""
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "bench", "fidelity"))
import plyio  # noqa: E402

source = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    here, "..", "..", "shared", "data", "room_fragment_rgb.ply")
CENTRES = np.array([[2.20703125, 1.57421875, 0.76969618], [1.63671875, 1.70703125, 1.05829585]])
RADIUS, CROP = 0.12, 0.8

src = plyio.read_ply(source)
xyz, rgb = src.xyz(), src.colors()
mid = CENTRES.mean(0)
crop = np.linalg.norm(xyz - mid, axis=1) < CROP
inside = np.zeros(len(xyz), bool)
for c in CENTRES:
    inside |= np.linalg.norm(xyz - c, axis=1) < RADIUS
holes = "; ".join(f"ball centre {c[0]:.4f} {c[1]:.4f} {c[2]:.4f} radius {RADIUS}" for c in CENTRES)
origin = (f"room_fragment_rgb (Open3D TestData ColoredICP/frag_115.ply, MIT): the points within "
          f"{CROP} of {mid[0]:.4f} {mid[1]:.4f} {mid[2]:.4f}")
plyio.write_ply(os.path.join(here, "room_wall_holes.ply"), xyz[crop & ~inside], None,
                rgb[crop & ~inside], comment=origin + "\ncomment two holes punched: " + holes)
plyio.write_ply(os.path.join(here, "room_wall_holes_truth.ply"), xyz[crop & inside], None,
                rgb[crop & inside], comment="the points removed from room_wall_holes.ply: " + holes)
print(f"{int((crop & ~inside).sum())} points kept, {int((crop & inside).sum())} removed")
