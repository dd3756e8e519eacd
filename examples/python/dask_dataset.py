#!/usr/bin/env python3
"""A folder of KITTI scans segmented on a Dask cluster: one label file per scan, and the C++
evaluator's figures for the scans that have labels.

    python3 examples/python/dask_dataset.py SCANS_DIR OUT_DIR [--scheduler tcp://host:8786]
        [--sensor-height 1.73] [--workers 2]

Without --scheduler it starts a LocalCluster of --workers processes on this machine. On a real
cluster, start `dask scheduler` on one machine and `dask worker tcp://host:8786` on the others
(each with this package installed: `pip install .`), make SCANS_DIR and OUT_DIR paths every worker
sees (a shared file system), and pass --scheduler tcp://host:8786: the code is the same. The
segmenter travels to the workers pickled (by its parameters); each task reads, segments and
writes one scan (plane_ground.dataset.segment_scan).
"""

import argparse
import json
import pathlib
import sys

from dask.distributed import Client, LocalCluster

import plane_ground as pg
from plane_ground.dataset import segment_scan, summarize


def run(scans_dir, out_dir, client, params):
    scans = sorted(str(p) for p in pathlib.Path(scans_dir).glob("*.bin"))
    if not scans:
        raise SystemExit(f"no .bin scans in {scans_dir}")
    pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
    segmenter = client.scatter(pg.GroundSegmenter(params), broadcast=True)
    futures = client.map(segment_scan, [segmenter] * len(scans), scans, [str(out_dir)] * len(scans))
    rows = client.gather(futures)
    return rows, summarize(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scans_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster processes")
    parser.add_argument("--sensor-height", type=float, default=1.73, help="metres")
    args = parser.parse_args(argv)
    params = pg.PlaneFitParams()
    params.sensor_height_m = args.sensor_height
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                     processes=True, dashboard_address=None))
    with client:
        rows, summary = run(args.scans_dir, args.out_dir, client, params)
    json.dump(summary, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
