"""A dataset segmented scan by scan on any executor that takes picklable work: a local process pool,
or a Dask cluster (examples/python/dask_dataset.py).

Each task reads one KITTI ``.bin`` scan, segments it with a pickled GroundSegmenter, writes
``<stem>.label`` (uint32 per point: 1 ground, 0 not, the SemanticKITTI file layout) into the output
folder and, where the scan has a label file beside it (``../labels/<stem>.label``), returns the C++
metrics' scores, so the figures come back with the labels."""

from __future__ import annotations

import pathlib
import statistics

import numpy as np

from . import GroundSegmenter, read_kitti_bin, read_labels, score


def segment_scan(segmenter: GroundSegmenter, scan: str, out_dir: str, preset: str = "semantickitti",
                 label_format: str = "uint32") -> dict:
    """Segments one scan file into out_dir/<stem>.label; returns its name, point and ground counts,
    and its scores when its labels are found."""
    path = pathlib.Path(scan)
    points = read_kitti_bin(str(path))
    labels = segmenter.segment(points).labels
    out = pathlib.Path(out_dir) / (path.stem + ".label")
    labels.astype("<u4").tofile(out)
    row = {"scan": path.name, "points": int(labels.shape[0]), "ground": int(labels.sum())}
    truth = path.parent.parent / "labels" / (path.stem + ".label")
    if truth.exists():
        row.update(score(points, labels, read_labels(str(truth), label_format), preset=preset))
    return row


def summarize(rows: list[dict]) -> dict:
    """Per-frame metrics averaged over the scans that had labels (as the C++ evaluator reports a
    sequence), and the totals."""
    scored = [r for r in rows if "f1" in r]
    summary = {"scans": len(rows), "points": sum(r["points"] for r in rows),
               "ground": sum(r["ground"] for r in rows), "scored": len(scored)}
    for metric in ("precision", "recall", "f1", "accuracy"):
        if scored:
            summary[metric] = statistics.fmean(r[metric] for r in scored)
    return summary


def read_label_file(path: str) -> np.ndarray:
    """A label file segment_scan() wrote, as uint8 labels."""
    return np.fromfile(path, dtype="<u4").astype(np.uint8)
