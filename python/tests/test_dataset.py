"""A dataset on a Dask LocalCluster (examples/python/dask_dataset.py): one label file per scan,
the labels those of segment(), the figures those of score(); and the pieces that make it work
(parameters and segmenters pickle)."""

import pathlib
import pickle
import subprocess
import sys

import numpy as np
import pytest

import plane_ground as pg
from conftest import ROOT
from plane_ground.dataset import read_label_file, segment_scan, summarize


def test_segment_scan_writes_labels_and_scores(scans, tmp_path):
    scan, _, _, _ = scans[0]
    segmenter = pickle.loads(pickle.dumps(pg.GroundSegmenter()))
    row = segment_scan(segmenter, str(scan), str(tmp_path))
    points = pg.read_kitti_bin(str(scan))
    expected = pg.segment(points).labels
    np.testing.assert_array_equal(read_label_file(str(tmp_path / (scan.stem + ".label"))), expected)
    assert row["ground"] == int(expected.sum()) and row["f1"] > 0.95


def test_dask_local_cluster_segments_a_folder(scans, tmp_path):
    pytest.importorskip("distributed", reason="SKIPPED: dask[distributed] not installed")
    folder = scans[0][0].parent
    out = tmp_path / "labels"
    example = ROOT / "examples" / "python" / "dask_dataset.py"
    run = subprocess.run([sys.executable, str(example), str(folder), str(out), "--workers", "2"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    import json

    summary = json.loads(run.stdout)
    files = sorted(folder.glob("*.bin"))
    assert summary["scans"] == len(files) and summary["scored"] == len(files)
    rows = []
    for scan in files:
        points = pg.read_kitti_bin(str(scan))
        labels = pg.segment(points).labels
        np.testing.assert_array_equal(read_label_file(str(out / (scan.stem + ".label"))), labels)
        rows.append(segment_scan(pg.GroundSegmenter(), str(scan), str(tmp_path)))
    expected = summarize(rows)
    assert summary["f1"] == pytest.approx(expected["f1"], abs=1e-12)
    assert summary["ground"] == expected["ground"]
