"""On every dev scan: the labels the package gives are those of the C++ tool plane_ground_segment
(the same library through its PCL filters), for the method and for each baseline, and its F1 is
the C++ metrics' figure."""

import subprocess

import numpy as np
import pytest

import plane_ground as pg
from conftest import BUILD

# --method of plane_ground_segment, and the package's segmenter for it.
METHODS = {
    "planefit": lambda: pg.GroundSegmenter(),
    "ransac": lambda: pg.RansacSegmenter(),
    "gpf": lambda: pg.GpfSegmenter(),
    "rgpf": lambda: pg.GpfSegmenter(regionwise=True),
}


@pytest.mark.parametrize("method", sorted(METHODS))
def test_labels_match_the_cpp_tool_on_every_dev_scan(scans, tmp_path, method):
    tool = BUILD / "bin" / "plane_ground_segment"
    if not tool.exists():
        pytest.skip(f"SKIPPED: {tool} not built (scripts/build.sh)")
    segmenter = METHODS[method]()
    for scan_path, label_path, label_format, height in scans:
        out = tmp_path / "labelled.pcd"
        subprocess.run([str(tool), str(scan_path), "-o", str(out), "--method", method,
                        "--sensor-height", str(height)], check=True, capture_output=True)
        cpp = pg.read_pcd(str(out))["label"]  # the library's own reader
        params = segmenter.params
        params.sensor_height_m = height
        segmenter.params = params
        points = pg.read_kitti_bin(str(scan_path))
        result = segmenter.segment(points)
        assert np.array_equal(result.labels, cpp.astype(np.uint8)), (method, scan_path)
        if method != "planefit":
            continue
        # The C++ metrics through the binding: the figure README.md reports for frame 0 of 00.
        scores = pg.score(points, result.labels, pg.read_labels(str(label_path), label_format),
                          preset="nuscenes" if label_format == "uint8" else "semantickitti")
        assert scores["f1"] > 0.85, (scan_path, scores)
