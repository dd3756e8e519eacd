"""ROS bags without ROS: every sensor_msgs/PointCloud2 of a topic segmented, through rosbags (PyPI).

    python -m plane_ground bag IN OUT --topic /points [--split] [--sensor-height H] [--config P.yaml]

IN is a ROS 1 bag (a ``.bag`` file) or a ROS 2 bag (a folder; sqlite3 or mcap storage); OUT is
written in the same format and storage. Each cloud of the topic keeps its header (frame, stamp)
and every point field, and gains a ``label`` field (uint32: 1 ground, 0 not, as PCL's PointXYZL);
with ``--split`` it is written instead as two clouds, ``<topic>/ground`` and ``<topic>/obstacles``.
Every other topic is copied unchanged. OUT is written under a temporary name and appears only
when the whole bag is done: on any error (a missing topic, a cloud without x, y, z, a truncated
bag) nothing is left behind and BagError says what went wrong, in one line.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import sys

import numpy as np

from . import GroundSegmenter, PlaneFitParams, as_points, record_dtype

CLOUD_TYPES = ("sensor_msgs/msg/PointCloud2", "sensor_msgs/PointCloud2")

_UINT32 = 6


class BagError(RuntimeError):
    """A bag that cannot be segmented: the message names the bag, the topic or the cloud."""


def cloud_to_array(msg) -> np.ndarray:
    """A PointCloud2's points as a structured array over its data (every field, N = height x
    width)."""
    try:
        dtype = record_dtype([(f.name, f.offset, f.datatype, f.count) for f in msg.fields],
                             msg.point_step, msg.is_bigendian)
    except ValueError as error:
        raise BagError(str(error)) from None
    data = np.asarray(msg.data, dtype=np.uint8)
    rows = msg.height
    if data.size < rows * msg.row_step or msg.row_step < msg.width * msg.point_step:
        raise BagError(f"cloud data holds {data.size} bytes, not {rows} rows of {msg.row_step}")
    data = data[: rows * msg.row_step].reshape(rows, msg.row_step)[:, : msg.width * msg.point_step]
    return np.ascontiguousarray(data).reshape(-1).view(dtype)


def _points_of(cloud: np.ndarray) -> np.ndarray:
    # as_points() reads x, y, z in place where they are float32 side by side; the check here only
    # words the error for a bag.
    names = cloud.dtype.names or ()
    missing = [axis for axis in ("x", "y", "z") if axis not in names]
    if missing:
        raise BagError(f"cloud has no {', '.join(missing)} field (fields: {', '.join(names)})")
    return as_points(cloud)


def _with_label(types, msg, records: np.ndarray, labels: np.ndarray):
    field_type = types["sensor_msgs/msg/PointField"]
    offset = (msg.point_step + 3) // 4 * 4
    step = offset + 4
    out = np.zeros((records.shape[0], step), dtype=np.uint8)
    out[:, : msg.point_step] = records.view(np.uint8).reshape(-1, msg.point_step)
    label_bytes = labels.astype(">u4" if msg.is_bigendian else "<u4").view(np.uint8)
    out[:, offset:step] = label_bytes.reshape(-1, 4)
    fields = list(msg.fields) + [field_type(name="label", offset=offset, datatype=_UINT32, count=1)]
    return _cloud(types, msg, fields, step, msg.height, msg.width, out.reshape(-1))


def _subset(types, msg, records: np.ndarray, rows: np.ndarray):
    data = records[rows].view(np.uint8).reshape(-1)
    return _cloud(types, msg, list(msg.fields), msg.point_step, 1, rows.shape[0], data)


def _cloud(types, msg, fields, step, height, width, data):
    cloud_type = types["sensor_msgs/msg/PointCloud2"]
    return cloud_type(header=msg.header, height=height, width=width, fields=fields,
                      is_bigendian=msg.is_bigendian, point_step=step, row_step=step * width,
                      data=np.ascontiguousarray(data, dtype=np.uint8), is_dense=msg.is_dense)


def _progress(done: int, total: int, enabled: bool) -> None:
    if not enabled:
        return
    width = 30
    filled = width * done // max(total, 1)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} clouds")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def segment_bag(source, target, topic: str, params: PlaneFitParams | None = None,
                split: bool = False, progress: bool = False) -> int:
    """Segments every cloud of `topic` in the bag `source` into the new bag `target` (see the
    module's help). Returns the number of clouds segmented. Raises BagError."""
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.rosbag1 import Writer as Writer1
        from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
        from rosbags.typesys import Stores, get_typestore
    except ImportError:  # pragma: no cover (rosbags is a test dependency)
        raise BagError("the bag command needs rosbags: pip install rosbags") from None

    source, target = pathlib.Path(source), pathlib.Path(target)
    if not source.exists():
        raise BagError(f"{source}: no such bag")
    if target.exists():
        raise BagError(f"{target}: exists already; the output must be new")
    ros2 = source.is_dir()
    # Written inside a staging folder under its own name (a ROS 2 bag names its files after its
    # folder), then moved into place whole.
    staging = target.with_name(f".{target.name}.partial")
    _remove(staging)
    staging.mkdir()
    partial = staging / target.name
    segmenter = GroundSegmenter(params)
    try:
        with AnyReader([source]) as reader:
            clouds = [c for c in reader.connections if c.topic == topic]
            if not clouds:
                topics = ", ".join(sorted({c.topic for c in reader.connections})) or "none"
                raise BagError(f"{source}: no topic {topic} (topics: {topics})")
            if any(c.msgtype not in CLOUD_TYPES for c in clouds):
                raise BagError(f"{source}: {topic} is {clouds[0].msgtype}, not PointCloud2")
            total = sum(c.msgcount for c in clouds)
            typestore = get_typestore(Stores.ROS2_HUMBLE if ros2 else Stores.ROS1_NOETIC)
            types = typestore.types
            if ros2:
                storage = (StoragePlugin.MCAP if any(source.glob("*.mcap"))
                           else StoragePlugin.SQLITE3)
                writer = Writer2(partial, version=8, storage_plugin=storage)
            else:
                writer = Writer1(partial)
            cloud_msgtype = "sensor_msgs/msg/PointCloud2"
            with writer:
                outputs = {}
                for conn in reader.connections:
                    if conn.topic == topic:
                        names = ([f"{topic}/ground", f"{topic}/obstacles"] if split else [topic])
                        outputs[conn.id] = [_add(writer, name, cloud_msgtype, conn, typestore)
                                            for name in names]
                    else:
                        outputs[conn.id] = [_add(writer, conn.topic, conn.msgtype, conn, None)]
                done = 0
                for conn, timestamp, raw in reader.messages():
                    if conn.topic != topic:
                        writer.write(outputs[conn.id][0], timestamp, raw)
                        continue
                    msg = reader.deserialize(raw, conn.msgtype)
                    try:
                        records = cloud_to_array(msg)
                        labels = segmenter.segment(_points_of(records)).labels
                    except (BagError, ValueError, TypeError) as error:
                        raise BagError(f"{source}: {topic} cloud {done} at {timestamp} ns: "
                                       f"{error}") from None
                    if split:
                        pieces = [_subset(types, msg, records, np.flatnonzero(labels)),
                                  _subset(types, msg, records, np.flatnonzero(labels == 0))]
                    else:
                        pieces = [_with_label(types, msg, records, labels)]
                    for out, piece in zip(outputs[conn.id], pieces):
                        data = (typestore.serialize_cdr(piece, cloud_msgtype) if ros2
                                else typestore.serialize_ros1(piece, cloud_msgtype))
                        writer.write(out, timestamp, data)
                    done += 1
                    _progress(done, total, progress)
        os.replace(partial, target)
        _remove(staging)
        return done
    except BagError:
        _remove(staging)
        raise
    except Exception as error:  # a truncated or corrupt bag: rosbags' own errors, in one line
        _remove(staging)
        detail = " ".join(str(error).split()) or type(error).__name__
        raise BagError(f"{source}: cannot read the bag: {detail}") from None


def _add(writer, topic, msgtype, conn, typestore):
    """The output connection for `topic`, with the input connection's metadata where it has it."""
    ext = conn.ext
    if hasattr(ext, "offered_qos_profiles"):  # ROS 2
        if typestore is not None:
            return writer.add_connection(topic, msgtype, typestore=typestore,
                                         offered_qos_profiles=ext.offered_qos_profiles)
        return writer.add_connection(topic, msgtype, msgdef=conn.msgdef.data, rihs01=conn.digest,
                                     serialization_format=ext.serialization_format,
                                     offered_qos_profiles=ext.offered_qos_profiles)
    if typestore is not None:
        return writer.add_connection(topic, msgtype, typestore=typestore, callerid=ext.callerid,
                                     latching=ext.latching)
    return writer.add_connection(topic, msgtype, msgdef=conn.msgdef.data, md5sum=conn.digest,
                                 callerid=ext.callerid, latching=ext.latching)


def _remove(path: pathlib.Path) -> None:
    if path.is_dir():
        shutil.rmtree(path, ignore_errors=True)
    elif path.exists():
        path.unlink()
