#!/usr/bin/python3
"""Open3D's normals pipeline on the benchmark's 1M-point surface, for comparison with
spatial_bench / geometry_bench (run with Debian's /usr/bin/python3, which has python3-open3d).

    build/bench/bench_write_sample /tmp/scanmend_bench_1m.ply      # the same points
    /usr/bin/python3 bench/peers/open3d_normals.py /tmp/scanmend_bench_1m.ply [--repeat N]

Times read_point_cloud, estimate_normals with KDTreeSearchParamKNN(16) and
orient_normals_consistent_tangent_plane(10) (each the best of --repeat runs; orientation is run
on a fresh copy of the unoriented normals every time) and prints one JSON object.
"""

import argparse
import copy
import json
import os
import sys
import time

import open3d as o3d


def best_of(repeat, setup, run):
    """Best wall time of `repeat` runs, all wall times, and the process CPU seconds of each run
    (CPU time shows how much a loaded machine inflated the wall time)."""
    times, cpu = [], []
    result = None
    for _ in range(repeat):
        arg = setup()
        c0, t0 = time.process_time(), time.perf_counter()
        result = run(arg)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(times), {"wall": times, "cpu": cpu}, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ply", help="benchmark input written by bench_write_sample")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--orient-repeat", type=int, default=1,
                        help="repeats of the (slow) orientation step; 0 skips it")
    args = parser.parse_args()
    if not os.path.exists(args.ply):
        sys.exit(f"{args.ply}: not found (write it with bench_write_sample)")

    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    read_s, read_all, cloud = best_of(args.repeat, lambda: None,
                                      lambda _: o3d.io.read_point_cloud(args.ply))
    n = len(cloud.points)

    def estimate(pc):
        pc.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(16))
        return pc

    normals_s, normals_all, with_normals = best_of(
        args.repeat, lambda: copy.deepcopy(cloud), estimate)

    def orient(pc):
        pc.orient_normals_consistent_tangent_plane(10)
        return pc

    orient_s, orient_all = None, None
    if args.orient_repeat > 0:
        orient_s, orient_all, _ = best_of(
            args.orient_repeat, lambda: copy.deepcopy(with_normals), orient)

    print(json.dumps({
        "peer": "open3d " + o3d.__version__,
        "input": args.ply,
        "points": n,
        "read_point_cloud_s": read_s,
        "estimate_normals_knn16_s": normals_s,
        "orient_normals_consistent_tangent_plane_10_s": orient_s,
        "normals_plus_orientation_s": None if orient_s is None else normals_s + orient_s,
        "runs": {"read": read_all, "normals": normals_all, "orient": orient_all},
        "cpu_count": os.cpu_count(),
        "load_average_at_end": os.getloadavg(),
    }, indent=2))


if __name__ == "__main__":
    main()
