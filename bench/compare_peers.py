#!/usr/bin/env python3
"""Side-by-side comparison of plane_ground with Patchwork++, PatchWork and linefit, on real scans.

    python3 bench/compare_peers.py [--data ../shared/data] [--build build] [--venv .venv-peers]
                                   [--threads 1,2] [--repeat 3] [--min-scans 20] [--all-methods]
                                   [--json OUT.json]
    python3 bench/compare_peers.py --perturb LIST|all [--data ...] [--build ...] [--json OUT.json]

What it does, in one run so that speed ratios mean something on a shared, noisy machine:
  1. creates a virtual environment and pip-installs the peers pinned in bench/requirements-peers.txt
     (pypatchworkpp: Patchwork++ and classic PatchWork; linefit; numpy), one at a time, so that a
     package that fails to install is reported and the others still run;
  2. for every labelled sequence of the data folder (<preset>/<sequence>/{velodyne,labels}, and the
     <sensor>/<scenario> folders of a simulated dataset, plane_ground_segment --simulate-dataset,
     every method told the sensor preset's mount height, planefit run with the preset) and
     every round, runs build/bin/plane_ground_eval on the sequence, then the peers on the same scans
     (interleaved, sequence by sequence), timing only the segmentation call with time.perf_counter;
  3. scores the peers with the project's rule (src/eval/metrics.cpp, Patchwork++'s rule: vegetation,
     unlabeled and outliers left out of the counts, (0,0,0) padding dropped, per-frame precision,
     recall, F1 and accuracy, mean over a sequence's frames), prints per sequence F1 and ms/scan of
     every method, the ratio Patchwork++ ms / planefit ms, and checks the peers' F1 against the
     figures of ../shared/data/README.md.
  With --threads 1,2 (the default) planefit is timed at each thread count in the same run
  ("planefit 2t"), with its own ratio; its labels must not change with the thread count.

Timing: the peers' objects are built, and their input arrays laid out the way their bindings take
them, outside the timed call. Scores come from one pass over a sequence through a fresh object (the
README's protocol). Times come from the sequence's scans repeated to at least --min-scans calls
through one object (plane_ground_eval gets a folder of links to the scans, repeated alike), because
a first call is slower (Patchwork++: about 17 ms more on a KITTI scan, its buffers being set up) and
the KITTI sequences hold 3 scans and 1. A round's figure is the mean over those calls; with
--repeat R the reported ms/scan is the smallest of the R round means (the least disturbed round),
for every method alike. Patchwork++ and PatchWork are single-threaded (pypatchworkpp has no OpenMP;
the peers run with OMP_NUM_THREADS=1 and friends anyway). linefit starts its own std::threads inside
each call, with its built-in thread count: it reads n_threads only from a TOML file, and a partial
file changes its other defaults too (its sensor height falls back to 0.4 m), so it runs as shipped.

Perturbation mode (--perturb LIST|all): accuracy, not speed, under the mount perturbations of
include/plane_ground/eval/perturb.h (the reference; src/eval/perturb.cpp), the cases of plane_ground_eval
--perturb in the same order: none; the told sensor height off by -1.0, -0.5, +0.5, +0.8, +1.5 m;
vehicle_frame (z += the nominal height: ground at z = 0); origin_raised_0.8 (z -= 0.8 m); pitch -10,
3, 6, 10, 15, 20, 30 degrees; roll 5, 10, 20; yaw90; upside_down; drop50, drop90. LIST is a
comma-separated choice of them ("none" is added if missing). For every labelled sequence,
planefit runs through plane_ground_eval SEQ --method planefit --threads 1 --perturb LIST (one call
for all cases), and the worker applies the same perturbations in numpy to the same scans (padding
dropped first; then points dropped by a splitmix64 hash of their index, rotated by Rz(yaw) Ry(pitch)
Rx(roll) in float64 the way Eigen computes it, turned over, shifted in z, cast to float32;
intensity kept) and runs Patchwork++ and PatchWork on them, told sensor height = the preset's +
the case's offset, through fresh objects per case, one scored pass, no timing (--threads,
--repeat and --min-scans do not apply; linefit is not run: it cannot be told a height). Scored as
above. The table has a row per case: per sequence the F1 of planefit / Patchwork++ / PatchWork,
their mean over the sequences, each method's change from its own "none" mean, and the frames
where a method predicted no ground at all. Checks: the worker tests its port against figures
worked out by hand (perturbation_self_check), and per sequence and case the driver compares the
frame count, the point count (points_sum) and the told height of plane_ground_eval's JSON with
the Python side's; a failure is printed as a note. --json writes it all, one entry per case,
sequence and method.

The script itself needs only the standard library; the peers run in a child process under the
virtual environment's interpreter (this file again, with --worker).
"""

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
REQUIREMENTS = Path(__file__).resolve().parent / "requirements-peers.txt"

# Preset -> (sensor height in metres, label dtype). Heights: ../shared/data/README.md, and the
# defaults of plane_ground_eval (src/eval/metrics.cpp default_sensor_height), so both sides use the same.
PRESETS = {
    "semantickitti": (1.73, "uint32"),
    "nuscenes": (1.84, "uint8"),
    "rellis3d": (1.3, "uint32"),
}

# Class maps of src/eval/metrics.cpp (classify_label), Patchwork++ rule: ground, left out of the counts.
GROUND_CLASSES = {
    "semantickitti": (40, 44, 48, 49, 60, 72),
    "nuscenes": (24, 25, 26, 27),
    "rellis3d": (1, 3, 10, 23, 31, 33, 34),
}
IGNORED_CLASSES = {  # vegetation is ignored under the Patchwork++ rule
    "semantickitti": (0, 1, 70),
    "nuscenes": (0, 30, 31),
    "rellis3d": (0, 4, 19),
}

# The height-threshold baseline of the data README: ground = z below -(sensor height - 0.28 m).
HEIGHT_THRESHOLD_MARGIN_M = 0.28

# F1 (percent, Patchwork++ rule) of ../shared/data/README.md, to validate the scoring against.
README_F1 = {
    "semantickitti/00": {
        "height": 97.50,
        "patchworkpp": 99.01,
        "patchwork": 98.85,
        "linefit": 93.56,
    },
    "semantickitti/spvnas": {
        "height": 91.44,
        "patchworkpp": 98.42,
        "patchwork": 98.19,
        "linefit": 81.90,
    },
    "nuscenes/1072": {"height": 91.19, "patchworkpp": 92.27, "patchwork": 95.92, "linefit": 84.70},
}
# The README rounds to 0.01: a reproduced figure is within half of that.
README_TOLERANCE = 0.005
# Patchwork's built-in sensor height (pypatchworkpp Parameters().sensor_height). The README's
# height-threshold F1 on the KITTI scans is reproduced with it, not with 1.73 m: the validation
# shows the threshold at this height too, so that the difference is explained, not just flagged.
PATCHWORK_DEFAULT_HEIGHT_M = 1.723

PEERS = ("patchworkpp", "patchwork", "linefit", "planefit_py")
LABEL = {
    "planefit": "planefit",
    "planefit_t2": "planefit 2t",
    "planefit_t3": "planefit 3t",
    "planefit_t4": "planefit 4t",
    "ransac": "RANSAC",
    "gpf": "GPF",
    "rgpf": "R-GPF",
    "patchworkpp": "Patchwork++",
    "patchwork": "PatchWork",
    "linefit": "linefit",
    "height": "height thr.",
    "planefit_py": "planefit py",
}
PIP_PACKAGE = {"patchworkpp": "pypatchworkpp", "patchwork": "pypatchworkpp", "linefit": "linefit",
               "planefit_py": "plane_ground"}
# planefit through its own Python package (pip install of this repository), timed in the worker
# beside pypatchworkpp: Python against Python, in one process.
REPOSITORY = Path(__file__).resolve().parents[1]

# Single thread where the peer allows it; set before the worker imports numpy.
SINGLE_THREAD_ENV = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
}


class Failure(Exception):
    """An error the user can fix; printed without a traceback."""


# ----------------------------------------------------------------------------------------------
# Scoring: a line-for-line port of src/eval/metrics.cpp (score_frame, Confusion, MeanMetrics).
def score_frame(np, xyz, predicted, labels, preset):
    """Confusion counts (tp, fp, tn, fn) of one frame; `predicted`: bool array, True = ground."""
    if not (len(xyz) == len(predicted) == len(labels)):
        raise ValueError(
            f"score_frame: {len(xyz)} points, {len(predicted)} predictions and "
            f"{len(labels)} labels must match"
        )
    padding = (xyz[:, 0] == 0) & (xyz[:, 1] == 0) & (xyz[:, 2] == 0)
    counted = ~padding & ~np.isin(labels, IGNORED_CLASSES[preset])
    truth = np.isin(labels, GROUND_CLASSES[preset])[counted]
    pred = np.asarray(predicted, dtype=bool)[counted]
    tp = int(np.count_nonzero(pred & truth))
    fp = int(np.count_nonzero(pred & ~truth))
    fn = int(np.count_nonzero(~pred & truth))
    tn = int(np.count_nonzero(~pred & ~truth))
    return tp, fp, tn, fn


def frame_metrics(tp, fp, tn, fn):
    """Precision, recall, F1, accuracy with metrics.cpp's conventions for empty denominators."""
    # Nothing predicted ground: precise only when there was no ground to find (src/eval/metrics.cpp).
    precision = tp / (tp + fp) if tp + fp else (1.0 if tp + fn == 0 else 0.0)
    recall = tp / (tp + fn) if tp + fn else 1.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0
    counted = tp + fp + tn + fn
    accuracy = (tp + tn) / counted if counted else 1.0
    return precision, recall, f1, accuracy


def mean_metrics(frames):
    n = len(frames)
    if n == 0:
        return {"precision": 0.0, "recall": 0.0, "f1": 0.0, "accuracy": 0.0}
    keys = ("precision", "recall", "f1", "accuracy")
    return {k: sum(f[i] for f in frames) / n for i, k in enumerate(keys)}


# ----------------------------------------------------------------------------------------------
# Perturbations: a port of src/eval/perturb.cpp (include/plane_ground/eval/perturb.h, the reference), the
# suite plane_ground_eval --perturb runs, in its order. Fields as in struct Perturbation; the C++
# holds them as float, so they are read through float32 where they touch the cloud.
def _perturbation(name, told=0.0, shift_heights=0.0, shift_m=0.0, roll=0.0, pitch=0.0, yaw=0.0,
                  upside_down=False, drop=0.0):
    return {"name": name, "told_height_offset_m": told, "shift_heights": shift_heights,
            "shift_m": shift_m, "roll_deg": roll, "pitch_deg": pitch, "yaw_deg": yaw,
            "upside_down": upside_down, "drop_fraction": drop}


PERTURBATIONS = (
    [_perturbation("none")]
    + [_perturbation(f"height{d:+.1f}", told=d) for d in (-1.0, -0.5, 0.5, 0.8, 1.5)]
    + [_perturbation("vehicle_frame", shift_heights=1.0),
       _perturbation("origin_raised_0.8", shift_m=-0.8),
       _perturbation("pitch-10", pitch=-10.0)]
    + [_perturbation(f"pitch{d}", pitch=float(d)) for d in (3, 6, 10, 15, 20, 30)]
    + [_perturbation(f"roll{d}", roll=float(d)) for d in (5, 10, 20)]
    + [_perturbation("yaw90", yaw=90.0), _perturbation("upside_down", upside_down=True)]
    + [_perturbation(f"drop{d}", drop=d / 100) for d in (50, 90)]
)
PERTURBATION_BY_NAME = {p["name"]: p for p in PERTURBATIONS}
_U64 = (1 << 64) - 1


def f32(x):
    """`x` rounded to float32 (as the C++ stores it), back as a Python float; standard library."""
    import struct

    return struct.unpack("<f", struct.pack("<f", x))[0]


def keeps_point(index, drop_fraction):
    """perturb.cpp keeps_point in plain Python integers: splitmix64 of the index, as [0, 1)."""
    z = (index + 0x9E3779B97F4A7C15) & _U64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _U64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _U64
    z ^= z >> 31
    return (z >> 11) * 2.0**-53 >= f32(drop_fraction)


def keeps_mask(np, n, drop_fraction):
    """keeps_point for indices 0..n-1 at once, in numpy uint64 arithmetic (wrapping, as in C++)."""
    z = np.arange(n, dtype=np.uint64) + np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z ^= z >> np.uint64(31)
    return (z >> np.uint64(11)).astype(np.float64) * 2.0**-53 >= f32(drop_fraction)


def rotation_matrix(p):
    """Rz(yaw) Ry(pitch) Rx(roll) in float64, computed as Eigen computes it in perturb.cpp: the
    product of AngleAxisd's is a quaternion product, turned into a matrix by
    Quaternion::toRotationMatrix (the suite rotates about one axis, where the order of the
    quaternion product's terms cannot change a bit)."""
    import math

    deg = math.pi / 180.0

    def quat(angle_deg, axis):
        half = 0.5 * (f32(angle_deg) * deg)
        s = math.sin(half)
        return (math.cos(half), s * axis[0], s * axis[1], s * axis[2])

    def mul(a, b):  # Eigen's quat_product, (w, x, y, z)
        return (a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                a[0] * b[2] + a[2] * b[0] + a[3] * b[1] - a[1] * b[3],
                a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1])

    w, x, y, z = mul(mul(quat(p["yaw_deg"], (0, 0, 1)), quat(p["pitch_deg"], (0, 1, 0))),
                     quat(p["roll_deg"], (1, 0, 0)))
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return ((1 - (tyy + tzz), txy - twz, txz + twy),
            (txy + twz, 1 - (txx + tzz), tyz - twx),
            (txz - twy, tyz + twx, 1 - (txx + tyy)))


def told_height(p, nominal_height_m):
    """The sensor height (m) a method is told: nominal + told_height_offset_m."""
    return nominal_height_m + p["told_height_offset_m"]


def apply_perturbation(np, p, nominal_height_m, points, labels):
    """perturb.cpp apply_perturbation: points (N, >= 3) float32, x, y, z first (the other columns,
    the intensity, are kept), labels (N,); returns the perturbed copies. Order: drop, rotate,
    upside down, shift in z; the arithmetic in float64, the result cast to float32."""
    if p["drop_fraction"] > 0:
        keep = keeps_mask(np, len(points), p["drop_fraction"])
        points, labels = points[keep], labels[keep]
    r = rotation_matrix(p)
    x, y, z = (points[:, k].astype(np.float64) for k in range(3))
    q = [x * r[i][0] + y * r[i][1] + z * r[i][2] for i in range(3)]  # Eigen's order of the sums
    if p["upside_down"]:
        q = [q[0], -q[1], -q[2]]
    q[2] = q[2] + (f32(p["shift_heights"]) * f32(nominal_height_m) + f32(p["shift_m"]))
    out = np.array(points, dtype=np.float32, copy=True)
    for k in range(3):
        out[:, k] = q[k].astype(np.float32)
    return out, np.array(labels, copy=True)


def perturbation_self_check(np):
    """Checks the port against figures worked out by hand from perturb.h / perturb.cpp; returns the
    list of failures (empty: all good)."""
    import math

    bad = []

    def expect(what, got, want, tol=2e-6):
        got, want = np.asarray(got, dtype=np.float64), np.asarray(want, dtype=np.float64)
        if got.shape != want.shape or not np.all(np.abs(got - want) <= tol * (1 + np.abs(want))):
            bad.append(f"{what}: got {got.tolist()}, expected {want.tolist()}")

    names = [p["name"] for p in PERTURBATIONS]
    suite = ("none height-1.0 height-0.5 height+0.5 height+0.8 height+1.5 vehicle_frame "
             "origin_raised_0.8 pitch-10 pitch3 pitch6 pitch10 pitch15 pitch20 pitch30 roll5 "
             "roll10 roll20 yaw90 upside_down drop50 drop90").split()
    if names != suite:
        bad.append(f"suite {names} differs from perturb.cpp's {suite}")
    # splitmix64 of index 0 is its well-known first output for seed 0.
    z = (0x9E3779B97F4A7C15 ^ (0x9E3779B97F4A7C15 >> 30)) * 0xBF58476D1CE4E5B9 & _U64
    z = (z ^ (z >> 27)) * 0x94D049BB133111EB & _U64
    if z ^ (z >> 31) != 0xE220A8397B1DCDAF:
        bad.append("splitmix64(0) is not 0xE220A8397B1DCDAF")
    u0 = (0xE220A8397B1DCDAF >> 11) * 2.0**-53  # 0.883...: kept by drop50, dropped by drop90
    if not (keeps_point(0, 0.5) and not keeps_point(0, 0.9) and 0.88 < u0 < 0.89):
        bad.append(f"keeps_point(0): u = {u0}, expected kept at 0.5 and dropped at 0.9")
    n = 100000
    for frac in (0.5, 0.9):
        mask = keeps_mask(np, n, frac)
        if mask[:2000].tolist() != [keeps_point(i, frac) for i in range(2000)]:
            bad.append(f"keeps_mask({frac}) differs from keeps_point on indices 0..1999")
        kept = int(mask.sum())  # binomial: standard deviation < 160 of 100000
        if abs(kept - n * (1 - frac)) > 800:
            bad.append(f"drop{frac}: {kept} of {n} kept, expected about {n * (1 - frac):.0f}")
    pts = np.array([[10, 0, 0, 0.5], [0, 10, 0, 0.25], [1, 2, -1.73, 7], [5, 0, -1.73, 1]],
                   dtype=np.float32)
    lab = np.arange(4, dtype=np.uint32)
    c, s = math.cos(math.radians(10)), math.sin(math.radians(10))
    c30, s30 = math.cos(math.radians(30)), math.sin(math.radians(30))
    hand = {  # name: expected x, y, z of the four points (nominal height 1.73 m)
        "none": pts[:, :3],
        "height+1.5": pts[:, :3],
        "pitch10": [[10 * c, 0, -10 * s], [0, 10, 0], [c - 1.73 * s, 2, -s - 1.73 * c],
                    [5 * c - 1.73 * s, 0, -5 * s - 1.73 * c]],
        "pitch-10": [[10 * c, 0, 10 * s], [0, 10, 0], [c + 1.73 * s, 2, s - 1.73 * c],
                     [5 * c + 1.73 * s, 0, 5 * s - 1.73 * c]],
        "pitch30": [[10 * c30, 0, -10 * s30], [0, 10, 0], [c30 - 1.73 * s30, 2, -s30 - 1.73 * c30],
                    [5 * c30 - 1.73 * s30, 0, -5 * s30 - 1.73 * c30]],
        "roll10": [[10, 0, 0], [0, 10 * c, 10 * s], [1, 2 * c + 1.73 * s, 2 * s - 1.73 * c],
                   [5, 1.73 * s, -1.73 * c]],
        "yaw90": [[0, 10, 0], [-10, 0, 0], [-2, 1, -1.73], [0, 5, -1.73]],
        "upside_down": [[10, 0, 0], [0, -10, 0], [1, -2, 1.73], [5, 0, 1.73]],
        "vehicle_frame": [[10, 0, 1.73], [0, 10, 1.73], [1, 2, 0], [5, 0, 0]],
        "origin_raised_0.8": [[10, 0, -0.8], [0, 10, -0.8], [1, 2, -2.53], [5, 0, -2.53]],
    }
    for name, want in hand.items():
        got, got_labels = apply_perturbation(np, PERTURBATION_BY_NAME[name], 1.73, pts, lab)
        expect(f"{name} on 4 points", got[:, :3], want)
        expect(f"{name}: intensity kept", got[:, 3], pts[:, 3], 0)
        if got_labels.tolist() != lab.tolist() or got.dtype != np.float32:
            bad.append(f"{name}: labels or dtype changed")
    # Under the sensor, a vehicle frame puts the ground at exactly 0 (1.73f - 1.73f in double).
    if apply_perturbation(np, PERTURBATION_BY_NAME["vehicle_frame"], 1.73, pts, lab)[0][3, 2] != 0:
        bad.append("vehicle_frame: z = -1.73 is not moved to exactly 0")
    big = np.random.default_rng(0).normal(0, 20, (n, 4)).astype(np.float32)
    for name in ("drop50", "drop90"):
        got, got_labels = apply_perturbation(np, PERTURBATION_BY_NAME[name], 1.73, big,
                                             np.arange(n, dtype=np.uint32))
        frac = PERTURBATION_BY_NAME[name]["drop_fraction"]
        want = [i for i in range(3000) if keeps_point(i, frac)]
        if (got_labels[:len(want)].tolist() != want[:len(got_labels)]
                or not np.array_equal(got, big[got_labels])):
            bad.append(f"{name}: kept points are not the keeps_point ones, unchanged, in order")
    for name, want in (("height-1.0", 0.73), ("height+0.8", 2.53), ("none", 1.73)):
        if abs(told_height(PERTURBATION_BY_NAME[name], 1.73) - want) > 1e-9:
            bad.append(f"{name}: told height {told_height(PERTURBATION_BY_NAME[name], 1.73)}")
    return bad


# ----------------------------------------------------------------------------------------------
# Worker: runs inside the virtual environment, one sequence, one round.
def read_frames(np, seq_dir, preset):
    """(name, xyzi float32 (N,4), labels uint32 (N,)) per labelled scan, (0,0,0) padding dropped as
    plane_ground_eval drops it, so that every method sees the same points."""
    label_dtype = np.uint32 if PRESETS[preset][1] == "uint32" else np.uint8
    frames = []
    for bin_path in sorted((seq_dir / "velodyne").glob("*.bin")):
        label_path = seq_dir / "labels" / (bin_path.stem + ".label")
        if not label_path.exists():
            print(f"warning: {bin_path}: no label file {label_path}, frame skipped",
                  file=sys.stderr)
            continue
        raw = np.fromfile(bin_path, dtype=np.float32)
        if raw.size % 4:
            raise Failure(f"{bin_path}: {raw.size * 4} bytes is not a whole number of 16-byte "
                          "points")
        xyzi = raw.reshape(-1, 4)
        label_bytes = label_path.stat().st_size
        if label_bytes % np.dtype(label_dtype).itemsize:
            raise Failure(f"{label_path}: {label_bytes} bytes is not a whole number of labels")
        labels = np.fromfile(label_path, dtype=label_dtype).astype(np.uint32)
        if label_dtype == np.uint32:
            labels &= 0xFFFF  # instance id in the upper half
        if len(labels) != len(xyzi):
            raise Failure(
                f"{label_path}: {len(labels)} labels for the {len(xyzi)} points of {bin_path}"
            )
        keep = ~((xyzi[:, 0] == 0) & (xyzi[:, 1] == 0) & (xyzi[:, 2] == 0))
        frames.append((bin_path.name, np.ascontiguousarray(xyzi[keep]), labels[keep]))
    return frames


def run_worker(args):
    import numpy as np  # only in the virtual environment

    seq_dir, preset, height = Path(args.worker), args.preset, args.sensor_height
    wanted = [p for p in args.peers.split(",") if p]
    out = {"versions": {}, "methods": {}, "errors": {}}
    try:
        from importlib.metadata import version

        for package in ("numpy", "pypatchworkpp", "linefit", "plane_ground"):
            try:
                out["versions"][package] = version(package)
            except Exception:  # not installed: reported by the caller
                pass
    except ImportError:
        pass

    # Peers built once per sequence and fed its scans in order, as a driver would: Patchwork++'s
    # TGR keeps elevation and flatness statistics across frames, and the README's figures are
    # reproduced only this way (a fresh object per scan scores 0.16 F1 lower on nuscenes/1072).
    segmenters = {}
    if "patchworkpp" in wanted or "patchwork" in wanted:
        try:
            import pypatchworkpp
        except ImportError as e:
            for p in ("patchworkpp", "patchwork"):
                if p in wanted:
                    out["errors"][p] = f"cannot import pypatchworkpp: {e}"
        else:
            if "patchworkpp" in wanted:
                params = pypatchworkpp.Parameters()
                params.sensor_height = height
                segmenters["patchworkpp"] = pypatchworkpp.patchworkpp(params)
            if "patchwork" in wanted:
                params = pypatchworkpp.PatchworkParams()
                params.sensor_height = height
                segmenters["patchwork"] = pypatchworkpp.patchwork(params)
    if "linefit" in wanted:
        try:
            # The package's own extension module: linefit.ground_seg.run() converts the array
            # (float32, then float64 inside the binding) on every call; converting once outside the
            # timed call leaves only the segmentation (and its result list) in the timing.
            import linefit_bind

            segmenters["linefit"] = linefit_bind.ground_seg()
        except ImportError as e:
            out["errors"]["linefit"] = f"cannot import linefit: {e}"

    if "planefit_py" in wanted:
        try:
            import plane_ground

            segmenters["planefit_py"] = (
                plane_ground.GroundSegmenter(plane_ground.PlaneFitParams.for_sensor(
                    args.sensor_preset)) if args.sensor_preset else
                plane_ground.GroundSegmenter(sensor_height_m=height))
        except ImportError as e:
            out["errors"]["planefit_py"] = f"cannot import plane_ground: {e}"

    frames = read_frames(np, seq_dir, preset)
    threshold = np.float32(-(height - HEIGHT_THRESHOLD_MARGIN_M))
    alt_threshold = np.float32(-(PATCHWORK_DEFAULT_HEIGHT_M - HEIGHT_THRESHOLD_MARGIN_M))
    alt_frames = []  # height threshold at Patchwork's default height, for the validation only
    names = [n for n in PEERS if n in segmenters] + ["height"]
    per_frame = {n: [] for n in names}
    ms = {n: [] for n in names}
    # Patchwork++ and PatchWork time themselves too (getTimeTaken, microseconds). Patchwork++'s own
    # timer leaves out part of its call (about a third on the KITTI scans), so the table's figure is
    # the call's wall time, the cost a caller pays; the peer's own figure is reported beside it.
    self_ms = {n: [] for n in names}
    points = 0
    clock = time.perf_counter
    # Pass 0 is the scored one (a fresh object, the sequence in order); later passes only time, so
    # that a peer's first call on a fresh object (Patchwork++: about 17 ms more on a KITTI scan) is
    # spread over as many calls as plane_ground_eval's first call is.
    for pass_index in range(args.passes):
        scored = pass_index == 0
        for _, xyzi, labels in frames:
            xyz = xyzi[:, :3]
            points += len(xyzi) if scored else 0
            # Patchwork++ takes an Eigen::MatrixXf (column-major) by value: a Fortran-order array
            # makes the binding's unavoidable copy a plain one. x, y, z, intensity: Patchwork++'s
            # reflected-noise removal reads the intensity column.
            xyzi_f = np.asfortranarray(xyzi)
            xyz_d = np.ascontiguousarray(xyz, dtype=np.float64)
            for name in names:
                predicted = np.zeros(len(xyzi), dtype=bool)
                if name in ("patchworkpp", "patchwork"):
                    seg = segmenters[name]
                    start = clock()
                    seg.estimateGround(xyzi_f)
                    elapsed = clock() - start
                    self_ms[name].append(seg.getTimeTaken() / 1000.0)
                    predicted[np.asarray(seg.getGroundIndices(), dtype=np.int64).ravel()] = True
                elif name == "linefit":
                    seg = segmenters[name]
                    start = clock()
                    result = seg.run(xyz_d)
                    elapsed = clock() - start
                    predicted[:] = np.asarray(result, dtype=bool)
                elif name == "planefit_py":
                    # The (N, 4) float32 scan as read, x, y, z read in place.
                    seg = segmenters[name]
                    start = clock()
                    result = seg.segment(xyzi)
                    elapsed = clock() - start
                    predicted[:] = result.labels.astype(bool)
                else:  # height threshold
                    z = xyzi[:, 2]
                    start = clock()
                    predicted = z < threshold
                    elapsed = clock() - start
                ms[name].append(1000.0 * elapsed)
                if scored:
                    counts = score_frame(np, xyz, predicted, labels, preset)
                    per_frame[name].append(frame_metrics(*counts))
            if scored:
                alt = xyzi[:, 2] < alt_threshold
                alt_frames.append(frame_metrics(*score_frame(np, xyz, alt, labels, preset)))
    for name in names:
        m = mean_metrics(per_frame[name])
        m["frames"] = len(per_frame[name])
        m["ms_per_frame"] = sum(ms[name]) / len(ms[name]) if ms[name] else 0.0
        m["points_per_frame"] = points / len(frames) if frames else 0.0
        m["timed_calls"] = len(ms[name])
        if self_ms[name]:
            m["self_reported_ms_per_frame"] = sum(self_ms[name]) / len(self_ms[name])
        out["methods"][name] = m
    out["height_at_patchwork_default_f1"] = mean_metrics(alt_frames)["f1"]
    Path(args.out).write_text(json.dumps(out))
    return 0


def run_perturb_worker(args):
    """--perturb mode of the worker: every case of --perturb-cases on one sequence, one scored pass
    each through fresh Patchwork++ / PatchWork objects (the sequence in order), no timing."""
    import numpy as np  # only in the virtual environment

    seq_dir, preset, nominal = Path(args.worker), args.preset, args.sensor_height
    wanted = [p for p in args.peers.split(",") if p]
    cases = [PERTURBATION_BY_NAME[c] for c in args.perturb_cases.split(",") if c]
    out = {"versions": {}, "cases": {}, "errors": {}, "self_check": perturbation_self_check(np)}
    try:
        from importlib.metadata import version

        for package in ("numpy", "pypatchworkpp"):
            try:
                out["versions"][package] = version(package)
            except Exception:
                pass
    except ImportError:
        pass
    try:
        import pypatchworkpp
    except ImportError as e:
        pypatchworkpp = None
        for p in wanted:
            out["errors"][p] = f"cannot import pypatchworkpp: {e}"
    frames = read_frames(np, seq_dir, preset)
    for case in cases:
        height = told_height(case, nominal)
        perturbed = [apply_perturbation(np, case, nominal, xyzi, labels)
                     for _, xyzi, labels in frames]
        entry = {"told_sensor_height_m": height, "frames": len(perturbed),
                 "points": [len(x) for x, _ in perturbed], "methods": {}}
        for name in wanted if pypatchworkpp else ():
            try:
                if name == "patchworkpp":
                    params = pypatchworkpp.Parameters()
                    params.sensor_height = height
                    seg = pypatchworkpp.patchworkpp(params)
                else:
                    params = pypatchworkpp.PatchworkParams()
                    params.sensor_height = height
                    seg = pypatchworkpp.patchwork(params)
                scores, empty = [], 0
                for xyzi, labels in perturbed:
                    seg.estimateGround(np.asfortranarray(xyzi))
                    predicted = np.zeros(len(xyzi), dtype=bool)
                    predicted[np.asarray(seg.getGroundIndices(), dtype=np.int64).ravel()] = True
                    empty += not predicted.any()
                    scores.append(frame_metrics(*score_frame(np, xyzi[:, :3], predicted, labels,
                                                             preset)))
            except Exception as e:  # a peer refusing a perturbed scan is a result too
                entry["methods"][name] = {"error": f"{type(e).__name__}: {e}"}
                continue
            m = mean_metrics(scores)
            m.update(frames=len(scores), no_ground_frames=empty)
            entry["methods"][name] = m
        out["cases"][case["name"]] = entry
    Path(args.out).write_text(json.dumps(out))
    return 0


# ----------------------------------------------------------------------------------------------
# Driver: system interpreter, standard library only.
def machine_info():
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    cores = os.cpu_count() or 0
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = cores
    return {"cpu": model, "cores": cores, "usable_cores": usable, "kernel": platform.release()}


def load_average():
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def pinned_requirements(path):
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise Failure(f"{path}: cannot read the requirements ({e.strerror})")
    reqs = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            reqs.append(line)
    return reqs


def ensure_venv(venv, requirements):
    """Creates `venv` if needed and installs the pinned peers one by one. Returns (python, missing),
    where `missing` maps a pip requirement that failed to its error."""
    python = venv / "bin" / "python"
    if not python.exists():
        try:
            import ensurepip  # noqa: F401  (Debian ships it in python3-venv)
        except ImportError:
            raise Failure(
                "this Python has no ensurepip, so 'python3 -m venv' cannot install pip: on Debian "
                "install python3-venv (scripts/install_deps.sh does: apt-get install python3-venv)"
            )
        print(f"creating virtual environment {venv}", file=sys.stderr)
        r = subprocess.run([sys.executable, "-m", "venv", str(venv)], capture_output=True,
                           text=True)
        if r.returncode != 0 or not python.exists():
            raise Failure(
                f"python3 -m venv {venv} failed:\n{r.stderr.strip()}\n(on Debian: apt-get install "
                "python3-venv, as scripts/install_deps.sh does)"
            )
    missing = {}
    # This repository's Python package, for planefit timed the way the peers are.
    r = subprocess.run([str(python), "-m", "pip", "install", "--disable-pip-version-check", "-q",
                        str(REPOSITORY)], capture_output=True, text=True)
    if r.returncode != 0:
        tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
        missing["plane_ground"] = " / ".join(tail) or f"pip exit status {r.returncode}"
        print(f"warning: pip install {REPOSITORY} failed: {missing['plane_ground']}",
              file=sys.stderr)
    for req in pinned_requirements(requirements):
        r = subprocess.run(
            [str(python), "-m", "pip", "install", "--disable-pip-version-check", "-q", req],
            capture_output=True,
            text=True,
        )
        if r.returncode != 0:
            tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
            missing[req] = " / ".join(tail) or f"pip exit status {r.returncode}"
            print(f"warning: pip install {req} failed: {missing[req]}", file=sys.stderr)
    return python, missing


# Sequence name -> (sensor height in metres, sensor preset) for the sequences of a simulated dataset
# (plane_ground_segment --simulate-dataset: <sensor>/<scenario>/{velodyne,labels}, the simulator's
# SemanticKITTI classes): every method is told the sensor preset's mount height, and planefit runs
# with the preset (plane_ground_eval picks it from the folder name; the worker from --sensor-preset).
SIMULATED = {}


def preset_height(name):
    """A sensor preset's mount height (m), from its shipped file presets/<name>.yaml."""
    for line in (REPO / "presets" / f"{name}.yaml").read_text().splitlines():
        if line.startswith("sensor_height_m:"):
            return float(line.split(":", 1)[1].split("#", 1)[0])
    raise Failure(f"presets/{name}.yaml has no sensor_height_m")


def sequence_height(name, preset):
    return SIMULATED[name][0] if name in SIMULATED else PRESETS[preset][0]


def find_sequences(data):
    """Labelled sequences <preset>/<sequence>/{velodyne,labels} of the data folder, and those of
    a simulated dataset's sensor folders (<sensor>/<scenario>/...), sorted."""
    found = []
    for preset in PRESETS:  # the README's order: SemanticKITTI first
        pdir = data / preset
        if not pdir.is_dir():
            continue
        for seq in sorted(p for p in pdir.iterdir() if p.is_dir()):
            if (seq / "velodyne").is_dir() and (seq / "labels").is_dir():
                found.append((f"{preset}/{seq.name}", seq, preset))
    sensors = {p.stem for p in (REPO / "presets").glob("*.yaml")}
    for sdir in sorted(p for p in data.iterdir() if p.is_dir() and p.name in sensors):
        for seq in sorted(p for p in sdir.iterdir() if p.is_dir()):
            if (seq / "velodyne").is_dir() and (seq / "labels").is_dir():
                name = f"{sdir.name}/{seq.name}"
                SIMULATED[name] = (preset_height(sdir.name), sdir.name)
                found.append((name, seq, "semantickitti"))
    return found


def repeated_sequence(tmp, name, seq_dir, passes):
    """A sequence folder for plane_ground_eval holding the labelled scans of `seq_dir` `passes`
    times over (symbolic links named so that they sort pass by pass), named like the original
    (<preset>/<sequence>) so that the evaluator infers the same preset."""
    if passes == 1:
        return seq_dir
    out = Path(tmp) / "repeated" / name
    if out.exists():
        return out
    (out / "velodyne").mkdir(parents=True)
    (out / "labels").mkdir()
    for scan in sorted((seq_dir / "velodyne").glob("*.bin")):
        label = seq_dir / "labels" / (scan.stem + ".label")
        if not label.exists():
            continue
        for k in range(passes):
            (out / "velodyne" / f"{k:04d}_{scan.name}").symlink_to(scan.resolve())
            (out / "labels" / f"{k:04d}_{label.name}").symlink_to(label.resolve())
    return out


def count_labelled(seq_dir):
    return sum(
        1
        for scan in (seq_dir / "velodyne").glob("*.bin")
        if (seq_dir / "labels" / (scan.stem + ".label")).exists()
    )


def run_eval(binary, seq_dir, threads, all_methods, tmp):
    """plane_ground_eval on one sequence; returns {method: result dict} from its JSON."""
    out = Path(tmp) / "eval.json"
    cmd = [str(binary), str(seq_dir), "--method", "all" if all_methods else "planefit"]
    cmd += ["--threads", str(threads), "--json", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise Failure(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr.strip()}")
    results = json.loads(out.read_text())["results"]
    return {e["method"]: e for e in results}


def run_peers(python, seq_dir, preset, height, peers, passes, tmp, sensor_preset=None):
    out = Path(tmp) / "peers.json"
    cmd = [str(python), str(Path(__file__).resolve()), "--worker", str(seq_dir)]
    cmd += ["--preset", preset, "--sensor-height", repr(height), "--peers", ",".join(peers)]
    if sensor_preset:
        cmd += ["--sensor-preset", sensor_preset]
    cmd += ["--out", str(out), "--passes", str(passes)]
    env = dict(os.environ, **SINGLE_THREAD_ENV)
    # The peers print banners on stdout ("INITIALIZATION COMPLETE"); errors come on stderr.
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise Failure(f"peer worker on {seq_dir} failed ({r.returncode}):\n{r.stderr.strip()}")
    return json.loads(out.read_text())


def percent(x):
    return f"{100 * x:6.2f}"


def print_report(report):
    m = report["machine"]
    print(
        f"machine: {m['cpu']}, {m['cores']} cores ({m['usable_cores']} usable), kernel "
        f"{m['kernel']}; load average (1/5/15 min) {fmt_load(report['load_start'])} at start, "
        f"{fmt_load(report['load_end'])} at end"
    )
    v = report["versions"]
    print(
        "peers: "
        + ", ".join(f"{k} {v[k]}" for k in ("pypatchworkpp", "linefit", "numpy") if k in v)
        + f"; python {report['python']}; plane_ground_eval --threads {','.join(map(str, report['threads']))}; "
        f"{report['rounds']} round(s), ms/scan = smallest round mean over >= "
        f"{report['min_scans']} calls"
    )
    print(
        "threads: planefit --threads as above; Patchwork++/PatchWork single-threaded; linefit "
        "its own threads (built-in count); height thr. numpy"
    )
    print(f"rule: {report['rule']}; F1, precision, recall, accuracy in percent")
    for note in report["notes"]:
        print(f"note: {note}")
    print()
    header = (
        f"{'sequence':<22} {'method':<12} {'frames':>6} {'precision':>9} {'recall':>7} "
        f"{'F1':>7} {'accuracy':>8} {'ms/scan':>8} {'own timer':>9}"
    )
    print(header)
    print("-" * len(header))
    for seq in report["sequences"]:
        for name, r in seq["methods"].items():
            if "error" in r:
                print(f"{seq['name']:<22} {LABEL.get(name, name):<12} not run: {r['error']}")
                continue
            print(
                f"{seq['name']:<22} {LABEL.get(name, name):<12} {r['frames']:>6} "
                f"{percent(r['precision']):>9} {percent(r['recall']):>7} {percent(r['f1']):>7} "
                f"{percent(r['accuracy']):>8} {r['ms_per_frame']:>8.2f}"
                + (f" {r['self_reported_ms_per_frame']:>9.2f}"
                   if "self_reported_ms_per_frame" in r else "")
            )
        ratio = seq.get("speed_ratio_patchworkpp_over_planefit")
        pts = seq.get("points_per_frame", 0)
        ratio_text = f"{ratio:.2f}x" if ratio else "n/a"
        own = seq.get("speed_ratio_patchworkpp_own_timer_over_planefit")
        own_text = f" (by Patchwork++'s own timer {own:.2f}x)" if own else ""
        extra = "".join(
            f", with {t} threads {seq[f'speed_ratio_patchworkpp_over_planefit_t{t}']:.2f}x"
            for t in report["threads"][1:]
            if f"speed_ratio_patchworkpp_over_planefit_t{t}" in seq
        )
        python_ratio = seq.get("speed_ratio_patchworkpp_over_planefit_python")
        python_text = (f"; in one Python process, Patchwork++ / planefit py = {python_ratio:.2f}x"
                       if python_ratio else "")
        print(
            f"{'':<22} Patchwork++ ms / planefit ms = {ratio_text}{own_text}{extra}{python_text}; "
            f"{pts:,.0f} points/scan, sensor height {seq['sensor_height_m']} m"
        )
        print()
    print("validation against ../shared/data/README.md (F1, percent):")
    print(f"  {'sequence':<22} {'method':<12} {'here':>7} {'README':>7} {'diff':>7}")
    for row in report["validation"]:
        status = "ok" if row["ok"] else "DIFFERS"
        diff = round(row["here"] - row["readme"], 2) + 0.0  # + 0.0: no "-0.00"
        extra = f"  {row['note']}" if row.get("note") else ""
        print(
            f"  {row['sequence']:<22} {LABEL.get(row['method'], row['method']):<12} "
            f"{row['here']:7.2f} {row['readme']:7.2f} {diff:+7.2f}  "
            f"{status}{extra}"
        )


def fmt_load(load):
    return "/".join(f"{x:.2f}" for x in load) if load else "n/a"


def validate(report):
    rows = []
    for seq in report["sequences"]:
        ref = README_F1.get(seq["name"])
        if not ref:
            continue
        for name in ("height", "patchworkpp", "patchwork", "linefit"):
            r = seq["methods"].get(name)
            if not r or "error" in r:
                continue
            here = 100 * r["f1"]
            rows.append({
                "sequence": seq["name"],
                "method": name,
                "here": here,
                "readme": ref[name],
                "ok": abs(here - ref[name]) <= README_TOLERANCE + 1e-9,
            })
            alt = seq.get("height_at_patchwork_default_f1")
            if name == "height" and alt is not None and not rows[-1]["ok"]:
                rows[-1]["note"] = (
                    f"with sensor height {PATCHWORK_DEFAULT_HEIGHT_M} m (Patchwork's default): "
                    f"{100 * alt:.2f}"
                )
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Compare plane_ground with Patchwork++, PatchWork and linefit on the labelled "
        "scans, in one run.",
    )
    parser.add_argument("--data", default=str(REPO.parent / "shared" / "data"),
                        help="data folder (default: ../shared/data beside the repository)")
    parser.add_argument("--build", default=str(REPO / "build"),
                        help="build folder holding bin/plane_ground_eval (default: build)")
    parser.add_argument("--venv", default=str(REPO / ".venv-peers"),
                        help="virtual environment for the peers (default: .venv-peers)")
    parser.add_argument("--threads", default="1,2",
                        help="plane_ground_eval --threads, a comma-separated list timed in the "
                        "same run; the first also scores (0 = all cores; default 1,2)")
    parser.add_argument("--repeat", type=int, default=3,
                        help="rounds; ms/scan is the smallest round mean (default 3)")
    parser.add_argument("--min-scans", type=int, default=20,
                        help="time each method on a sequence's scans repeated to at least this "
                        "many calls through one object, so a first call's set-up is spread "
                        "alike (default 20)")
    parser.add_argument("--requirements", default=str(REQUIREMENTS),
                        help="pinned peers to pip-install (default: bench/requirements-peers.txt)")
    parser.add_argument("--all-methods", action="store_true",
                        help="also run plane_ground's baselines (plane_ground_eval --method all)")
    parser.add_argument("--json", help="write the results as JSON to this file")
    parser.add_argument("--perturb", metavar="LIST|all",
                        help="accuracy under mount perturbations instead of the speed comparison: "
                        "a comma-separated list of cases of include/plane_ground/eval/perturb.h (none, "
                        "height-1.0, ..., pitch10, ..., drop90) or all; planefit through "
                        "plane_ground_eval --perturb, Patchwork++ and PatchWork on the same "
                        "perturbed scans; one scored pass, no timing")
    # Internal: the peer worker, run under the virtual environment's interpreter.
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--preset", help=argparse.SUPPRESS)
    parser.add_argument("--sensor-preset", help=argparse.SUPPRESS)
    parser.add_argument("--sensor-height", type=float, help=argparse.SUPPRESS)
    parser.add_argument("--peers", default=",".join(PEERS), help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    parser.add_argument("--passes", type=int, default=1, help=argparse.SUPPRESS)
    parser.add_argument("--perturb-cases", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    try:
        if args.worker:
            return run_perturb_worker(args) if args.perturb_cases else run_worker(args)
        return drive(args)
    except Failure as e:
        print(f"compare_peers: {e}", file=sys.stderr)
        return 1


def drive(args):
    try:
        thread_counts = [int(t) for t in str(args.threads).split(",")]
    except ValueError:
        raise Failure(f"--threads {args.threads!r}: expected counts like 1 or 1,2") from None
    if not thread_counts or any(t < 0 for t in thread_counts) or len(set(thread_counts)) != len(
            thread_counts):
        raise Failure("--threads must list distinct counts >= 0 (0 = all cores)")
    if args.repeat < 1:
        raise Failure("--repeat must be >= 1")
    if args.min_scans < 1:
        raise Failure("--min-scans must be >= 1")
    data = Path(args.data)
    if not data.is_dir():
        raise Failure(f"{data}: no such data folder (pass --data DIR; see "
                      "../shared/data/README.md)")
    binary = Path(args.build) / "bin" / "plane_ground_eval"
    if not os.access(binary, os.X_OK):
        raise Failure(
            f"{binary} not found: build it first, e.g. cmake -S . -B {args.build} -G Ninja "
            f"-DCMAKE_BUILD_TYPE=Release && ninja -C {args.build} plane_ground_eval"
        )
    sequences = find_sequences(data)
    if not sequences:
        raise Failure(f"{data}: no labelled sequences (<preset>/<sequence>/{{velodyne,labels}})")
    if args.perturb is not None:
        if args.all_methods:
            raise Failure("--perturb runs planefit and the peers only: drop --all-methods")
        return drive_perturb(args, binary, sequences)

    report = {
        "machine": machine_info(),
        "load_start": load_average(),
        "python": platform.python_version(),
        "threads": thread_counts,
        "rounds": args.repeat,
        "min_scans": args.min_scans,
        "rule": "patchwork++",
        "notes": [],
        "versions": {},
        "sequences": [],
    }
    python, missing = ensure_venv(Path(args.venv), args.requirements)
    peers = [
        p
        for p in PEERS
        if not any(req.split("==")[0].strip() in (PIP_PACKAGE[p], "numpy") for req in missing)
    ]
    for req, err in missing.items():
        report["notes"].append(f"pip install {req} failed, its methods are not run: {err}")

    rounds = {}  # (sequence, method) -> list of per-round results
    scores = {}  # (sequence, method) -> plane_ground_eval's one-pass result
    alt_f1 = {}  # sequence -> height-threshold F1 at Patchwork's default height
    with tempfile.TemporaryDirectory(prefix="compare_peers_") as tmp:
        for k in range(args.repeat):
            for name, seq_dir, preset in sequences:
                height = sequence_height(name, preset)
                print(f"round {k + 1}/{args.repeat}: {name}", file=sys.stderr)
                n = count_labelled(seq_dir)
                passes = max(1, -(-args.min_scans // n)) if n else 1
                # plane_ground first, then the peers, on the same scans, sequence by sequence, so a
                # burst of load on the shared machine hits both sides of a ratio alike. Scores come
                # from one pass (round 1), times from `passes` passes through one object each.
                if k == 0:
                    scores.update({(name, m): r for m, r in run_eval(
                        binary, seq_dir, thread_counts[0], args.all_methods, tmp).items()})
                timed_dir = repeated_sequence(tmp, name, seq_dir, passes)
                for i, t in enumerate(thread_counts):
                    # Baselines once, at the first count; planefit at every count.
                    for method, r in run_eval(binary, timed_dir, t, args.all_methods and i == 0,
                                              tmp).items():
                        if i > 0:
                            if method != "planefit":
                                continue
                            method = f"planefit_t{t}"
                        r["timed_calls"] = r["frames"]
                        rounds.setdefault((name, method), []).append(r)
                if peers:
                    w = run_peers(python, seq_dir, preset, height, peers, passes, tmp,
                                  SIMULATED.get(name, (None, None))[1])
                    report["versions"].update(w["versions"])
                    alt_f1[name] = w["height_at_patchwork_default_f1"]
                    for method, r in w["methods"].items():
                        rounds.setdefault((name, method), []).append(r)
                    for method, err in w["errors"].items():
                        rounds.setdefault((name, method), []).append({"error": err})
    report["load_end"] = load_average()

    order = (["planefit"] + [f"planefit_t{t}" for t in thread_counts[1:]]
             + ["planefit_py", "ransac", "gpf", "rgpf", "patchworkpp", "patchwork", "linefit",
                "height"])
    for name, seq_dir, preset in sequences:
        seq = {"name": name, "sensor_height_m": sequence_height(name, preset), "methods": {}}
        if name in alt_f1:
            seq["height_at_patchwork_default_f1"] = alt_f1[name]
        for method in order:
            if method in PEERS and method not in peers:
                seq["methods"][method] = {"error": f"{PIP_PACKAGE[method]} not installed"}
                continue
            runs = rounds.get((name, method))
            if not runs:
                continue
            if "error" in runs[0]:
                seq["methods"][method] = {"error": runs[0]["error"]}
                continue
            first = runs[0]
            if any(abs(r["f1"] - first["f1"]) > 1e-12 for r in runs):
                report["notes"].append(f"{name} {method}: F1 differs between rounds")
            if method.startswith("planefit_t") and (name, "planefit") in scores:
                # The same labels whatever the thread count (deterministic by design); the scores
                # shown are the one-pass ones, as for the first count.
                if abs(scores[(name, "planefit")]["f1"] - first["f1"]) > 1e-9:
                    report["notes"].append(f"{name} {method}: F1 differs from the first count's")
                first = dict(scores[(name, "planefit")], points_per_frame=first["points_per_frame"])
            if (name, method) in scores:
                # plane_ground's filters keep no state between scans: the repeated passes must
                # score exactly as one pass does.
                if abs(scores[(name, method)]["f1"] - first["f1"]) > 1e-9:
                    report["notes"].append(
                        f"{name} {method}: F1 over repeated passes differs from one pass"
                    )
                first = dict(scores[(name, method)], points_per_frame=first["points_per_frame"])
            seq["methods"][method] = {
                "frames": first["frames"],
                "precision": first["precision"],
                "recall": first["recall"],
                "f1": first["f1"],
                "accuracy": first["accuracy"],
                "ms_per_frame": min(r["ms_per_frame"] for r in runs),
                "ms_per_frame_rounds": [r["ms_per_frame"] for r in runs],
                "timed_calls_per_round": runs[0].get("timed_calls"),
            }
            if "self_reported_ms_per_frame" in first:
                seq["methods"][method]["self_reported_ms_per_frame"] = min(
                    r["self_reported_ms_per_frame"] for r in runs
                )
            seq["points_per_frame"] = first["points_per_frame"]
        pf, pp = seq["methods"].get("planefit"), seq["methods"].get("patchworkpp")
        for t in thread_counts[1:]:
            pft = seq["methods"].get(f"planefit_t{t}")
            if pft and pp and "error" not in pft and "error" not in pp and pft["ms_per_frame"] > 0:
                seq[f"speed_ratio_patchworkpp_over_planefit_t{t}"] = (
                    pp["ms_per_frame"] / pft["ms_per_frame"])
        py = seq["methods"].get("planefit_py")
        if py and pp and "error" not in py and "error" not in pp and py["ms_per_frame"] > 0:
            seq["speed_ratio_patchworkpp_over_planefit_python"] = (
                pp["ms_per_frame"] / py["ms_per_frame"])
        if pf and pp and "error" not in pf and "error" not in pp and pf["ms_per_frame"] > 0:
            seq["speed_ratio_patchworkpp_over_planefit"] = pp["ms_per_frame"] / pf["ms_per_frame"]
            if "self_reported_ms_per_frame" in pp:
                seq["speed_ratio_patchworkpp_own_timer_over_planefit"] = (
                    pp["self_reported_ms_per_frame"] / pf["ms_per_frame"]
                )
        report["sequences"].append(seq)
    report["validation"] = validate(report)

    print_report(report)
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    return 0


# ----------------------------------------------------------------------------------------------
# --perturb mode (driver): accuracy only, one scored pass per sequence and case, no timing.
PERTURB_METHODS = ("planefit", "patchworkpp", "patchwork")


def parse_perturb_list(text):
    """`all` or a comma-separated list of suite names -> names in the suite's order, "none" first
    (added if missing: every method's change is measured from its own unperturbed figure)."""
    if text.strip() == "all":
        return [p["name"] for p in PERTURBATIONS], False
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in PERTURBATION_BY_NAME]
    if unknown or not names:
        raise Failure(f"--perturb {text!r}: unknown case(s) {', '.join(unknown) or '(none given)'}"
                      f"; known: all, {', '.join(p['name'] for p in PERTURBATIONS)}")
    added = "none" not in names
    wanted = set(names) | {"none"}
    return [p["name"] for p in PERTURBATIONS if p["name"] in wanted], added


def run_eval_perturb(binary, seq_dir, cases, tmp):
    """plane_ground_eval --perturb on one sequence, planefit, one thread; returns ({case: result},
    error or None)."""
    out = Path(tmp) / "eval_perturb.json"
    cmd = [str(binary), str(seq_dir), "--method", "planefit", "--threads", "1",
           "--perturb", ",".join(cases), "--json", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        # Without the sequence's path: the same failure on every sequence is reported once.
        tail = " / ".join(r.stderr.strip().splitlines()[-2:]).replace(str(seq_dir), "SEQ")
        return {}, f"plane_ground_eval SEQ --perturb ... failed (exit {r.returncode}): {tail}"
    results = json.loads(out.read_text())["results"]
    by_case = {}
    for e in results:
        if e.get("method", "planefit") == "planefit":
            by_case[e.get("perturbation", "none")] = e
    return by_case, None


def run_perturb_peers(python, seq_dir, preset, height, peers, cases, tmp):
    """The worker on every case at once; if it dies (a peer crashing on a perturbed scan), once per
    case and peer, so that one crash costs only its own cell."""
    def one(case_list, peer_list):
        out = Path(tmp) / "peers_perturb.json"
        if out.exists():
            out.unlink()
        cmd = [str(python), str(Path(__file__).resolve()), "--worker", str(seq_dir),
               "--preset", preset, "--sensor-height", repr(height), "--peers", ",".join(peer_list),
               "--perturb-cases", ",".join(case_list), "--out", str(out)]
        r = subprocess.run(cmd, env=dict(os.environ, **SINGLE_THREAD_ENV),
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            tail = " / ".join(r.stderr.strip().splitlines()[-2:])
            return None, f"worker exit status {r.returncode}" + (f": {tail}" if tail else "")
        return json.loads(out.read_text()), None

    w, err = one(cases, peers)
    if w is not None:
        return w
    print(f"warning: peer worker on {seq_dir} failed ({err}); rerunning case by case",
          file=sys.stderr)
    merged = {"versions": {}, "cases": {}, "errors": {}, "self_check": []}
    for case in cases:
        for peer in peers:
            w, err = one([case], [peer])
            if w is None:
                w = {"cases": {case: {"methods": {peer: {"error": err}}}}}
            merged["versions"].update(w.get("versions", {}))
            merged["errors"].update(w.get("errors", {}))
            merged["self_check"] = w.get("self_check", merged["self_check"])
            got = w["cases"][case]
            entry = merged["cases"].setdefault(
                case, {k: v for k, v in got.items() if k != "methods"})
            entry.setdefault("methods", {}).update(got["methods"])
    return merged


def drive_perturb(args, binary, sequences):
    cases, added_none = parse_perturb_list(args.perturb)
    report = {
        "mode": "perturb",
        "machine": machine_info(),
        "load_start": load_average(),
        "python": platform.python_version(),
        "rule": "patchwork++",
        "perturbations": [PERTURBATION_BY_NAME[c] for c in cases],
        "methods": list(PERTURB_METHODS),
        "sequences": [name for name, _, _ in sequences],
        "notes": [],
        "checks": [],
        "versions": {},
        "results": [],
    }
    if added_none:
        report["notes"].append("case none added: the changes are measured from it")
    report["notes"].append("accuracy only: one scored pass per sequence and case (fresh objects, "
                           "the scans in order), planefit --threads 1, no timing; linefit is not "
                           "run in this mode (it cannot be told a sensor height)")
    python, missing = ensure_venv(Path(args.venv), args.requirements)
    peer_missing = [r for r in missing if r.split("==")[0].strip() in ("pypatchworkpp", "numpy")]
    peers = [] if peer_missing else ["patchworkpp", "patchwork"]
    for req, err in missing.items():
        report["notes"].append(f"pip install {req} failed: {err}")
    if peer_missing:
        raise Failure("--perturb applies the perturbations in the peers' worker, which needs "
                      f"numpy and pypatchworkpp: {', '.join(peer_missing)} did not install")
    cells = {}  # (case, sequence, method) -> result
    self_check = None
    with tempfile.TemporaryDirectory(prefix="compare_peers_") as tmp:
        for name, seq_dir, preset in sequences:
            height = sequence_height(name, preset)
            print(f"perturb {len(cases)} case(s): {name}", file=sys.stderr)
            evals, eval_error = run_eval_perturb(binary, seq_dir, cases, tmp)
            w = run_perturb_peers(python, seq_dir, preset, height, peers, cases, tmp)
            report["versions"].update(w["versions"])
            if self_check is None:
                self_check = w["self_check"]
            for case in cases:
                entry = w["cases"].get(case, {"methods": {}})
                points = entry.get("points")
                for peer in peers:
                    r = entry["methods"].get(peer) or {"error": w["errors"].get(peer, "not run")}
                    r = dict(r, told_sensor_height_m=entry.get("told_sensor_height_m"))
                    if points is not None:
                        r["points_sum"] = sum(points)
                    cells[(case, name, peer)] = r
                e = evals.get(case)
                if e is None:
                    cells[(case, name, "planefit")] = {
                        "error": eval_error or f"plane_ground_eval gave no result for {case}"}
                    continue
                r = {k: e[k] for k in ("frames", "precision", "recall", "f1", "accuracy")}
                r["told_sensor_height_m"] = e.get("sensor_height_m")
                for key in ("points_sum", "no_ground_frames", "warning_frames"):
                    if key in e:
                        r[key] = e[key]
                cells[(case, name, "planefit")] = r
                # The same perturbation on both sides: the same frames, the same point counts
                # (the drops keep the same points) and the same told height.
                if points is not None:
                    check = {"sequence": name, "case": case, "frames_python": len(points),
                             "frames_eval": e["frames"], "points_python": sum(points),
                             "points_eval": e.get("points_sum"),
                             "told_height_python": f32(told_height(PERTURBATION_BY_NAME[case],
                                                                   height)),
                             "told_height_eval": e.get("sensor_height_m")}
                    check["ok"] = (
                        check["frames_python"] == check["frames_eval"]
                        and (check["points_eval"] is None
                             or round(check["points_eval"]) == check["points_python"])
                        and (check["told_height_eval"] is None
                             or abs(check["told_height_eval"]
                                    - check["told_height_python"]) < 1e-6))
                    report["checks"].append(check)
    report["load_end"] = load_average()
    report["self_check_failures"] = self_check or []
    for failure in report["self_check_failures"]:
        report["notes"].append(f"perturbation self-check FAILED: {failure}")
    bad = [c for c in report["checks"] if not c["ok"]]
    for c in bad:
        report["notes"].append(
            f"{c['sequence']} {c['case']}: Python and plane_ground_eval DIFFER: frames "
            f"{c['frames_python']} / {c['frames_eval']}, points {c['points_python']} / "
            f"{c['points_eval']}, told height {c['told_height_python']} / {c['told_height_eval']}")
    if report["checks"] and not any(c["points_eval"] is not None for c in report["checks"]):
        report["notes"].append("plane_ground_eval's JSON gives no points_sum: point counts not "
                               "compared")
    for (case, seq, method), r in cells.items():
        report["results"].append(dict(r, case=case, sequence=seq, method=method))
    report["summary"] = perturb_summary(cases, report["sequences"], cells)
    print_perturb_report(report, cases, cells)
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    return 0


def perturb_summary(cases, seqs, cells):
    """Per case and method: mean F1 over the sequences, its change from the method's own "none",
    and the frames without any ground predicted (None where a sequence lacks the figure)."""
    summary = []
    for case in cases:
        row = {"case": case, "mean_f1": {}, "change_from_none": {}, "no_ground_frames": {},
               "frames": {}}
        for m in PERTURB_METHODS:
            rs = [cells.get((case, s, m), {"error": "missing"}) for s in seqs]
            ok = all("error" not in r for r in rs)
            row["mean_f1"][m] = sum(r["f1"] for r in rs) / len(rs) if ok and rs else None
            row["frames"][m] = sum(r["frames"] for r in rs) if ok else None
            row["no_ground_frames"][m] = (sum(r["no_ground_frames"] for r in rs)
                                          if ok and all("no_ground_frames" in r for r in rs)
                                          else None)
        summary.append(row)
    base = summary[0]["mean_f1"]  # "none" is always first
    for row in summary:
        for m in PERTURB_METHODS:
            a, b = row["mean_f1"][m], base[m]
            row["change_from_none"][m] = a - b if a is not None and b is not None else None
    return summary


def print_perturb_report(report, cases, cells):
    m = report["machine"]
    print(f"machine: {m['cpu']}, {m['cores']} cores ({m['usable_cores']} usable); load average "
          f"{fmt_load(report['load_start'])} at start, {fmt_load(report['load_end'])} at end")
    v = report["versions"]
    print("peers: " + ", ".join(f"{k} {v[k]}" for k in ("pypatchworkpp", "numpy") if k in v)
          + f"; python {report['python']}")
    print(f"rule: {report['rule']}; perturbations of include/plane_ground/eval/perturb.h (planefit: "
          "plane_ground_eval --perturb; peers: the same in numpy); F1 in percent")
    for note in report["notes"]:
        print(f"note: {note}")
    print("cells: planefit / Patchwork++ / PatchWork; 'change' = mean F1 minus the method's own "
          "mean for none; 'no ground' = frames (of all sequences) with no point predicted ground")
    print()
    seqs = report["sequences"]

    def f1_cell(values):
        return "/".join(f"{100 * x:6.2f}" if x is not None else "   n/a" for x in values)

    width = 20
    header = f"{'case':<18} " + " ".join(f"{s:>{width}}" for s in seqs + ["mean"])
    header += f" {'change':>{width}} {'no ground':>12}"
    print(header)
    print("-" * len(header))
    for row in report["summary"]:
        case = row["case"]
        parts = []
        for s in seqs:
            parts.append(f1_cell([cells[(case, s, meth)].get("f1") for meth in PERTURB_METHODS]))
        parts.append(f1_cell([row["mean_f1"][meth] for meth in PERTURB_METHODS]))
        change = "/".join(f"{100 * row['change_from_none'][meth]:+6.2f}"
                          if row["change_from_none"][meth] is not None else "   n/a"
                          for meth in PERTURB_METHODS)
        empty = "/".join(str(row["no_ground_frames"][meth])
                         if row["no_ground_frames"][meth] is not None else "n/a"
                         for meth in PERTURB_METHODS)
        print(f"{case:<18} " + " ".join(f"{p:>{width}}" for p in parts)
              + f" {change:>{width}} {empty:>12}")
    frames = report["summary"][0]["frames"]
    total = next((f for f in frames.values() if f is not None), None)
    if total is not None:
        print(f"({total} frames per case over the {len(seqs)} sequences)")
    errors = sorted({(meth, r["error"]) for (c, s, meth), r in cells.items() if "error" in r})
    for meth, err in errors:
        print(f"not run: {LABEL.get(meth, meth)}: {err}")
    n_ok = sum(c["ok"] for c in report["checks"])
    print()
    print(f"Python vs plane_ground_eval perturbations: {n_ok}/{len(report['checks'])} "
          "(sequence, case) pairs agree on frames, point counts and told height; self-check "
          + ("ok" if not report["self_check_failures"] else
             f"{len(report['self_check_failures'])} FAILURE(S)"))


if __name__ == "__main__":
    sys.exit(main())
