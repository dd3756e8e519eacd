"""On every dev scan: the labels the package gives are those of the C++ tool plane_ground_segment
(the same library through its PCL filter), and its F1 is the C++ metrics' figure."""

import subprocess

import numpy as np
import pytest

import plane_ground as pg
from conftest import BUILD


def read_binary_pcd(path):
    """A binary .pcd as a structured array (the tool writes x, y, z, the input's fields, label)."""
    with open(path, "rb") as file:
        header = {}
        while True:
            line = file.readline().decode("ascii").strip()
            key, _, value = line.partition(" ")
            header[key] = value.split()
            if key == "DATA":
                assert value == "binary", value
                break
        kinds = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "1"): "u1", ("U", "2"): "<u2",
                 ("U", "4"): "<u4", ("I", "1"): "i1", ("I", "2"): "<i2", ("I", "4"): "<i4"}
        dtype = np.dtype([(name if name != "_" else f"_pad{k}", kinds[(t, s)], (int(c),))
                          if int(c) > 1 else (name if name != "_" else f"_pad{k}", kinds[(t, s)])
                          for k, (name, s, t, c) in enumerate(zip(header["FIELDS"], header["SIZE"],
                                                                  header["TYPE"], header["COUNT"]))])
        return np.frombuffer(file.read(), dtype=dtype, count=int(header["POINTS"][0]))


def test_labels_match_the_cpp_tool_on_every_dev_scan(scans, tmp_path):
    tool = BUILD / "bin" / "plane_ground_segment"
    if not tool.exists():
        pytest.skip(f"SKIPPED: {tool} not built (scripts/build.sh)")
    segmenter = pg.GroundSegmenter()
    for scan_path, label_path, label_format, height in scans:
        out = tmp_path / "labelled.pcd"
        subprocess.run([str(tool), str(scan_path), "-o", str(out), "--sensor-height", str(height)],
                       check=True, capture_output=True)
        cpp = read_binary_pcd(out)["label"]
        params = segmenter.params
        params.sensor_height_m = height
        segmenter.params = params
        points = pg.read_kitti_bin(str(scan_path))
        result = segmenter.segment(points)
        assert np.array_equal(result.labels, cpp.astype(np.uint8)), scan_path
        # The C++ metrics through the binding: the figure README.md reports for frame 0 of 00.
        scores = pg.score(points, result.labels, pg.read_labels(str(label_path), label_format),
                          preset="nuscenes" if label_format == "uint8" else "semantickitti")
        assert scores["f1"] > 0.85, (scan_path, scores)
