// plane_ground._plane_ground: the nanobind module under the Python package (python/plane_ground).
// It binds plane_ground::core (the method and the RANSAC, GPF and R-GPF baselines' cores, on a view
// of the caller's points) and the PCL-free scan readers and metrics;
// python/plane_ground/__init__.py adds the NumPy conveniences (dtype, strides, structured arrays)
// on top. Every call that segments releases the GIL, and a float32 array of x, y, z columns is read
// where it lies: no copy.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <omp.h>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/io/scans.h>
#include <plane_ground/ransac_segmenter.h>
#include <plane_ground/sensor_presets.h>

#include "core/core_support.h"  // detail::resolve_thread_count
#include "io/pcd_format.h"      // the library's own .pcd reader, PCL-free

namespace nb = nanobind;
using namespace nb::literals;

namespace plane_ground::python {
namespace {

// Rows of x, y, z (float32, the first three columns, consecutive), any row stride: what a
// PointView reads without a copy. The Python layer hands every other layout over as a copy.
using PointArray = nb::ndarray<const float, nb::ndim<2>, nb::device::cpu>;

PointView view_of(const PointArray& points) {
  if (points.shape(1) < 3)
    throw std::invalid_argument("points: need at least 3 columns (x, y, z), got " +
                                std::to_string(points.shape(1)));
  if (points.shape(0) > 0 && points.stride(1) != 1)
    throw std::invalid_argument("points: x, y, z must be consecutive float32 values in a row");
  if (points.shape(0) > 1 && points.stride(0) <= 0)
    throw std::invalid_argument("points: rows must run forwards in memory");
  const auto stride_bytes =
      static_cast<std::size_t>(points.shape(0) > 1 ? points.stride(0) : 3) * sizeof(float);
  return PointView(points.data(), points.shape(0), stride_bytes);
}

// A NumPy array that owns a copy of `values` (shape `shape`).
template <typename T>
nb::ndarray<nb::numpy, T> numpy_copy(const T* values, std::size_t count,
                                     std::initializer_list<std::size_t> shape) {
  auto* owned = new T[count > 0 ? count : 1];
  if (count > 0) std::memcpy(owned, values, count * sizeof(T));
  nb::capsule free_when_done(owned, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return nb::ndarray<nb::numpy, T>(owned, shape, free_when_done);
}

// One scan's result but the labels, as C++ values until asked for: each plane array is made on
// first use, the diagnosis and step times when read (making a NumPy array or a Python object costs
// microseconds of Python's time; one object per scan is the least the binding can make).
struct PyScan {
  std::vector<Plane> planes;
  ScanDiagnosis diagnosis;
  SegmentationResult::StepTimes step_ms;
  float beam_spacing_deg = 0.f;
  double core_ms = 0.0;  ///< wall time of the C++ call alone

  PyScan() = default;
  PyScan(const SegmentationResult& r, double core_ms)
      : planes(r.planes),
        diagnosis(r.diagnosis),
        step_ms(r.step_ms),
        beam_spacing_deg(r.beam_spacing_deg),
        core_ms(core_ms) {}

  template <typename T, typename Get>
  nb::ndarray<nb::numpy, T> column(std::size_t width, Get get) const {
    std::vector<T> values(planes.size() * width);
    for (std::size_t a = 0; a < planes.size(); ++a) get(planes[a], values.data() + a * width);
    if (width == 1) return numpy_copy(values.data(), values.size(), {planes.size()});
    return numpy_copy(values.data(), values.size(), {planes.size(), width});
  }
};

// A read-only property of _Scan: one value (width 1) or row (width 3) per area, as a NumPy array
// made when asked for.
template <typename T, typename Get>
void plane_column(nb::class_<PyScan>& scan, const char* name, std::size_t width, Get get) {
  scan.def_prop_ro(
      name, [width, get](const PyScan& p) { return p.column<T>(width, get); }, nb::rv_policy::move);
}

// The labels, into a NumPy array of the scan's length that the caller made (np.empty: making one
// here, through nanobind, costs more than the copy).
using LabelArray = nb::ndarray<std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

void copy_labels(const SegmentationResult& r, LabelArray& labels) {
  if (labels.shape(0) != r.ground.size())
    throw std::invalid_argument("labels: room for " + std::to_string(labels.shape(0)) +
                                " labels, the scan has " + std::to_string(r.ground.size()));
  if (!r.ground.empty()) std::memcpy(labels.data(), r.ground.data(), r.ground.size());
}

// A method with its buffers, kept across calls: a scan of the same size allocates nothing.
// `Segment` runs it: (view, params, workspace, result).
template <typename ParamsT, typename WorkspaceT, typename Segment>
class PyMethod {
 public:
  using Params = ParamsT;
  explicit PyMethod(const Params& params) : params_(params) { params_.validate(); }
  const Params& params() const { return params_; }
  void set_params(const Params& params) {
    params.validate();
    params_ = params;
  }

  PyScan segment(const PointArray& points, LabelArray labels) {
    const PointView view = view_of(points);
    double core_ms;
    {
      nb::gil_scoped_release release;
      const auto start = std::chrono::steady_clock::now();
      Segment{}(view, params_, workspace_, result_);
      core_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
    }
    copy_labels(result_, labels);
    return PyScan(result_, core_ms);
  }

 private:
  Params params_;
  WorkspaceT workspace_;
  SegmentationResult result_;
};

struct RunPlaneFit {
  void operator()(const PointView& v, const PlaneFitParams& p, Workspace& w,
                  SegmentationResult& r) const {
    segment_ground(v, IndexSpan{}, p, w, r);
  }
};
struct RunGpf {
  void operator()(const PointView& v, const GpfParams& p, GpfWorkspace& w,
                  SegmentationResult& r) const {
    segment_ground_gpf(v, IndexSpan{}, p, w, r);
  }
};
struct RunRansac {
  void operator()(const PointView& v, const RansacParams& p, RansacWorkspace& w,
                  SegmentationResult& r) const {
    segment_ground_ransac(v, IndexSpan{}, p, w, r);
  }
};
using PySegmenter = PyMethod<PlaneFitParams, Workspace, RunPlaneFit>;
using PyGpfSegmenter = PyMethod<GpfParams, GpfWorkspace, RunGpf>;
using PyRansacSegmenter = PyMethod<RansacParams, RansacWorkspace, RunRansac>;

template <typename Method>
void bind_method(nb::module_& m, const char* name) {
  nb::class_<Method>(m, name)
      .def(nb::init<const typename Method::Params&>(), "params"_a)
      .def_prop_rw("params", &Method::params, &Method::set_params)
      .def("segment", &Method::segment, "points"_a, "labels"_a,
           "float32 rows of x, y, z (m), consecutive within a row, any row stride; the labels "
           "(uint8, one per row) written into `labels`");
}

// Scans segmented side by side on up to `threads` threads (0: every core), each scan on one
// thread with its own buffers: the labels are those of one scan at a time.
std::vector<std::pair<PyScan, nb::ndarray<nb::numpy, std::uint8_t>>> segment_many(
    const PlaneFitParams& params, const std::vector<PointArray>& scans, int threads) {
  params.validate();
  std::vector<PointView> views;
  views.reserve(scans.size());
  for (const PointArray& scan : scans) views.push_back(view_of(scan));
  PlaneFitParams per_scan = params;
  per_scan.num_threads = 1;
  const int workers =
      std::max(1, std::min<int>(detail::resolve_thread_count(threads),
                                static_cast<int>(std::max<std::size_t>(1, scans.size()))));
  std::vector<SegmentationResult> results(scans.size());
  std::vector<std::string> errors(scans.size());
  {
    nb::gil_scoped_release release;
    std::vector<Workspace> workspaces(static_cast<std::size_t>(workers));
#pragma omp parallel for num_threads(workers) schedule(dynamic, 1)
    for (std::int64_t s = 0; s < static_cast<std::int64_t>(scans.size()); ++s) {
      try {
        segment_ground(views[s], IndexSpan{}, per_scan, workspaces[omp_get_thread_num()],
                       results[s]);
      } catch (const std::exception& e) {
        errors[s] = e.what();
      }
    }
  }
  for (std::size_t s = 0; s < errors.size(); ++s)
    if (!errors[s].empty())
      throw std::runtime_error("scan " + std::to_string(s) + ": " + errors[s]);
  std::vector<std::pair<PyScan, nb::ndarray<nb::numpy, std::uint8_t>>> out;
  out.reserve(results.size());
  for (const SegmentationResult& r : results)
    out.emplace_back(PyScan(r, 0.0),
                     numpy_copy(r.ground.data(), r.ground.size(), {r.ground.size()}));
  return out;
}

// Precision, recall, F1 and accuracy of one frame under a rule (the C++ metrics).
nb::dict score(const PointArray& points,
               nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig> predicted,
               nb::ndarray<const std::uint32_t, nb::ndim<1>, nb::c_contig> labels,
               const std::string& preset, const std::string& rule, float sensor_height_m) {
  const PointView view = view_of(points);
  if (predicted.shape(0) != view.size() || labels.shape(0) != view.size())
    throw std::invalid_argument(
        "score: points, predictions and labels differ in length (" + std::to_string(view.size()) +
        ", " + std::to_string(predicted.shape(0)) + ", " + std::to_string(labels.shape(0)) + ")");
  const std::vector<std::uint8_t> pred(predicted.data(), predicted.data() + predicted.shape(0));
  const std::vector<std::uint32_t> truth(labels.data(), labels.data() + labels.shape(0));
  const eval::Confusion c = eval::score_frame(view, pred, truth, eval::parse_label_preset(preset),
                                              eval::parse_rule(rule), sensor_height_m);
  nb::dict out;
  out["precision"] = c.precision(), out["recall"] = c.recall(), out["f1"] = c.f1();
  out["accuracy"] = c.accuracy();
  out["true_positive"] = c.true_positive, out["false_positive"] = c.false_positive;
  out["true_negative"] = c.true_negative, out["false_negative"] = c.false_negative;
  return out;
}

}  // namespace
}  // namespace plane_ground::python

NB_MODULE(_plane_ground, m) {
  using namespace plane_ground;
  using namespace plane_ground::python;
  m.doc() = "plane_ground's C++ core (plane_ground::core). Use the package plane_ground.";

  nb::enum_<MountEstimation>(m, "MountEstimation",
                             "How the mount (ground height and tilt) is found")
      .value("ESTIMATE", MountEstimation::kEstimate,
             "estimated from every scan; overrides the configuration where the scan contradicts it")
      .value("FIXED", MountEstimation::kFixed, "sensor_height_m and sensor_pose taken as true");
  nb::enum_<AreaStatus>(m, "AreaStatus", "What happened to an area")
      .value("EMPTY", AreaStatus::kEmpty)
      .value("FITTED", AreaStatus::kFitted)
      .value("BORROWED", AreaStatus::kBorrowed)
      .value("REJECTED_NORMAL", AreaStatus::kRejectedNormal)
      .value("REJECTED_HEIGHT", AreaStatus::kRejectedHeight);

  nb::class_<Zone>(m, "Zone", "One zone of the area layout: rings x sectors out to outer_radius_m")
      .def(nb::init<>())
      .def(
          "__init__",
          [](Zone* z, float outer_radius_m, std::uint32_t rings, std::uint32_t sectors) {
            new (z) Zone{outer_radius_m, rings, sectors};
          },
          "outer_radius_m"_a, "rings"_a, "sectors"_a)
      .def_rw("outer_radius_m", &Zone::outer_radius_m, "outer edge of the zone (m)")
      .def_rw("rings", &Zone::rings, "rings in the zone (>= 1)")
      .def_rw("sectors", &Zone::sectors, "sectors per ring (>= 1)");
  nb::class_<AreaLayout>(m, "AreaLayout", "Concentric zones of rings and sectors")
      .def(nb::init<>())
      .def_rw("min_range_m", &AreaLayout::min_range_m, "inner edge of the first zone (m)")
      .def_rw("zones", &AreaLayout::zones, "the zones, innermost first")
      .def("max_range_m", &AreaLayout::max_range_m, "outer radius of the last zone (m)")
      .def("validate", [](const AreaLayout& l) { l.validate(); });
  nb::class_<SensorPose>(m, "SensorPose", "The sensor's pose in the cloud's frame")
      .def(nb::init<>())
      .def_rw("x_m", &SensorPose::x_m, "sensor origin x in the cloud's frame (m)")
      .def_rw("y_m", &SensorPose::y_m, "sensor origin y in the cloud's frame (m)")
      .def_rw("z_m", &SensorPose::z_m, "sensor origin z in the cloud's frame (m)")
      .def_rw("roll_deg", &SensorPose::roll_deg, "rotation about the cloud's x axis (degrees)")
      .def_rw("pitch_deg", &SensorPose::pitch_deg, "rotation about the cloud's y axis (degrees)")
      .def_rw("yaw_deg", &SensorPose::yaw_deg, "rotation about the cloud's z axis (degrees)");

  nb::class_<PlaneFitParams> params(m, "PlaneFitParams",
                                    "Every parameter of the method, under its C++ name. Lengths in "
                                    "metres, angles in degrees, in the sensor frame (z up).");
  params.def(nb::init<>())
      .def("validate", &PlaneFitParams::validate,
           "Raises ValueError naming the first field out of range")
      .def("effective_layout", &PlaneFitParams::effective_layout)
      .def_static("for_sensor", &PlaneFitParams::for_sensor, "preset_name"_a,
                  "The parameters of a sensor preset (see sensor_presets()); ValueError for an "
                  "unknown name")
      .def_rw("sensor_height_m", &PlaneFitParams::sensor_height_m,
              "sensor origin's height above the ground under it (m); the prior of the first ring")
      .def_rw("sensor_pose", &PlaneFitParams::sensor_pose, "the sensor's pose in the cloud's frame")
      .def_rw("mount_estimation", &PlaneFitParams::mount_estimation, "ESTIMATE or FIXED")
      .def_rw("mount_height_tolerance_m", &PlaneFitParams::mount_height_tolerance_m,
              "the estimate replaces sensor_height_m when further than this from it (m)")
      .def_rw("mount_level_tilt_deg", &PlaneFitParams::mount_level_tilt_deg,
              "the scan is levelled when its ground tilts more than this (degrees)")
      .def_rw("layout", &PlaneFitParams::layout, "the area layout")
      .def_rw("enable_area_division", &PlaneFitParams::enable_area_division,
              "step 1: areas (False: one plane for the scan)")
      .def_rw("enable_fitting_point_screening", &PlaneFitParams::enable_fitting_point_screening,
              "step 2: screen fitting points by height and the ground already found")
      .def_rw("enable_normal_screening", &PlaneFitParams::enable_normal_screening,
              "step 4: reject planes by normal and height step")
      .def_rw("lowest_point_count", &PlaneFitParams::lowest_point_count,
              "points averaged for an area's lowest-point height")
      .def_rw("seed_height_margin_m", &PlaneFitParams::seed_height_margin_m,
              "seeds lie under the lowest-point height plus this (m)")
      .def_rw("prediction_margin_m", &PlaneFitParams::prediction_margin_m,
              "candidates lie at most this above the neighbour's plane (m)")
      .def_rw("reflection_depth_m", &PlaneFitParams::reflection_depth_m,
              "candidates lie at most this below the neighbour's plane (m)")
      .def_rw("enable_lower_ground", &PlaneFitParams::enable_lower_ground,
              "an area with nothing near the predicted ground may fit lower ground (a ditch's "
              "floor)")
      .def_rw("min_fit_points", &PlaneFitParams::min_fit_points,
              "fewer fitting points: no plane of the area's own")
      .def_rw("min_height_fit_points", &PlaneFitParams::min_height_fit_points,
              "fewer than min_fit_points but this many near the lowest: the area's height under "
              "the neighbour's normal (min_fit_points = off)")
      .def_rw("min_fit_spread_m", &PlaneFitParams::min_fit_spread_m,
              "a fit narrower than this keeps the neighbour's normal (m)")
      .def_rw("fit_iterations", &PlaneFitParams::fit_iterations, "plane fits per area (>= 1)")
      .def_rw("max_normal_angle_deg", &PlaneFitParams::max_normal_angle_deg,
              "steepest plane accepted, from the reference normal (degrees)")
      .def_rw("estimate_reference_normal", &PlaneFitParams::estimate_reference_normal,
              "reference normal from the first ring's ground (False: +z)")
      .def_rw("max_height_step_m", &PlaneFitParams::max_height_step_m,
              "highest step up from the neighbour's prediction (m)")
      .def_rw("distance_threshold_m", &PlaneFitParams::distance_threshold_m,
              "ground: at most this above the plane (m)")
      .def_rw("max_depth_below_m", &PlaneFitParams::max_depth_below_m,
              "ground: at most this below the plane (m)")
      .def_rw("enable_column_check", &PlaneFitParams::enable_column_check,
              "step 5: not ground at the foot of a vertical structure")
      .def_rw("column_azimuth_deg", &PlaneFitParams::column_azimuth_deg,
              "column width in azimuth (degrees)")
      .def_rw("column_radial_m", &PlaneFitParams::column_radial_m, "column depth in range (m)")
      .def_rw("column_gap_m", &PlaneFitParams::column_gap_m,
              "smallest gap to the next return above for ground (m)")
      .def_rw("column_gap_beams", &PlaneFitParams::column_gap_beams,
              "the gap grows as range x this many beam spacings")
      .def_rw("beam_spacing_deg", &PlaneFitParams::beam_spacing_deg,
              "vertical beam spacing (degrees; 0: estimated per scan)")
      .def_rw("column_cap_m", &PlaneFitParams::column_cap_m,
              "returns higher than this above the plane are not looked at (m)")
      .def_rw("sparse_foot_reach_m", &PlaneFitParams::sparse_foot_reach_m,
              "sparse scans: a candidate with a return from column_gap_m to this far over it "
              "at its column's lowest level is a foot, not ground (m; 0 = off)")
      .def_rw("sparse_surface_m", &PlaneFitParams::sparse_surface_m,
              "sparse scans: a candidate within this horizontally of a surface over it (a return "
              "above the threshold, or the line through the two nearest) is a foot (m; 0 = off)")
      .def_rw("enable_slope_following", &PlaneFitParams::enable_slope_following,
              "follow ground rising or falling away from its area's plane")
      .def_rw("max_slope_deg", &PlaneFitParams::max_slope_deg, "steepest slope followed (degrees)")
      .def_rw("classify_out_of_range", &PlaneFitParams::classify_out_of_range,
              "classify points outside the layout's range against the nearest ring")
      .def_rw("num_threads", &PlaneFitParams::num_threads, "OpenMP threads (0: every core)");

  nb::class_<RansacParams>(m, "RansacParams",
                           "The RANSAC baseline's parameters (its filter needs PCL: C++ only; here "
                           "for YAML files shared with the tools)")
      .def(nb::init<>())
      .def("validate", &RansacParams::validate)
      .def_rw("sensor_height_m", &RansacParams::sensor_height_m,
              "expected ground z = -this (m): candidates and the plane's check")
      .def_rw("distance_threshold_m", &RansacParams::distance_threshold_m,
              "inlier and ground distance (m)")
      .def_rw("max_angle_deg", &RansacParams::max_angle_deg,
              "largest tilt of the plane from the up axis (degrees)")
      .def_rw("max_iterations", &RansacParams::max_iterations, "RANSAC iterations")
      .def_rw("num_threads", &RansacParams::num_threads, "threads of the classification pass");

  nb::class_<GpfParams>(m, "GpfParams", "GPF (Zermas et al. 2017) and R-GPF (regionwise=True)")
      .def(nb::init<>())
      .def("validate", &GpfParams::validate)
      .def_rw("sensor_height_m", &GpfParams::sensor_height_m, "sensor height (m): reflections")
      .def_rw("lowest_point_count", &GpfParams::lowest_point_count,
              "points averaged for the lowest-point representative")
      .def_rw("seed_height_margin_m", &GpfParams::seed_height_margin_m,
              "seeds lie under the representative plus this (m)")
      .def_rw("distance_threshold_m", &GpfParams::distance_threshold_m,
              "ground: within this of the plane (m)")
      .def_rw("iterations", &GpfParams::iterations, "plane fits per region (>= 1)")
      .def_rw("segments_along_x", &GpfParams::segments_along_x, "GPF's segments along x")
      .def_rw("regionwise", &GpfParams::regionwise, "True: R-GPF, GPF per area of layout")
      .def_rw("layout", &GpfParams::layout, "R-GPF's areas")
      .def_rw("num_threads", &GpfParams::num_threads, "OpenMP threads (0: every core)");

  nb::class_<ScanDiagnosis>(m, "ScanDiagnosis", "What a segmentation found about its scan")
      .def_ro("fitted_areas", &ScanDiagnosis::fitted_areas)
      .def_ro("borrowed_areas", &ScanDiagnosis::borrowed_areas)
      .def_ro("rejected_areas", &ScanDiagnosis::rejected_areas)
      .def_ro("empty_areas", &ScanDiagnosis::empty_areas)
      .def_ro("estimate_found", &ScanDiagnosis::estimate_found,
              "the mount estimate found a ground plane")
      .def_ro("configured_height_m", &ScanDiagnosis::configured_height_m, "sensor_height_m (m)")
      .def_ro("estimated_height_m", &ScanDiagnosis::estimated_height_m,
              "the ground's height under the sensor, from the scan (m; NaN: none found)")
      .def_ro("used_height_m", &ScanDiagnosis::used_height_m, "the height used (m)")
      .def_ro("height_overridden", &ScanDiagnosis::height_overridden)
      .def_ro("estimated_tilt_deg", &ScanDiagnosis::estimated_tilt_deg,
              "ground normal vs the sensor's z axis (degrees; NaN: none found)")
      .def_prop_ro(
          "estimated_up",
          [](const ScanDiagnosis& d) {
            return std::vector<float>{d.estimated_up.x(), d.estimated_up.y(), d.estimated_up.z()};
          },
          "the ground's unit normal in the sensor frame")
      .def_ro("levelled", &ScanDiagnosis::levelled)
      .def_ro("upside_down", &ScanDiagnosis::upside_down)
      .def_ro("beam_spacing_deg", &ScanDiagnosis::beam_spacing_deg, "beam spacing used (degrees)")
      .def_ro("finite_count", &ScanDiagnosis::finite_count)
      .def_ro("ground_count", &ScanDiagnosis::ground_count)
      .def_ro("ground_fraction", &ScanDiagnosis::ground_fraction)
      .def_ro("warnings", &ScanDiagnosis::warnings, "bit set of warnings (see warning_names)")
      .def_prop_ro("warning_names",
                   [](const ScanDiagnosis& d) {
                     std::vector<std::string> names;
                     const char* kNames[] = {"no_ground", "height_far_from_configured",
                                             "most_areas_borrowed", "tilt_beyond_screening",
                                             "no_ground_plane_found"};
                     for (std::size_t k = 0; k < kScanWarningKinds; ++k)
                       if (d.warnings & (1u << k)) names.emplace_back(kNames[k]);
                     return names;
                   })
      .def("ok", &ScanDiagnosis::ok, "no warning");

  nb::class_<SegmentationResult::StepTimes>(m, "StepTimes", "Wall time of each step (ms)")
      .def_ro("mount_ms", &SegmentationResult::StepTimes::mount_ms)
      .def_ro("sample_ms", &SegmentationResult::StepTimes::sample_ms)
      .def_ro("areas_ms", &SegmentationResult::StepTimes::areas_ms)
      .def_ro("sort_ms", &SegmentationResult::StepTimes::sort_ms)
      .def_ro("beam_ms", &SegmentationResult::StepTimes::beam_ms)
      .def_ro("prior_ms", &SegmentationResult::StepTimes::prior_ms)
      .def_ro("fits_ms", &SegmentationResult::StepTimes::fits_ms)
      .def_prop_ro("total_ms", [](const SegmentationResult::StepTimes& t) {
        return t.mount_ms + t.sample_ms + t.areas_ms + t.sort_ms + t.beam_ms + t.prior_ms +
               t.fits_ms;
      });

  nb::class_<PyScan> scan(m, "_Scan", "One scan's planes, diagnosis and step times");
  scan.def_ro("diagnosis", &PyScan::diagnosis)
      .def_ro("step_ms", &PyScan::step_ms)
      .def_ro("beam_spacing_deg", &PyScan::beam_spacing_deg)
      .def_ro("core_ms", &PyScan::core_ms);
  plane_column<float>(scan, "normals", 3, [](const Plane& q, float* v) {
    v[0] = q.normal.x(), v[1] = q.normal.y(), v[2] = q.normal.z();
  });
  plane_column<float>(scan, "offsets", 1, [](const Plane& q, float* v) { *v = q.d; });
  plane_column<float>(scan, "centroids", 3, [](const Plane& q, float* v) {
    v[0] = q.centroid.x(), v[1] = q.centroid.y(), v[2] = q.centroid.z();
  });
  plane_column<std::uint8_t>(scan, "status", 1, [](const Plane& q, std::uint8_t* v) {
    *v = static_cast<std::uint8_t>(q.status);
  });
  plane_column<std::uint32_t>(scan, "fit_point_counts", 1,
                              [](const Plane& q, std::uint32_t* v) { *v = q.fit_point_count; });
  plane_column<std::uint32_t>(scan, "area_point_counts", 1,
                              [](const Plane& q, std::uint32_t* v) { *v = q.area_point_count; });

  bind_method<PySegmenter>(m, "_GroundSegmenter");
  bind_method<PyGpfSegmenter>(m, "_GpfSegmenter");
  bind_method<PyRansacSegmenter>(m, "_RansacSegmenter");
  m.def(
      "_address_of",
      [](const PointArray& points) { return reinterpret_cast<std::uintptr_t>(points.data()); },
      "points"_a, "Where the core would read `points` (for the zero-copy test)");
  m.def(
      "sensor_presets",
      []() {
        std::vector<nb::dict> out;
        for (const SensorPreset& p : plane_ground::sensor_presets()) {
          nb::dict d;
          d["name"] = p.name, d["sensor"] = p.sensor;
          d["non_repetitive"] = p.kind == ScanKind::kNonRepetitive, d["beams"] = p.beams;
          d["elevation_min_deg"] = p.elevation_min_deg,
          d["elevation_max_deg"] = p.elevation_max_deg;
          d["horizontal_fov_deg"] = p.horizontal_fov_deg, d["max_range_m"] = p.max_range_m;
          d["mount"] = p.mount, d["source"] = p.source;
          out.push_back(d);
        }
        return out;
      },
      "Every sensor preset: name (for PlaneFitParams.for_sensor), sensor, beams (0 and "
      "non_repetitive for Livox patterns), vertical field (degrees), horizontal field (degrees), "
      "range (m), mount and the source of the figures");
  m.def("_segment_many", &segment_many, "params"_a, "scans"_a, "threads"_a);
  m.def("_score", &score, "points"_a, "predicted"_a, "labels"_a, "preset"_a, "rule"_a,
        "sensor_height_m"_a);
  m.def(
      "_default_sensor_height",
      [](const std::string& preset) {
        return eval::default_sensor_height(eval::parse_label_preset(preset));
      },
      "preset"_a, "A dataset preset's sensor height (m)");
  m.def(
      "read_kitti_bin",
      [](const std::string& path) {
        const io::KittiScan scan = io::read_kitti_bin(path);
        return numpy_copy(scan.xyzi.data(), scan.xyzi.size(), {scan.size(), 4});
      },
      "path"_a, "A KITTI .bin scan: float32 x, y, z (m), intensity per row (N x 4)");
  m.def(
      "_read_pcd",
      [](const std::string& path) {
        io::pcd::Viewpoint viewpoint;
        const io::pcd::Cloud cloud = io::pcd::read_pcd_file(path, viewpoint);
        nb::list fields;
        for (const io::pcd::Field& f : cloud.fields)
          fields.append(nb::make_tuple(f.name, f.offset, f.datatype, f.count));
        nb::dict out;
        out["data"] = numpy_copy(cloud.data.data(), cloud.data.size(), {cloud.data.size()});
        out["fields"] = fields;
        out["width"] = cloud.width, out["height"] = cloud.height;
        out["point_step"] = cloud.point_step, out["is_dense"] = cloud.is_dense;
        const Eigen::Quaternionf& q = viewpoint.orientation;
        out["origin"] =
            nb::make_tuple(viewpoint.origin.x(), viewpoint.origin.y(), viewpoint.origin.z());
        out["orientation"] = nb::make_tuple(q.w(), q.x(), q.y(), q.z());
        return out;
      },
      "path"_a);
  m.def(
      "read_labels",
      [](const std::string& path, const std::string& format) {
        if (format != "uint32" && format != "uint8")
          throw std::invalid_argument("read_labels: format must be 'uint32' or 'uint8', not '" +
                                      format + "'");
        const std::vector<std::uint32_t> labels = io::read_labels(
            path, format == "uint8" ? io::LabelFormat::kUint8 : io::LabelFormat::kUint32);
        return numpy_copy(labels.data(), labels.size(), {labels.size()});
      },
      "path"_a, "format"_a = "uint32",
      "A label file's semantic class per point (uint32 with instance bits stripped, or uint8)");
}
