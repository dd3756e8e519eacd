#!/usr/bin/env python3
"""Per-scan time of one build against another's, from their plane_ground_bench binaries.

Runs the two binaries in turn, round after round, on the benchmarks the filter selects (each
round: --benchmark_repetitions of --benchmark_min_time each), and reports per benchmark

  * the ratio of the smallest times (B / A): on a shared machine every disturbance makes a run
    slower, never faster, so the smallest of many runs is the steadiest estimate of each build's
    own time;
  * the median over rounds of the ratio of each round's smallest times (paired: the two builds'
    runs of one round are seconds apart, under the same load).

Usage (from the repository root; the reference build in a worktree, say):

  git worktree add --detach /tmp/ref 89ee20f
  cmake -S /tmp/ref -B /tmp/ref/build -G Ninja -DCMAKE_BUILD_TYPE=Release
  ninja -C /tmp/ref/build plane_ground_bench
  python3 bench/compare_builds.py /tmp/ref/build/bin/plane_ground_bench \\
      build/bin/plane_ground_bench --filter 'planefit_filter/kitti00' --rounds 10

PLANE_GROUND_DATA_DIR (default ../shared/data) is passed on to both: the real scans' benchmarks
skip without it.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys


def run_once(binary, args, env):
    """One run of `binary`: {benchmark name: [real time of each repetition, ms]}."""
    command = [binary, "--benchmark_filter=" + args.filter,
               "--benchmark_min_time=%g" % args.min_time,
               "--benchmark_repetitions=%d" % args.repetitions, "--benchmark_format=json"]
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        sys.exit("%s failed (%d):\n%s" % (binary, done.returncode, done.stderr))
    report = json.loads(done.stdout[done.stdout.index("{"):])
    times = {}
    for run in report["benchmarks"]:
        if run.get("run_type") != "iteration" or run.get("error_occurred"):
            continue
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[run.get("time_unit", "ns")]
        times.setdefault(run["run_name"], []).append(run["real_time"] * scale)
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("reference", help="build A's plane_ground_bench")
    parser.add_argument("candidate", help="build B's plane_ground_bench")
    parser.add_argument("--filter", default="planefit_filter/(kitti00|nuscenes1072|ouster128)",
                        help="benchmark name regex, as --benchmark_filter (default: the filters "
                             "on the three real scans, 1 and 2 threads)")
    parser.add_argument("--rounds", type=int, default=8, help="rounds of A then B (default 8)")
    parser.add_argument("--repetitions", type=int, default=5,
                        help="repetitions per run (default 5)")
    parser.add_argument("--min-time", type=float, default=0.3,
                        help="seconds per repetition (default 0.3)")
    args = parser.parse_args()
    if args.rounds < 1 or args.repetitions < 1 or not args.min_time > 0:
        parser.error("--rounds and --repetitions must be >= 1, --min-time > 0")
    env = dict(os.environ)
    env.setdefault("PLANE_GROUND_DATA_DIR",
                   os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
                                "data"))
    all_a, all_b, paired = {}, {}, {}
    for _ in range(args.rounds):
        a, b = run_once(args.reference, args, env), run_once(args.candidate, args, env)
        for name in a:
            if name not in b:
                continue
            all_a.setdefault(name, []).extend(a[name])
            all_b.setdefault(name, []).extend(b[name])
            paired.setdefault(name, []).append(min(b[name]) / min(a[name]))
    if not paired:
        sys.exit("no benchmark ran in both builds (filter %r)" % args.filter)
    print("%-48s %9s %9s %8s %8s" % ("benchmark (ms per scan)", "A min", "B min", "B/A min",
                                      "B/A med"))
    for name in sorted(paired):
        best_a, best_b = min(all_a[name]), min(all_b[name])
        print("%-48s %9.3f %9.3f %8.4f %8.4f" % (name, best_a, best_b, best_b / best_a,
                                                  statistics.median(paired[name])))
    print("%d rounds of %d repetitions x %g s per build" % (args.rounds, args.repetitions,
                                                          args.min_time))


if __name__ == "__main__":
    main()
