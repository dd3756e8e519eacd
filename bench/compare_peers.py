#!/usr/bin/env python3
"""Side-by-side comparison of plane_ground with Patchwork++, PatchWork and linefit, on real scans.

    python3 bench/compare_peers.py [--data ../shared/data] [--build build] [--venv .venv-peers]
                                   [--threads 1,2] [--repeat 3] [--min-scans 20] [--all-methods]
                                   [--json OUT.json]

What it does, in one run so that speed ratios mean something on a shared, noisy machine:
  1. creates a virtual environment and pip-installs the peers pinned in bench/requirements-peers.txt
     (pypatchworkpp: Patchwork++ and classic PatchWork; linefit; numpy), one at a time, so that a
     package that fails to install is reported and the others still run;
  2. for every labelled sequence of the data folder (<preset>/<sequence>/{velodyne,labels}) and
     every round, runs build/bin/plane_ground_eval on the sequence, then the peers on the same scans
     (interleaved, sequence by sequence), timing only the segmentation call with time.perf_counter;
  3. scores the peers with the project's rule (src/metrics.cpp, Patchwork++'s rule: vegetation,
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
# defaults of plane_ground_eval (src/metrics.cpp default_sensor_height), so both sides use the same.
PRESETS = {
    "semantickitti": (1.73, "uint32"),
    "nuscenes": (1.84, "uint8"),
    "rellis3d": (1.3, "uint32"),
}

# Class maps of src/metrics.cpp (classify_label), Patchwork++ rule: ground, left out of the counts.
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

PEERS = ("patchworkpp", "patchwork", "linefit")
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
}
PIP_PACKAGE = {"patchworkpp": "pypatchworkpp", "patchwork": "pypatchworkpp", "linefit": "linefit"}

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
# Scoring: a line-for-line port of src/metrics.cpp (score_frame, Confusion, MeanMetrics).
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
    precision = tp / (tp + fp) if tp + fp else 1.0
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

        for package in ("numpy", "pypatchworkpp", "linefit"):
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


def find_sequences(data):
    """Labelled sequences <preset>/<sequence>/{velodyne,labels} of the data folder, sorted."""
    found = []
    for preset in PRESETS:  # the README's order: SemanticKITTI first
        pdir = data / preset
        if not pdir.is_dir():
            continue
        for seq in sorted(p for p in pdir.iterdir() if p.is_dir()):
            if (seq / "velodyne").is_dir() and (seq / "labels").is_dir():
                found.append((f"{preset}/{seq.name}", seq, preset))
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


def run_peers(python, seq_dir, preset, height, peers, passes, tmp):
    out = Path(tmp) / "peers.json"
    cmd = [str(python), str(Path(__file__).resolve()), "--worker", str(seq_dir)]
    cmd += ["--preset", preset, "--sensor-height", repr(height), "--peers", ",".join(peers)]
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
        print(
            f"{'':<22} Patchwork++ ms / planefit ms = {ratio_text}{own_text}{extra}; "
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
    # Internal: the peer worker, run under the virtual environment's interpreter.
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--preset", help=argparse.SUPPRESS)
    parser.add_argument("--sensor-height", type=float, help=argparse.SUPPRESS)
    parser.add_argument("--peers", default=",".join(PEERS), help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    parser.add_argument("--passes", type=int, default=1, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    try:
        if args.worker:
            return run_worker(args)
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
                height = PRESETS[preset][0]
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
                    w = run_peers(python, seq_dir, preset, height, peers, passes, tmp)
                    report["versions"].update(w["versions"])
                    alt_f1[name] = w["height_at_patchwork_default_f1"]
                    for method, r in w["methods"].items():
                        rounds.setdefault((name, method), []).append(r)
                    for method, err in w["errors"].items():
                        rounds.setdefault((name, method), []).append({"error": err})
    report["load_end"] = load_average()

    order = ["planefit"] + [f"planefit_t{t}" for t in thread_counts[1:]] + ["ransac", "gpf", "rgpf", "patchworkpp", "patchwork", "linefit", "height"]
    for name, seq_dir, preset in sequences:
        seq = {"name": name, "sensor_height_m": PRESETS[preset][0], "methods": {}}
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


if __name__ == "__main__":
    sys.exit(main())
