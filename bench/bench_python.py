#!/usr/bin/env python3
"""What the Python binding adds to the core's time, in one process: each scan is segmented through
plane_ground.GroundSegmenter.segment() (array checks, the C++ call, the result's arrays) and its
wall time set against that of the C++ call inside it (Result.core_ms, the same call timed in C++).
Prints the median ratio over the runs, per scan.

    python3 bench/bench_python.py [--data ../shared/data] [--runs 200]
"""

import os

# NumPy's OpenBLAS threads spin on the cores between calls; this measures one core's work.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import pathlib  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import plane_ground as pg  # noqa: E402

SCANS = [("kitti00", "semantickitti/00/velodyne/000000.bin", 1.73),
         ("nuscenes1072", "nuscenes/1072/velodyne", 1.84)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=str(pathlib.Path(__file__).resolve().parents[2]
                                              / "shared" / "data"))
    parser.add_argument("--runs", type=int, default=200)
    args = parser.parse_args()
    for name, relative, height in SCANS:
        path = pathlib.Path(args.data) / relative
        if path.is_dir():
            path = sorted(path.glob("*.bin"))[0]
        if not path.exists():
            print(f"{name}: SKIPPED ({path} not found)")
            continue
        points = pg.read_kitti_bin(str(path))
        segmenter = pg.GroundSegmenter(sensor_height_m=height)
        for _ in range(10):
            segmenter.segment(points)  # warm-up: buffers grown, caches warm
        ratios, walls = [], []
        for _ in range(args.runs):
            start = time.perf_counter()
            result = segmenter.segment(points)
            wall_ms = (time.perf_counter() - start) * 1e3
            ratios.append(wall_ms / result.core_ms)
            walls.append(wall_ms)
        print(f"{name}: {points.shape[0]} points, Python call {statistics.median(walls):.3f} ms, "
              f"binding / core {statistics.median(ratios):.4f} (median of {args.runs})")


if __name__ == "__main__":
    main()
