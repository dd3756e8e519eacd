"""python -m plane_ground bag IN OUT --topic /points [--split]: see plane_ground.bag."""

from __future__ import annotations

import argparse
import sys

from . import PlaneFitParams
from .bag import BagError, segment_bag


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m plane_ground",
                                     description="plane_ground from the command line")
    commands = parser.add_subparsers(dest="command", required=True)
    bag = commands.add_parser("bag", help="segment the point clouds of a ROS 1 or ROS 2 bag",
                              description=__import__("plane_ground.bag").bag.__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    bag.add_argument("source", help="ROS 1 .bag file or ROS 2 bag folder")
    bag.add_argument("target", help="the new bag (same format); must not exist")
    bag.add_argument("--topic", required=True, help="the sensor_msgs/PointCloud2 topic")
    bag.add_argument("--split", action="store_true",
                     help="write <topic>/ground and <topic>/obstacles instead of a label field")
    bag.add_argument("--config", help="PlaneFitParams as YAML (the tools' --config format)")
    bag.add_argument("--sensor-height", type=float, help="sensor height above the ground (m)")
    bag.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        params = PlaneFitParams.load(args.config) if args.config else PlaneFitParams()
        if args.sensor_height is not None:
            params.sensor_height_m = args.sensor_height
        params.validate()
        count = segment_bag(args.source, args.target, args.topic, params, split=args.split,
                            progress=not args.quiet)
    except (BagError, ValueError, OSError) as error:
        print(f"plane_ground bag: error: {error}", file=sys.stderr)
        return 1
    print(f"{count} clouds segmented into {args.target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
