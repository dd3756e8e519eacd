"""python -m plane_ground bag on small ROS 1 and ROS 2 bags (sqlite3 and mcap) written with
rosbags' own writers from synthetic scans: labels as segment() gives them, every field and the
frame kept, other topics copied, --split, and clear errors that leave nothing behind."""

import pathlib

import numpy as np
import pytest

import plane_ground as pg
from conftest import street_scan

rosbags = pytest.importorskip("rosbags", reason="SKIPPED: rosbags not installed (pip install rosbags)")
from rosbags.highlevel import AnyReader  # noqa: E402
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

from plane_ground.__main__ import main  # noqa: E402
from plane_ground.bag import cloud_to_array  # noqa: E402

CLOUD = "sensor_msgs/msg/PointCloud2"


def cloud_message(types, points, stamp, fields=("x", "y", "z", "intensity"), ros1=False):
    """A PointCloud2 of float32 `fields` (x, y, z from `points`, intensity = row number)."""
    columns = {"x": points[:, 0], "y": points[:, 1], "z": points[:, 2],
               "intensity": np.arange(points.shape[0], dtype=np.float32)}
    record = np.stack([columns[name] for name in fields], axis=1).astype(np.float32)
    point_field = types["sensor_msgs/msg/PointField"]
    time = types["builtin_interfaces/msg/Time"](sec=stamp, nanosec=0)
    header = (types["std_msgs/msg/Header"](seq=stamp, stamp=time, frame_id="velodyne") if ros1
              else types["std_msgs/msg/Header"](stamp=time, frame_id="velodyne"))
    return types[CLOUD](header=header, height=1, width=points.shape[0],
                        fields=[point_field(name=n, offset=4 * k, datatype=7, count=1)
                                for k, n in enumerate(fields)],
                        is_bigendian=False, point_step=4 * len(fields),
                        row_step=4 * len(fields) * points.shape[0],
                        data=record.view(np.uint8).reshape(-1), is_dense=True)


def make_bag(path, kind, scans, fields=("x", "y", "z", "intensity")):
    typestore = get_typestore(Stores.ROS1_NOETIC if kind == "ros1" else Stores.ROS2_HUMBLE)
    types = typestore.types
    if kind == "ros1":
        writer = Writer1(path)
    else:
        writer = Writer2(path, version=8, storage_plugin=StoragePlugin.MCAP if kind == "mcap"
                         else StoragePlugin.SQLITE3)
    serialize = typestore.serialize_ros1 if kind == "ros1" else typestore.serialize_cdr
    with writer:
        points_conn = writer.add_connection("/points", CLOUD, typestore=typestore)
        text_conn = writer.add_connection("/note", "std_msgs/msg/String", typestore=typestore)
        for k, scan in enumerate(scans):
            stamp = (k + 1) * 10**8
            writer.write(points_conn, stamp, serialize(
                cloud_message(types, scan, k + 1, fields, ros1=kind == "ros1"), CLOUD))
            writer.write(text_conn, stamp + 1, serialize(types["std_msgs/msg/String"](
                data=f"note {k}"), "std_msgs/msg/String"))
    return path


def read_bag(path):
    with AnyReader([pathlib.Path(path)]) as reader:
        out = {}
        for conn, stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append((stamp, reader.deserialize(raw, conn.msgtype)))
    return out


def bag_path(tmp_path, kind, name):
    return tmp_path / (name + (".bag" if kind == "ros1" else ""))


@pytest.fixture(scope="module")
def scans():
    return [street_scan(seed=s, n=6000) for s in (1, 2, 3)]


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_clouds_gain_labels_and_everything_else_is_kept(tmp_path, kind, scans, capsys):
    source = make_bag(bag_path(tmp_path, kind, "in"), kind, scans)
    target = bag_path(tmp_path, kind, "out")
    assert main(["bag", str(source), str(target), "--topic", "/points", "--quiet"]) == 0
    assert "3 clouds segmented" in capsys.readouterr().out
    out = read_bag(target)
    assert [m.data for _, m in out["/note"]] == ["note 0", "note 1", "note 2"]
    for scan, (stamp, msg) in zip(scans, out["/points"]):
        records = cloud_to_array(msg)
        assert msg.header.frame_id == "velodyne" and [f.name for f in msg.fields] == \
            ["x", "y", "z", "intensity", "label"]
        np.testing.assert_array_equal(records["intensity"], np.arange(scan.shape[0]))
        np.testing.assert_array_equal(np.stack([records[a] for a in "xyz"], axis=1), scan)
        np.testing.assert_array_equal(records["label"], pg.segment(scan).labels)
    if kind == "mcap":
        assert any(target.glob("*.mcap"))


def test_split_writes_ground_and_obstacle_clouds(tmp_path, scans):
    source = make_bag(tmp_path / "in", "sqlite3", scans)
    assert main(["bag", str(source), str(tmp_path / "out"), "--topic", "/points", "--split",
                 "--quiet"]) == 0
    out = read_bag(tmp_path / "out")
    assert "/points" not in out
    for scan, (_, ground), (_, obstacles) in zip(scans, out["/points/ground"],
                                                 out["/points/obstacles"]):
        labels = pg.segment(scan).labels
        g, o = cloud_to_array(ground), cloud_to_array(obstacles)
        np.testing.assert_array_equal(g["intensity"], np.flatnonzero(labels))
        np.testing.assert_array_equal(o["intensity"], np.flatnonzero(labels == 0))
        assert ground.header.frame_id == "velodyne"


def test_errors_are_one_line_and_leave_nothing_behind(tmp_path, scans, capsys):
    source = make_bag(tmp_path / "in.bag", "ros1", scans)
    target = tmp_path / "out.bag"

    def fails(args, message):
        assert main(["bag", *args, "--quiet"]) == 1
        err = capsys.readouterr().err.strip()
        assert err.startswith("plane_ground bag: error:") and message in err and "\n" not in err
        assert not target.exists() and list(tmp_path.glob(".out*")) == []

    fails([str(source), str(target), "--topic", "/missing"], "no topic /missing")
    fails([str(source), str(target), "--topic", "/note"], "not PointCloud2")
    no_xyz = make_bag(tmp_path / "noxyz.bag", "ros1", scans, fields=("x", "y", "intensity"))
    fails([str(no_xyz), str(target), "--topic", "/points"], "no z field")
    truncated = tmp_path / "truncated.bag"
    truncated.write_bytes(source.read_bytes()[: source.stat().st_size // 2])
    fails([str(truncated), str(target), "--topic", "/points"], "cannot read the bag")
    fails([str(tmp_path / "absent.bag"), str(target), "--topic", "/points"], "no such bag")
