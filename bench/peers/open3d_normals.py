#!/usr/bin/python3
"""Peer for bench/normals_vs_peers.sh: Open3D's estimate_normals on a PLY file.

  open3d_normals.py estimate FILE.ply knn K [TRUTH.ply]
  open3d_normals.py estimate FILE.ply hybrid R MAX_NN [TRUTH.ply]
      prints "points seconds_total seconds_load [mean_error_degrees]" (in process)
  open3d_normals.py error ESTIMATED.ply TRUTH.ply
      prints the mean and percentiles of the angle (degrees, sign ignored) between the
      normals of two files, over points whose true normal is non-zero

Threads: Open3D uses OpenMP, so OMP_NUM_THREADS sets them.
"""
import sys
import time

import numpy as np
import open3d as o3d


def angle_errors(estimated, truth):
    truth = np.asarray(truth)
    estimated = np.asarray(estimated)
    keep = np.linalg.norm(truth, axis=1) > 0
    a, b = estimated[keep], truth[keep]
    cross = np.linalg.norm(np.cross(a, b), axis=1)
    dot = np.abs(np.sum(a * b, axis=1))
    return np.degrees(np.arctan2(cross, dot))


def main(argv):
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    if argv[1] == "error":
        est = o3d.io.read_point_cloud(argv[2])
        truth = o3d.io.read_point_cloud(argv[3])
        e = angle_errors(est.normals, truth.normals)
        print(f"mean {e.mean():.3f} median {np.median(e):.3f} p90 {np.percentile(e, 90):.3f} "
              f"p99 {np.percentile(e, 99):.3f} (degrees, {e.size} points)")
        return 0
    path, mode = argv[2], argv[3]
    start = time.perf_counter()
    cloud = o3d.io.read_point_cloud(path)
    loaded = time.perf_counter()
    if mode == "knn":
        param = o3d.geometry.KDTreeSearchParamKNN(int(argv[4]))
        rest = argv[5:]
    else:
        param = o3d.geometry.KDTreeSearchParamHybrid(radius=float(argv[4]), max_nn=int(argv[5]))
        rest = argv[6:]
    cloud.estimate_normals(search_param=param)
    done = time.perf_counter()
    line = f"{len(cloud.points)} {done - start:.3f} {loaded - start:.3f}"
    if rest:
        truth = o3d.io.read_point_cloud(rest[0])
        line += f" {angle_errors(cloud.normals, truth.normals).mean():.3f}"
    print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
