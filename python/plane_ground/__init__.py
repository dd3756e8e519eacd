"""plane_ground: ground segmentation of LiDAR scans by plane fitting per area.

NumPy in, NumPy out::

    import plane_ground as pg
    points = pg.read_kitti_bin("000000.bin")          # (N, 4) float32: x, y, z, intensity
    result = pg.segment(points, sensor_height_m=1.73)  # one-off; GroundSegmenter for many scans
    ground = points[result.ground_indices]

Points are rows of x, y, z in metres (the sensor frame, z up, unless ``sensor_pose`` says
otherwise): a float32 or float64 array of shape (N, >= 3), any row stride, or a structured array
with fields ``x``, ``y``, ``z`` (what pypcd4 and rosbags give). A float32 array whose x, y, z are
consecutive in a row is read where it lies, without a copy; anything else is copied once, as
float32, before the segmentation. The C++ core runs without the GIL.
"""

from __future__ import annotations

import copy as _copy

import numpy as _np

from ._plane_ground import (  # noqa: F401  (re-exported)
    AreaLayout,
    AreaStatus,
    GpfParams,
    MountEstimation,
    PlaneFitParams,
    RansacParams,
    ScanDiagnosis,
    SensorPose,
    StepTimes,
    Zone,
    read_kitti_bin,
    read_labels,
    sensor_presets,
)
from . import _plane_ground as _core
from ._params import from_dict, from_yaml, to_dict, to_yaml  # noqa: F401  (also methods of params)

__all__ = [
    "AreaLayout",
    "AreaStatus",
    "GpfParams",
    "GpfSegmenter",
    "GroundSegmenter",
    "MountEstimation",
    "PatchworkppAdapter",
    "PlaneFitParams",
    "RansacParams",
    "RansacSegmenter",
    "Result",
    "ScanDiagnosis",
    "SensorPose",
    "StepTimes",
    "Zone",
    "as_points",
    "from_dict",
    "from_yaml",
    "read_kitti_bin",
    "read_labels",
    "read_pcd",
    "record_dtype",
    "score",
    "segment",
    "segment_many",
    "sensor_presets",
    "to_dict",
    "to_yaml",
]


def as_points(points) -> _np.ndarray:
    """The (N, 3) float32 view of x, y, z that the core reads: the input itself (a view, no copy)
    when it already holds float32 x, y, z side by side in each row, else a float32 copy.

    Raises TypeError for a dtype that is not a float (or a structured array without x, y, z
    fields), ValueError for a shape other than (N, >= 3)."""
    array = _np.asarray(points)
    if array.dtype.names is not None:
        return _structured_points(array)
    if array.dtype.kind != "f":
        raise TypeError(f"points: expected float32 or float64 values, got {array.dtype}")
    if array.ndim != 2 or array.shape[1] < 3:
        raise ValueError(f"points: expected shape (N, >= 3), got {array.shape}")
    xyz = array[:, :3]
    if xyz.dtype == _np.float32 and _reads_in_place(xyz):
        return xyz
    return _np.ascontiguousarray(xyz, dtype=_np.float32)


def _reads_in_place(xyz: _np.ndarray) -> bool:
    # x, y, z consecutive within a row, rows forwards in memory (any distance apart).
    return xyz.shape[0] <= 1 or (xyz.strides[1] == 4 and xyz.strides[0] > 0)


def _structured_points(array: _np.ndarray) -> _np.ndarray:
    names = array.dtype.names
    missing = [axis for axis in ("x", "y", "z") if axis not in names]
    if missing:
        raise TypeError(f"points: a structured array needs fields x, y, z; missing {missing}")
    array = array.reshape(-1)
    fields = [array.dtype.fields[axis] for axis in ("x", "y", "z")]
    x_offset = fields[0][1]
    side_by_side = all(f[0] == _np.dtype(_np.float32) for f in fields) and [f[1] for f in fields] == [
        x_offset,
        x_offset + 4,
        x_offset + 8,
    ]
    # The core takes row strides in whole floats (as NumPy hands them over).
    if side_by_side and array.shape[0] > 0 and array.strides[0] > 0 and array.strides[0] % 4 == 0:
        # A view of the records' x, y, z: the x column's view, widened to three floats.
        return _np.lib.stride_tricks.as_strided(
            array["x"], shape=(array.shape[0], 3), strides=(array.strides[0], 4), writeable=False
        )
    return _np.stack([array[axis] for axis in ("x", "y", "z")], axis=1).astype(_np.float32)


# Point field datatypes, numbered as PCL's PCLPointField and ROS's sensor_msgs/PointField number
# them (ROS stops at 8).
_FIELD_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 8: "f8", 9: "i8",
                10: "u8"}


def record_dtype(fields, point_step: int, big_endian: bool = False) -> _np.dtype:
    """The structured dtype of packed points with `fields` ((name, offset, datatype, count) each,
    as a .pcd file or a PointCloud2 lists them; "_" padding left out) and `point_step` bytes a
    point. Raises ValueError for a datatype outside 1-10."""
    endian = ">" if big_endian else "<"
    names, formats, offsets = [], [], []
    for name, offset, datatype, count in fields:
        if datatype not in _FIELD_TYPES:
            raise ValueError(f"field '{name}' has datatype {datatype}, not 1-10")
        if name == "_":
            continue
        kind = endian + _FIELD_TYPES[datatype]
        names.append(name)
        formats.append((kind, (count,)) if count > 1 else kind)
        offsets.append(offset)
    return _np.dtype({"names": names, "formats": formats, "offsets": offsets,
                      "itemsize": max(point_step, 1)})


def read_pcd(path: str, with_viewpoint: bool = False):
    """A .pcd file (ascii, binary or binary_compressed) through the library's own checked reader:
    a structured array of its points (every field by name, padding left out; height x width
    points, row by row). With ``with_viewpoint``, also the file's VIEWPOINT as ``(origin (x, y, z)
    in metres, orientation (w, x, y, z))``. Raises RuntimeError naming the file and the problem."""
    cloud = _core._read_pcd(str(path))
    dtype = record_dtype(cloud["fields"], cloud["point_step"])
    points = cloud["data"].view(dtype) if cloud["point_step"] else _np.zeros(0, dtype)
    if with_viewpoint:
        return points, (cloud["origin"], cloud["orientation"])
    return points


class Result:
    """One scan's segmentation.

    Attributes:
        labels: per point, 1 ground and 0 not (uint8, N). Non-finite points are never ground,
            nor, with planefit, points at exactly (0, 0, 0) (a driver's padding).
        ground_indices, nonground_indices: row numbers of each side (int64).
        normals (K x 3), offsets (K, m), centroids (K x 3, m), status (K, AreaStatus values),
        fit_point_counts, area_point_counts: every area's plane, n . p + d = 0 (RANSAC: K = 1).
        diagnosis: ScanDiagnosis (the mount found, warnings); step_ms: StepTimes (ms);
        beam_spacing_deg: the beam spacing the column check used (degrees).
        core_ms: wall time of the C++ call alone (ms; None for segment_many()'s scans).
    """

    __slots__ = ("labels", "_scan", "_arrays", "_ground", "_nonground", "_timed")

    def __init__(self, scan, labels, timed=True):
        # Only references here: everything else is read from the C++ result when asked for.
        self.labels = labels
        self._scan = scan
        self._arrays = None
        self._ground = None
        self._nonground = None
        self._timed = timed

    diagnosis = property(lambda self: self._scan.diagnosis)
    step_ms = property(lambda self: self._scan.step_ms)
    beam_spacing_deg = property(lambda self: self._scan.beam_spacing_deg)
    core_ms = property(lambda self: self._scan.core_ms if self._timed else None)

    def _plane_array(self, name):
        # Made on first use, then kept: a NumPy array costs microseconds to make.
        if self._arrays is None:
            self._arrays = {}
        if name not in self._arrays:
            self._arrays[name] = getattr(self._scan, name)
        return self._arrays[name]

    normals = property(lambda self: self._plane_array("normals"))
    offsets = property(lambda self: self._plane_array("offsets"))
    centroids = property(lambda self: self._plane_array("centroids"))
    status = property(lambda self: self._plane_array("status"))
    fit_point_counts = property(lambda self: self._plane_array("fit_point_counts"))
    area_point_counts = property(lambda self: self._plane_array("area_point_counts"))

    @property
    def ground_indices(self) -> _np.ndarray:
        if self._ground is None:
            self._ground = _np.flatnonzero(self.labels)
        return self._ground

    @property
    def nonground_indices(self) -> _np.ndarray:
        if self._nonground is None:
            self._nonground = _np.flatnonzero(self.labels == 0)
        return self._nonground

    def __repr__(self) -> str:
        n = self.labels.shape[0]
        return (f"Result({n} points, {int(self.labels.sum())} ground, {self.normals.shape[0]} "
                f"areas, warnings={list(self.diagnosis.warning_names)})")


_FLOAT32 = _np.dtype(_np.float32)


def _core_rows(points):
    # What the core reads: the common case (a float32 array whose rows start with x, y, z side by
    # side: what read_kitti_bin() and most readers give) as it is, in a few attribute reads, since
    # each line of Python here costs more than the C++ call's bookkeeping; anything else through
    # as_points().
    if (type(points) is _np.ndarray and points.dtype is _FLOAT32 and points.ndim == 2
            and points.shape[1] >= 3 and points.strides[1] == 4 and points.strides[0] > 0):
        return points
    return as_points(points)


class _Segmenter:
    # What the three segmenters share: a C++ method object with its buffers, and pickling by
    # parameters.
    _params_type = None
    _core_type = None

    def __init__(self, params=None, **overrides):
        self._core = self._core_type(_params_from(params, overrides, self._params_type))

    @property
    def params(self):
        return self._core.params

    @params.setter
    def params(self, params) -> None:
        self._core.params = params

    def segment(self, points) -> Result:
        """Segments one scan (see the module's help for the accepted arrays)."""
        rows = _core_rows(points)
        labels = _np.empty(rows.shape[0], _np.uint8)
        return Result(self._core.segment(rows, labels), labels)

    def __getstate__(self):
        return {"params": self.params}

    def __setstate__(self, state):
        self.__init__(state["params"])


class GroundSegmenter(_Segmenter):
    """The method with its own reusable buffers: keep one per stream of scans (a scan of the same
    size then allocates nothing). One object must not be used from two threads at once; separate
    objects may (each call releases the GIL)."""

    _params_type = PlaneFitParams
    _core_type = _core._GroundSegmenter

    def __init__(self, params: PlaneFitParams | None = None, **overrides):
        super().__init__(params, **overrides)


class GpfSegmenter(_Segmenter):
    """The GPF baseline (Zermas et al. 2017), or R-GPF with ``regionwise=True``; one plane per
    region (segments along x, or the areas of ``layout``). Same use as GroundSegmenter."""

    _params_type = GpfParams
    _core_type = _core._GpfSegmenter

    def __init__(self, params: GpfParams | None = None, **overrides):
        super().__init__(params, **overrides)


class RansacSegmenter(_Segmenter):
    """The RANSAC baseline: one plane for the whole scan, PCL's fixed-seed RANSAC with a
    perpendicular-plane model, steps and draws repeated without PCL (RansacParams). Same use as
    GroundSegmenter; the result has one plane."""

    _params_type = RansacParams
    _core_type = _core._RansacSegmenter

    def __init__(self, params: RansacParams | None = None, **overrides):
        super().__init__(params, **overrides)


def _params_from(params, overrides, kind):
    if params is None:
        params = kind()
    elif not isinstance(params, kind):
        raise TypeError(f"params: expected {kind.__name__}, got {type(params).__name__}")
    elif overrides:
        params = _copy.copy(params)  # the caller's object stays as it was
    for name, value in overrides.items():
        if not hasattr(params, name) or name.startswith("_"):
            raise TypeError(f"{kind.__name__} has no parameter '{name}'")
        setattr(params, name, value)
    params.validate()
    return params


def segment(points, params: PlaneFitParams | None = None, **overrides) -> Result:
    """Segments one scan with ``params`` (default: PlaneFitParams()), any field overridden by
    keyword: ``segment(points, sensor_height_m=1.84)``. For many scans keep a GroundSegmenter."""
    return GroundSegmenter(params, **overrides).segment(points)


def segment_many(scans, params: PlaneFitParams | None = None, threads: int = 0,
                 **overrides) -> list[Result]:
    """Segments a list of scans side by side in C++ on up to ``threads`` threads (0: every core),
    one scan per thread; the labels are those of one scan at a time."""
    chosen = _params_from(params, overrides, PlaneFitParams)
    views = [_core_rows(scan) for scan in scans]
    return [Result(scan, labels, timed=False)
            for scan, labels in _core._segment_many(chosen, views, int(threads))]


def score(points, predicted, labels, preset: str = "semantickitti", rule: str = "patchwork++",
          sensor_height_m: float | None = None) -> dict:
    """Precision, recall, F1 and accuracy (fractions) of one frame's predicted ground against its
    semantic labels, with the C++ metrics. ``preset``: semantickitti, nuscenes or rellis3d;
    ``rule``: patchwork++ (vegetation, unlabeled and outliers left out) or patchwork.
    ``sensor_height_m`` (m) matters only to the patchwork rule; default: the preset's sensor."""
    if sensor_height_m is None:
        sensor_height_m = _core._default_sensor_height(preset)
    predicted = _np.ascontiguousarray(predicted, dtype=_np.uint8)
    labels = _np.ascontiguousarray(labels, dtype=_np.uint32)
    return _core._score(as_points(points), predicted.reshape(-1), labels.reshape(-1), preset, rule,
                        float(sensor_height_m))


class PatchworkppAdapter:
    """pypatchworkpp's call shape over GroundSegmenter, for code moving from Patchwork++::

        segmenter = PatchworkppAdapter(plane_ground.PlaneFitParams())
        segmenter.estimateGround(points)        # (N, >= 3) array
        ground = segmenter.getGround()          # (G, 3) float32
        obstacles = segmenter.getNonground()

    Only the calls above; Patchwork++'s own parameters do not carry over (set the PlaneFitParams
    fields instead)."""

    def __init__(self, params: PlaneFitParams | None = None, **overrides):
        self._segmenter = GroundSegmenter(params, **overrides)
        self._points = _np.zeros((0, 3), _np.float32)
        self._result = None

    def estimateGround(self, points) -> None:  # noqa: N802  (pypatchworkpp's name)
        self._points = as_points(points)
        self._result = self._segmenter.segment(self._points)

    def _need_result(self) -> Result:
        if self._result is None:
            raise RuntimeError("call estimateGround(points) first")
        return self._result

    def getGround(self) -> _np.ndarray:  # noqa: N802
        return _np.array(self._points[self._need_result().ground_indices])

    def getNonground(self) -> _np.ndarray:  # noqa: N802
        return _np.array(self._points[self._need_result().nonground_indices])

    def getGroundIndices(self) -> _np.ndarray:  # noqa: N802
        return self._need_result().ground_indices.astype(_np.int32)

    def getNongroundIndices(self) -> _np.ndarray:  # noqa: N802
        return self._need_result().nonground_indices.astype(_np.int32)
