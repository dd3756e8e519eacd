"""The API: parameters (every C++ field, validate, YAML, repr, pickle), the segmenters and their
results, segment_many, the readers, score and the pypatchworkpp adapter."""

import pathlib
import pickle
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import plane_ground as pg
from conftest import BUILD


def test_params_have_every_cpp_field_under_its_name():
    names = pg._params.fields(pg.PlaneFitParams)
    # The C++ tool writes every field of its --config format; the same keys, in the same order.
    tool = BUILD / "bin" / "plane_ground_segment"
    if tool.exists():
        text = subprocess.run([str(tool), "--print-config"], check=True, capture_output=True,
                              text=True).stdout
        top_level = [line.split(":")[0] for line in text.splitlines()
                     if line and not line.startswith(("#", " "))]
        assert names == top_level
        assert pg.PlaneFitParams.from_yaml(text) == pg.PlaneFitParams()
    assert names[0] == "sensor_height_m" and names[-1] == "num_threads" and len(set(names)) > 30
    assert pg._params.fields(pg.GpfParams)[-1] == "num_threads"


def test_validate_repr_yaml_and_pickle(tmp_path):
    params = pg.PlaneFitParams()
    assert repr(params) == "PlaneFitParams()"
    params.sensor_height_m = 1.84
    params.mount_estimation = pg.MountEstimation.FIXED
    params.layout.zones = [pg.Zone(30.0, 3, 24), pg.Zone(60.0, 2, 16)]
    assert repr(params).startswith("PlaneFitParams(sensor_height_m=1.84, mount_estimation='fixed'")
    again = pg.PlaneFitParams.from_yaml(params.to_yaml())
    assert again == params and again.layout.zones[1].sectors == 16
    params.save(str(tmp_path / "p.yaml"))
    assert pg.PlaneFitParams.load(str(tmp_path / "p.yaml")) == params
    assert pickle.loads(pickle.dumps(params)) == params
    assert pg.PlaneFitParams.from_yaml("distance_threshold_m: 0.2").distance_threshold_m == \
        pytest.approx(0.2)
    with pytest.raises(ValueError, match="unknown parameter 'distance'"):
        pg.PlaneFitParams.from_yaml("distance: 0.2")
    with pytest.raises(ValueError, match="fit_iterations"):
        pg.PlaneFitParams.from_yaml("fit_iterations: 0")
    params.fit_iterations = 0
    with pytest.raises(ValueError, match="fit_iterations"):
        params.validate()
    gpf = pg.GpfParams.from_yaml("regionwise: true\niterations: 2")
    assert gpf.regionwise and pickle.loads(pickle.dumps(gpf)) == gpf
    ransac = pg.RansacParams.from_yaml("max_iterations: 50")
    assert ransac.max_iterations == 50 and repr(ransac) == "RansacParams(max_iterations=50)"
    with pytest.raises(ValueError, match="max_iterations"):
        pg.RansacParams.from_yaml("max_iterations: 0")
    # The tools' --config files of each baseline read back as the same parameters.
    tool = BUILD / "bin" / "plane_ground_segment"
    if tool.exists():
        for method, kind in (("ransac", pg.RansacParams), ("gpf", pg.GpfParams),
                             ("rgpf", pg.GpfParams)):
            text = subprocess.run([str(tool), "--print-config", "--method", method], check=True,
                                  capture_output=True, text=True).stdout
            assert kind.from_yaml(text).to_dict() == kind.from_yaml(
                kind.from_yaml(text).to_yaml()).to_dict()
            assert pg._params.fields(kind) == [line.split(":")[0] for line in text.splitlines()
                                               if line and not line.startswith(("#", " "))]


def test_result_holds_labels_indices_planes_and_diagnosis(street):
    result = pg.GroundSegmenter(sensor_height_m=1.73).segment(street)
    n = street.shape[0]
    assert result.labels.dtype == np.uint8 and result.labels.shape == (n,)
    np.testing.assert_array_equal(np.sort(np.concatenate([result.ground_indices,
                                                          result.nonground_indices])), np.arange(n))
    k = result.normals.shape[0]
    assert result.normals.shape == (k, 3) and result.offsets.shape == (k,)
    assert result.centroids.shape == (k, 3) and result.status.shape == (k,)
    fitted = result.status == pg.AreaStatus.FITTED.value
    assert fitted.any() and (result.normals[fitted, 2] > 0.9).all()
    assert result.diagnosis.estimate_found and result.diagnosis.ok()
    assert result.diagnosis.used_height_m == pytest.approx(1.73, abs=0.05)
    assert result.step_ms.total_ms > 0
    # Flat ground is ground, the wall and the box are not.
    ground_z = street[result.ground_indices, 2]
    assert (ground_z < -1.0).all() and result.labels[:20000].mean() > 0.95


def test_segmenter_reuses_itself_and_pickles(street):
    segmenter = pg.GroundSegmenter()
    first = segmenter.segment(street).labels
    segmenter.segment(street[: street.shape[0] // 2])
    np.testing.assert_array_equal(segmenter.segment(street).labels, first)
    clone = pickle.loads(pickle.dumps(segmenter))
    np.testing.assert_array_equal(clone.segment(street).labels, first)
    np.testing.assert_array_equal(pg.segment(street).labels, first)


def test_segment_many_gives_each_scan_its_own_labels(street):
    scans = [street, street[::2], street[1::3].astype(np.float64), street[:100]]
    expected = [pg.segment(scan).labels for scan in scans]
    for threads in (1, 2, 0):
        results = pg.segment_many(scans, threads=threads)
        for got, want in zip(results, expected):
            np.testing.assert_array_equal(got.labels, want)


def test_baselines(street):
    gpf = pg.GpfSegmenter().segment(street)
    rgpf = pg.GpfSegmenter(regionwise=True).segment(street)
    ransac = pg.RansacSegmenter(sensor_height_m=1.73).segment(street)
    for result in (gpf, rgpf, ransac):
        assert result.labels.shape == (street.shape[0],) and result.labels[:20000].mean() > 0.8
        assert result.core_ms > 0
    # RANSAC's one plane: the road under a sensor 1.73 m up, normal up.
    assert ransac.normals.shape == (1, 3) and ransac.normals[0, 2] > 0.99
    assert abs(ransac.offsets[0] - 1.73) < 0.1
    assert ransac.status[0] == pg.AreaStatus.FITTED.value
    assert ransac.fit_point_counts[0] <= ransac.area_point_counts[0]
    # The same plane and labels on every call, pickled or not, for any thread count.
    again = pickle.loads(pickle.dumps(pg.RansacSegmenter(sensor_height_m=1.73, num_threads=2)))
    np.testing.assert_array_equal(again.segment(street).labels, ransac.labels)
    with pytest.raises(ValueError, match="distance_threshold_m"):
        pg.RansacSegmenter(distance_threshold_m=-1.0)


def test_overrides_leave_the_callers_params_alone(street):
    params = pg.PlaneFitParams()
    before = params.sensor_height_m
    pg.GroundSegmenter(params, sensor_height_m=before + 0.5)
    pg.segment(street, params, sensor_height_m=before + 0.5)
    assert params.sensor_height_m == before


def test_segmentation_releases_the_gil(street):
    # A long call (about 0.1 s) with a Python thread stamping the time beside it: the stamps stop
    # for the whole of the C++ work if the call holds the GIL, and run on through it if it lets go.
    big = np.concatenate([street] * 30)
    core, points = pg.GroundSegmenter()._core, pg.as_points(big)
    labels = np.empty(points.shape[0], np.uint8)
    core.segment(points, labels)
    stamps, stop = [], threading.Event()

    def stamp():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    switch = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    stamper = threading.Thread(target=stamp)
    stamper.start()
    calls = []
    try:
        time.sleep(0.01)
        for _ in range(3):
            start = time.perf_counter()
            core.segment(points, labels)
            calls.append((start, time.perf_counter()))
    finally:
        stop.set()
        stamper.join()
        sys.setswitchinterval(switch)
    stamps = np.array(stamps)
    # Of each call, the longest stretch without a stamp, as a share of the call.
    gaps = []
    for start, end in calls:
        edges = np.concatenate([[start], stamps[(stamps > start) & (stamps < end)], [end]])
        gaps.append(np.diff(edges).max() / (end - start))
    assert min(gaps) < 0.5, f"the other thread stood still for {gaps} of each call"


def test_two_threads_run_two_segmenters_at_once(street):
    # Two threads, two segmenters, at once: each gets the labels it gets alone.
    expected = [pg.segment(street).labels, pg.segment(street[::2]).labels]
    got = [None, None]

    def run(k, points):
        own = pg.GroundSegmenter()
        for _ in range(5):
            got[k] = own.segment(points).labels

    threads = [threading.Thread(target=run, args=(0, street)),
               threading.Thread(target=run, args=(1, street[::2]))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g, e in zip(got, expected):
        np.testing.assert_array_equal(g, e)


def test_readers_and_score(scans, kitti_scan):
    scan_path, label_path, label_format, height = scans[0]
    assert kitti_scan.dtype == np.float32 and kitti_scan.shape[1] == 4
    labels = pg.read_labels(str(label_path), label_format)
    assert labels.shape == (kitti_scan.shape[0],)
    result = pg.segment(kitti_scan, sensor_height_m=height)
    scores = pg.score(kitti_scan, result.labels, labels)
    assert 0.95 < scores["f1"] <= 1.0 and scores["true_positive"] > 0
    with pytest.raises(RuntimeError, match="missing.bin"):
        pg.read_kitti_bin(str(scan_path.parent / "missing.bin"))
    with pytest.raises(ValueError, match="differ in length"):
        pg.score(kitti_scan, result.labels[:-1], labels)
    with pytest.raises(ValueError, match="rellis"):
        pg.score(kitti_scan, result.labels, labels, preset="kitti")


def test_patchworkpp_adapter(street):
    adapter = pg.PatchworkppAdapter(sensor_height_m=1.73)
    with pytest.raises(RuntimeError, match="estimateGround"):
        adapter.getGround()
    adapter.estimateGround(street)
    result = pg.segment(street)
    np.testing.assert_array_equal(adapter.getGroundIndices(), result.ground_indices)
    np.testing.assert_array_equal(adapter.getNongroundIndices(), result.nonground_indices)
    np.testing.assert_array_equal(adapter.getGround(), street[result.ground_indices])
    assert adapter.getNonground().shape == (result.nonground_indices.shape[0], 3)


def test_the_module_links_no_pcl():
    lib = pg._plane_ground.__file__
    if not sys.platform.startswith("linux"):
        pytest.skip("ldd is Linux's")
    linked = subprocess.run(["ldd", lib], check=True, capture_output=True, text=True).stdout
    assert "pcl" not in linked.lower() and "vtk" not in linked.lower() and "yaml" not in linked


def write_pcd(path, points, encoding="binary", viewpoint="0 0 0 1 0 0 0"):
    """A .pcd of x, y, z float32 and a uint8 ring, with a padding field between them."""
    n = points.shape[0]
    header = ("VERSION 0.7\nFIELDS x y z _ ring\nSIZE 4 4 4 1 1\nTYPE F F F U U\nCOUNT 1 1 1 3 1\n"
              f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT {viewpoint}\nPOINTS {n}\nDATA {encoding}\n")
    record = np.zeros(n, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("_", "u1", (3,)),
                                ("ring", "u1")])
    for k, axis in enumerate("xyz"):
        record[axis] = points[:, k]
    record["ring"] = np.arange(n) % 64
    with open(path, "wb") as file:
        file.write(header.encode("ascii"))
        if encoding == "binary":
            file.write(record.tobytes())
        else:
            for row in record:
                xyz = " ".join(repr(float(row[axis])) for axis in "xyz")
                file.write(f"{xyz} 0 0 0 {row['ring']}\n".encode("ascii"))


def test_read_pcd_with_the_library_reader(street, tmp_path):
    for encoding in ("binary", "ascii"):
        path = tmp_path / f"{encoding}.pcd"
        write_pcd(path, street[:500], encoding, viewpoint="1 2 3 1 0 0 0")
        points, (origin, orientation) = pg.read_pcd(str(path), with_viewpoint=True)
        assert points.dtype.names == ("x", "y", "z", "ring") and points.shape == (500,)
        np.testing.assert_array_equal(np.stack([points[a] for a in "xyz"], axis=1), street[:500])
        np.testing.assert_array_equal(points["ring"], np.arange(500) % 64)
        assert origin == (1.0, 2.0, 3.0) and orientation == (1.0, 0.0, 0.0, 0.0)
        np.testing.assert_array_equal(pg.segment(points).labels, pg.segment(street[:500]).labels)
    truncated = tmp_path / "truncated.pcd"
    truncated.write_bytes((tmp_path / "binary.pcd").read_bytes()[:-100])
    with pytest.raises(RuntimeError, match="truncated.pcd: truncated"):
        pg.read_pcd(str(truncated))


def test_read_pcd_of_a_dev_scan_matches_its_bin(scans):
    pcd = scans[0][0].parents[3] / "pcd" / "kitti00_000000.pcd"
    if not pcd.exists():
        pytest.skip(f"SKIPPED: {pcd} not found")
    points = pg.read_pcd(str(pcd))
    kitti = pg.read_kitti_bin(str(scans[0][0]))
    np.testing.assert_array_equal(np.stack([points[a] for a in "xyz"], axis=1), kitti[:, :3])


def test_sensor_presets_match_the_shipped_yaml_files():
    presets = pg.sensor_presets()
    names = [p["name"] for p in presets]
    assert {"hdl64", "vlp16", "os0_128", "avia", "mid360"} <= set(names)
    root = pathlib.Path(__file__).resolve().parents[2]
    for preset in presets:
        params = pg.PlaneFitParams.for_sensor(preset["name"])
        params.validate()
        assert "datasheet" in preset["source"]
        assert preset["non_repetitive"] == (preset["beams"] == 0)
        shipped = pg.from_yaml((root / "presets" / f"{preset['name']}.yaml").read_text(),
                               pg.PlaneFitParams)
        assert shipped == params, preset["name"]
    assert pg.PlaneFitParams.for_sensor("hdl64") == pg.PlaneFitParams()
    with pytest.raises(ValueError, match="mid360"):
        pg.PlaneFitParams.for_sensor("hdl65")
