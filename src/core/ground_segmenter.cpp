// segment_ground(): the method's steps in order (segment_in_working_frame()), each in its own file
// of src/core (docs/ARCHITECTURE.md, "The five steps"):
// - the mount, the sensor and working frames: mount.cpp, working_frame.cpp;
// - step 1, polar pass and area lookup: polar_pass.cpp; the sort into areas: area_sort.cpp;
// - the beam spacing the column check needs: beam_spacing.cpp;
// - steps 2-4, the per-area fit with its screening, and the ground prior: area_fit.cpp;
// - step 5, classification with the column check: classify.cpp; slope following:
//   slope_following.cpp;
// - the SIMD kernels they call, beside their portable copies: kernels/.
#include <plane_ground/ground_segmenter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include <omp.h>

#include "area_context.h"
#include "area_fit.h"
#include "area_sort.h"
#include "beam_spacing.h"
#include "buffers_impl.h"
#include "classify.h"
#include "core_support.h"
#include "mount.h"
#include "parallel.h"
#include "polar_pass.h"
#include "slope_following.h"
#include "surface_feet.h"
#include "working_frame.h"
#include "workspace.h"

namespace plane_ground {

namespace {

using detail::AreaContext;
using detail::AreaScratch;
using detail::CellBox;
using detail::ColumnGrid;
using detail::EntryMap;
using detail::kDegToRad;
using detail::SensorFrame;
using detail::SlopeFront;
using detail::WorkspaceData;

// steady_clock for the step times: a few tens of nanoseconds per reading, seven per call.
using Clock = std::chrono::steady_clock;
double since(Clock::time_point& start) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - start).count();
  start = now;
  return ms;
}

void ensure_grid(const PlaneFitParams& params, WorkspaceData& ws) {
  // Compared with the wanted layout without building it: copying the zones would allocate on every
  // call, and the steady state allocates nothing (docs/ARCHITECTURE.md).
  const bool divided = params.enable_area_division;
  const Zone single{params.layout.max_range_m(), 1, 1};  // effective_layout() without division
  const std::size_t zone_count = divided ? params.layout.zones.size() : 1;
  bool same = ws.grid_valid && ws.grid_layout.min_range_m == params.layout.min_range_m &&
              ws.grid_layout.zones.size() == zone_count;
  for (std::size_t z = 0; same && z < zone_count; ++z) {
    const Zone &a = ws.grid_layout.zones[z], &b = divided ? params.layout.zones[z] : single;
    same = a.outer_radius_m == b.outer_radius_m && a.rings == b.rings && a.sectors == b.sectors;
  }
  if (same) return;
  const AreaLayout layout = params.effective_layout();
  ws.grid = AreaGrid(layout);
  ws.grid_layout = layout;
  ws.grid_valid = true;
  // Each area's neighbour in the nearer ring: the area holding its centre azimuth.
  const AreaGrid& grid = ws.grid;
  ws.nearer_neighbour.assign(grid.area_count(), AreaGrid::kNoArea);
  for (std::uint32_t area = grid.rings().front().sectors; area < grid.area_count(); ++area)
    ws.nearer_neighbour[area] = grid.area_at(grid.ring_of_area(area) - 1, grid.area_azimuth(area));
}

// Whether `threads` equal wedges of azimuth can be fitted independently: every ring's sectors
// split evenly into the wedges, and every area's nearer neighbour lies in its own wedge (true for
// the default layout and 2 threads: every zone has an even number of sectors).
bool wedges_are_independent(const AreaGrid& grid, const std::vector<std::uint32_t>& neighbour,
                            int threads) {
  const auto t = static_cast<std::uint32_t>(threads);
  for (const Ring& ring : grid.rings())
    if (ring.sectors % t != 0) return false;
  auto wedge = [&](std::uint32_t area) {
    const Ring& ring = grid.rings()[grid.ring_of_area(area)];
    return (area - ring.first_area) / (ring.sectors / t);
  };
  for (std::uint32_t area = grid.rings().front().sectors; area < grid.area_count(); ++area)
    if (wedge(area) != wedge(neighbour[area])) return false;
  return true;
}

// Steps 2-5 for the areas of one scan, one area at a time (run()), from the sensor outwards: each
// area is screened against the plane of its nearer neighbour, fitted, and its points labelled,
// then its slope fronts are handed on to the next ring.
struct AreaPass {
  const PlaneFitParams& params;
  const AreaContext& ctx;
  const AreaGrid& grid;
  const ColumnGrid& columns;
  const Plane& prior;  // the first ring's neighbour: the scan's ground prior
  const PointView& points;
  const EntryMap& map;
  float gap_per_metre;  // the column check's gap per metre of range
  bool copy_points;     // the sort copied the points into area order (one thread)
  bool follow;          // slope following on
  WorkspaceData& ws;
  SegmentationResult& result;

  // Slope following's fronts: per ring, per azimuth bin of the column grid.
  SlopeFront* front(std::uint32_t ring) const {
    return ws.slope_fronts.data() + static_cast<std::size_t>(ring) * columns.azimuth_bins;
  }
  std::pair<std::uint32_t, std::uint32_t> owned_bins(std::uint32_t ring, std::uint32_t area) const {
    const Ring& r = grid.rings()[ring];
    return detail::owned_azimuth_bins(area - r.first_area, r.sectors, columns.azimuth_bins);
  }
  // An area that follows no slope hands the nearer ring's fronts on (none from the first ring).
  void pass_fronts_on(std::uint32_t ring, std::uint32_t area) const {
    const auto owned = owned_bins(ring, area);
    for (std::uint32_t bin = owned.first; bin < owned.second; ++bin)
      front(ring)[bin] = ring == 0 ? SlopeFront{} : front(ring - 1)[bin];
  }

  void run(std::uint32_t ring, std::uint32_t area, AreaScratch& scratch) const {
    const std::uint32_t begin = ws.groups.begin(area), end = ws.groups.end(area);
    // An empty area still passes its neighbour's plane on outwards (as kEmpty), so the chain of
    // ground already found is never cut by a gap in the scan.
    const Plane& neighbour = ring == 0 ? prior : result.planes[ws.nearer_neighbour[area]];
    if (begin == end) {
      result.planes[area] = detail::borrowed(neighbour, AreaStatus::kEmpty, 0);
      if (follow) pass_fronts_on(ring, area);
      return;
    }
    PointColumns points_of_area;
    if (copy_points) {
      points_of_area = ws.area_points.view(begin, end - begin);
    } else {
      scratch.area.resize(end - begin);
      detail::gather_area(points, map, ws.groups.entries.data(), begin, end, 1, scratch.area, 0);
      points_of_area = scratch.area.view(0, end - begin);
    }
    // Steps 2-4. On a sparse scan the fit leaves out the feet of walls and cars, found by their
    // columns (points_clear_of_feet()), or with sparse_surface_m by their distance to the
    // surfaces over them (surface_feet.h).
    const bool sparse = params.enable_column_check && ctx.column_window_bins > 0;
    const bool by_surfaces = sparse && params.sparse_surface_m > 0.f;
    const bool clear_feet = params.enable_fitting_point_screening && sparse;
    if (by_surfaces) detail::sort_for_surfaces(points_of_area, scratch);
    // The column feet need the area's box of cells, made here for the steps below too.
    const bool box_made = clear_feet && !by_surfaces;
    CellBox box;
    if (clear_feet) {
      std::uint32_t clear = 0;
      if (by_surfaces) {
        clear = detail::points_clear_of_surfaces(ctx, points_of_area, scratch, scratch.fit_points);
      } else {
        box = detail::area_cells(ws.area_column.data() + begin, end - begin, scratch);
        clear = detail::points_clear_of_feet(ctx, points_of_area, box, scratch, scratch.fit_points);
      }
      result.planes[area] =
          detail::fit_area(ctx, scratch.fit_points.view(0, clear), neighbour, scratch, true);
      result.planes[area].area_point_count = end - begin;
    } else {
      result.planes[area] = detail::fit_area(ctx, points_of_area, neighbour, scratch, true);
    }
    // Step 5.
    const std::uint32_t heights_above =
        detail::area_heights(ctx, result.planes[area], points_of_area, scratch);
    const bool check_columns = params.enable_column_check && heights_above > 0 && !by_surfaces;
    // Not in the first ring: its planes start from the scan's ground prior, and where vehicles
    // crowd the sensor they may lie on them (follow_slopes()).
    const bool follow_here = follow && ring > 0;
    if ((check_columns || follow_here) && !box_made)
      box = detail::area_cells(ws.area_column.data() + begin, end - begin, scratch);
    detail::label_area(ctx, points_of_area, box, check_columns, gap_per_metre, scratch);
    if (by_surfaces && heights_above > 0) detail::unfoot_by_surfaces(ctx, points_of_area, scratch);
    if (box_made && params.sparse_foot_reach_m > 0.f) detail::unfooted_labels(end - begin, scratch);
    if (follow && !follow_here) pass_fronts_on(ring, area);
    if (follow_here) {
      const std::uint32_t n = end - begin;
      if (by_surfaces) {
        if (scratch.plane_label.size() < n) scratch.plane_label.resize(n);
        std::copy_n(scratch.point_label.data(), n, scratch.plane_label.data());
      }
      detail::follow_slopes(ctx, points_of_area, box, columns, owned_bins(ring, area),
                            gap_per_metre, front(ring - 1), front(ring), scratch);
      if (by_surfaces)
        detail::unfollow_under_surfaces(ctx, points_of_area, scratch.plane_label.data(), scratch);
    }
    detail::scatter_labels(ws.groups.entries.data() + begin, scratch.point_label.data(),
                           end - begin, result.ground.data());
  }
};

// Every area through `pass`, each after its nearer neighbour. With several threads: one wedge of
// azimuth per thread when the layout allows it (every area's neighbour in its own wedge; slope
// fronts, handed on along azimuth bins, never straddling two), each from the sensor outwards
// without waiting for the others; else ring by ring, a ring's sectors in parallel. Either way
// every area sees the same neighbour's plane and fronts: the same result on any number of threads.
void for_each_area_outwards(const AreaPass& pass, int threads) {
  const AreaGrid& grid = pass.grid;
  WorkspaceData& ws = pass.ws;
  const auto ring_count = static_cast<std::uint32_t>(grid.rings().size());
  if (threads > 1 && wedges_are_independent(grid, ws.nearer_neighbour, threads) &&
      (!pass.follow || pass.columns.azimuth_bins % static_cast<std::uint32_t>(threads) == 0)) {
    detail::parallel_for(threads, threads, [&](std::int64_t wedge) {
      AreaScratch& scratch = ws.scratch[omp_get_thread_num()];
      for (std::uint32_t r = 0; r < ring_count; ++r) {
        const Ring& ring = grid.rings()[r];
        const std::uint32_t per_wedge = ring.sectors / static_cast<std::uint32_t>(threads);
        const std::uint32_t first = ring.first_area + static_cast<std::uint32_t>(wedge) * per_wedge;
        for (std::uint32_t area = first; area < first + per_wedge; ++area)
          pass.run(r, area, scratch);
      }
    });
  } else {
    for (std::uint32_t r = 0; r < ring_count; ++r) {
      const Ring& ring = grid.rings()[r];
      detail::parallel_for_dynamic(ring.sectors, threads, [&](std::int64_t s) {
        pass.run(r, ring.first_area + static_cast<std::uint32_t>(s),
                 ws.scratch[threads > 1 ? omp_get_thread_num() : 0]);
      });
    }
  }
}

// The column check's window (AreaContext::column_window_bins). A wall's returns stack in the
// candidate's column only if the next beam up has a return over it. Where a beam's successive
// returns lie two columns apart or more (a sparse scan: a Livox Mid-360's 0.1 s frame, about 1.8
// degrees against 0.5; a scan thinned out), the column takes in one azimuth bin on either side per
// two columns of that spacing, so that its window is never more than a column narrower than the
// spacing. Denser scans keep their cell (the dev scans: 0.15 to 0.45 degrees), their returns in the
// cell or the next: a window of three wherever the spacing passed one column cost more than it
// found (the simulated HDL-32E's crowded street, 99.76 to 99.57).
std::uint32_t column_window_bins(const PlaneFitParams& params, float beam_spacing_deg,
                                 const WorkspaceData& ws) {
  if (!params.enable_column_check) return 0;
  const float spacing_deg = detail::azimuth_return_spacing_deg(
      ws.mount_points.view(0, ws.mount_sample_size), ws.mount_sample_stride, beam_spacing_deg);
  constexpr float kMostBins = 16.f;  // a few hundred points spread over the whole field
  const float bins = std::floor(std::min(spacing_deg / params.column_azimuth_deg / 2.f, kMostBins));
  return bins > 0.f ? static_cast<std::uint32_t>(bins) : 0u;
}

// Steps 1-5 on the cloud in the working frame (sensor at the origin, the ground roughly level
// ground_height_m below it). `beam_spacing()` gives the beam spacing once the polar pass is done
// (which fills the elevation histogram when `histogram_in_polar_pass`). `scan_up`: the mount
// estimate's ground normal in the working frame, when it is estimated and used (else nullptr).
template <typename BeamSpacing>
void segment_in_working_frame(const PointView& points, const EntryMap& map,
                              const PlaneFitParams& params, float ground_height_m,
                              bool histogram_in_polar_pass, BeamSpacing&& beam_spacing, int threads,
                              const Eigen::Vector3f* scan_up, WorkspaceData& ws,
                              SegmentationResult& result) {
  const AreaGrid& grid = ws.grid;
  SegmentationResult::StepTimes& step_ms = result.step_ms;
  Clock::time_point mark = Clock::now();
  // Step 1: each entry's area and column cell, then a counting sort by area.
  const ColumnGrid columns = ColumnGrid::make(params, grid.max_range_m());
  const bool counted =
      detail::assign_areas(points, map, grid, columns, histogram_in_polar_pass, threads, ws);
  step_ms.areas_ms = since(mark);
  const bool copy_points = threads <= 1;
  detail::sort_into_areas(points, map, grid.area_count(), counted, copy_points, threads, ws);
  step_ms.sort_ms = since(mark);
  result.non_finite_count = static_cast<std::uint32_t>(map.entry_count - ws.groups.entries.size());
  // The column check's gap (step 5) needs the beam spacing before the first area is labelled, and
  // the fits need the ground prior.
  result.beam_spacing_deg = beam_spacing();
  step_ms.beam_ms = since(mark);
  Eigen::Vector3f reference = Eigen::Vector3f::UnitZ();
  const AreaContext ctx{params,
                        reference,
                        grid.min_range_m(),
                        grid.max_range_m(),
                        ground_height_m,
                        std::tan(params.max_slope_deg * kDegToRad),
                        column_window_bins(params, result.beam_spacing_deg, ws)};
  const Plane prior = detail::estimate_ground_prior(ctx, grid, points, map, ws, threads, scan_up);
  step_ms.prior_ms = since(mark);
  if (params.estimate_reference_normal && prior.status == AreaStatus::kFitted)
    reference = prior.normal;
  result.reference_normal = reference;

  // Steps 2-5, area by area from the sensor outwards.
  result.planes.assign(grid.area_count(), Plane{});
  result.ground.assign(map.entry_count, 0);  // non-finite entries are in no area: never ground
  const bool follow = params.enable_slope_following;
  if (follow) ws.slope_fronts.resize(grid.rings().size() * columns.azimuth_bins);
  const float gap_per_metre = params.column_gap_beams * result.beam_spacing_deg * kDegToRad;
  const AreaPass pass{params, ctx,           grid,        columns, prior, points,
                      map,    gap_per_metre, copy_points, follow,  ws,    result};
  for_each_area_outwards(pass, threads);
  step_ms.fits_ms = since(mark);
}

// The diagnosis's counts and warnings, once the labels are known.
void diagnose(const PlaneFitParams& params, const SegmentationResult& result, ScanDiagnosis& d) {
  for (const Plane& plane : result.planes) {
    switch (plane.status) {
      case AreaStatus::kEmpty:
        ++d.empty_areas;
        break;
      case AreaStatus::kFitted:
        ++d.fitted_areas;
        break;
      case AreaStatus::kBorrowed:
        ++d.borrowed_areas;
        break;
      case AreaStatus::kRejectedNormal:
      case AreaStatus::kRejectedHeight:
        ++d.rejected_areas;
        break;
    }
  }
  const auto entries = static_cast<std::uint32_t>(result.ground.size());
  d.finite_count = entries - result.non_finite_count;
  d.ground_count =
      static_cast<std::uint32_t>(detail::count_nonzero(result.ground.data(), result.ground.size()));
  d.ground_fraction = d.finite_count > 0
                          ? static_cast<float>(d.ground_count) / static_cast<float>(d.finite_count)
                          : 0.f;
  d.beam_spacing_deg = result.beam_spacing_deg;
  // A handful of points is no scan to warn about.
  constexpr std::uint32_t kMinPoints = 100;
  auto raise = [&](ScanWarning w) { d.warnings |= static_cast<std::uint32_t>(w); };
  if (d.finite_count < kMinPoints) return;
  if (d.ground_count == 0) raise(ScanWarning::kNoGround);
  if (!d.estimate_found) raise(ScanWarning::kNoGroundPlaneFound);
  if (d.estimate_found &&
      std::fabs(d.estimated_height_m - d.configured_height_m) > params.mount_height_tolerance_m)
    raise(ScanWarning::kHeightFarFromConfigured);
  if (d.estimate_found && d.estimated_tilt_deg > params.max_normal_angle_deg)
    raise(ScanWarning::kTiltBeyondScreening);
  const std::uint32_t with_points = d.fitted_areas + d.borrowed_areas + d.rejected_areas;
  if (with_points >= 4 && 4 * d.fitted_areas < with_points) raise(ScanWarning::kMostAreasBorrowed);
}

}  // namespace

void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    Workspace& ws, SegmentationResult& result) {
  segment_ground(points, indices, params, params.sensor_pose, ws, result);
}

void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    const SensorPose& pose, Workspace& workspace, SegmentationResult& result) {
  params.validate();
  WorkspaceData& ws = workspace.data();
  const EntryMap map = detail::checked_entries("segment_ground", points, indices);
  if (map.entry_count > 0xFFFFFFF0u)
    throw std::invalid_argument("segment_ground: more than 4294967280 entries");
  ensure_grid(params, ws);
  const AreaGrid& grid = ws.grid;
  const int threads = detail::resolve_thread_count(params.num_threads);
  if (ws.scratch.size() < static_cast<std::size_t>(threads)) ws.scratch.resize(threads);
  Clock::time_point mark = Clock::now();

  // The mount: the sensor frame from the pose, then the ground's height and tilt from a sample of
  // the scan in it, against what the parameters say.
  const Eigen::Matrix3f pose_rotation = pose.rotation();
  const SensorFrame sensor{pose.is_identity(), pose_rotation.transpose(), pose.translation()};
  // The up axis the configuration implies, in the sensor frame: the cloud frame's z.
  const Eigen::Vector3f configured_up = sensor.to_sensor.col(2);
  const detail::MountEstimate estimate =
      detail::sample_and_estimate_mount(points, map, sensor, grid.min_range_m(), grid.max_range_m(),
                                        configured_up, params.sensor_height_m, threads, ws);
  ScanDiagnosis& d = result.diagnosis;
  d = ScanDiagnosis{};
  d.configured_height_m = params.sensor_height_m;
  d.estimate_found = estimate.found;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  d.estimated_height_m = estimate.found ? estimate.height_m : kNaN;
  d.estimated_up = estimate.found ? estimate.up : configured_up;
  d.estimated_tilt_deg =
      estimate.found ? std::acos(std::clamp(estimate.up.dot(configured_up), -1.f, 1.f)) / kDegToRad
                     : kNaN;
  d.upside_down = estimate.found && estimate.up.dot(configured_up) < 0.f;
  const bool estimating = params.mount_estimation == MountEstimation::kEstimate && estimate.found;
  d.height_overridden = estimating && std::fabs(estimate.height_m - params.sensor_height_m) >
                                          params.mount_height_tolerance_m;
  d.used_height_m = d.height_overridden ? estimate.height_m : params.sensor_height_m;
  d.levelled = estimating && d.estimated_tilt_deg > params.mount_level_tilt_deg;

  // The working frame: the sensor at the origin, the cloud's axes, or (levelled) the axes turned by
  // the least rotation that takes the ground's normal to +z.
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  if (d.levelled) {
    const Eigen::Vector3f up_in_cloud = pose_rotation * estimate.up;
    rotation = Eigen::Quaternionf::FromTwoVectors(up_in_cloud, Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  }
  const Eigen::Vector3f shift = -(rotation * pose.translation());
  result.working_rotation = rotation;
  result.working_translation = shift;
  const bool transformed = d.levelled || !shift.isZero(0.f);
  const std::size_t non_finite_in_cloud =
      transformed
          ? detail::transform_entries(points, map, rotation, shift, threads, ws.frame_points)
          : 0;
  result.step_ms.mount_ms = since(mark);

  // The beam spacing, from the elevations about the sensor. In the sensor frame the polar pass
  // fills their histogram; otherwise the sample is taken here. Where the scan contradicts the
  // configuration, the elevations are also taken as the other reading of it would have them: a
  // height overridden may be a frame whose origin is not the sensor (a base_link cloud: the sensor
  // sits the prior's height above the ground found), a tilt may be a cloud turned away from the
  // sensor's axes (then the levelled axes are the sensor's). The clearest beam structure wins.
  const bool estimate_beam = !(params.beam_spacing_deg > 0.f);
  const bool histogram_in_polar_pass = estimate_beam && sensor.identity && !transformed;
  const bool compare_readings = d.height_overridden || d.levelled;
  if (estimate_beam && (!histogram_in_polar_pass || compare_readings))
    detail::sample_elevations(points, map, sensor, !histogram_in_polar_pass, ws);
  result.step_ms.sample_ms = since(mark);
  auto beam_spacing = [&]() -> float {
    if (!estimate_beam) return params.beam_spacing_deg;
    if (!compare_readings) return detail::estimate_beam_spacing(ws.elevation_histogram.data());
    // An origin on the ground is no sensor's (a base_link frame), and seen from it the ground's
    // returns all pile up near 0 degrees, which no beam structure is.
    constexpr float kLowestSensor = 0.3f;  // m
    const bool origin_may_be_sensor =
        !(d.height_overridden && std::fabs(estimate.height_m) < kLowestSensor);
    // Candidate 0 is the sensor frame as configured; the others, (axes, origin, whether to
    // search the axes near them), in a fixed order.
    constexpr std::size_t kMaxCandidates = 4;
    Eigen::Matrix3f rotations[kMaxCandidates];
    Eigen::Vector3f origins[kMaxCandidates];
    bool refine_axes[kMaxCandidates];
    std::size_t candidates = 0;
    auto add = [&](const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin, bool refine) {
      rotations[candidates] = axes, origins[candidates] = origin;
      refine_axes[candidates++] = refine;
    };
    const Eigen::Matrix3f sensor_axes = Eigen::Matrix3f::Identity();
    // A sample point q (sensor frame) in the levelled axes: p_working - shift = rotation R q.
    const Eigen::Matrix3f levelled_axes = rotation * pose_rotation;
    const Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    const Eigen::Vector3f prior_sensor = (params.sensor_height_m - estimate.height_m) * estimate.up;
    add(sensor_axes, origin, false);
    if (d.height_overridden) add(sensor_axes, prior_sensor, false);
    if (d.levelled && origin_may_be_sensor) add(levelled_axes, origin, true);
    if (d.levelled && d.height_overridden) add(levelled_axes, prior_sensor, true);
    return detail::clearest_beam_spacing(rotations, origins, refine_axes, candidates,
                                         origin_may_be_sensor, ws);
  };

  // The scan's ground normal in the working frame, for a first ring too crowded to fit its own
  // (estimate_ground_prior()); only where the estimate is used.
  const Eigen::Vector3f scan_up = rotation * (pose_rotation * estimate.up);
  const Eigen::Vector3f* scan_up_used = estimating ? &scan_up : nullptr;
  if (transformed) {
    const PointView working = PointView::packed(ws.frame_points.data(), map.entry_count);
    segment_in_working_frame(working, EntryMap{IndexSpan{}, map.entry_count}, params,
                             d.used_height_m, histogram_in_polar_pass, beam_spacing, threads,
                             scan_up_used, ws, result);
    // The entries in no area there include any finite point that overflowed in the turn.
    result.non_finite_count = static_cast<std::uint32_t>(non_finite_in_cloud);
  } else {
    segment_in_working_frame(points, map, params, d.used_height_m, histogram_in_polar_pass,
                             beam_spacing, threads, scan_up_used, ws, result);
  }
  diagnose(params, result, d);
}

template class detail::Buffers<WorkspaceData>;

const AreaGrid& Workspace::grid() const {
  static const AreaGrid kNone;
  return buffers_.get() ? buffers_.get()->grid : kNone;
}

SegmentationResult segment_ground(const PointView& points, const PlaneFitParams& params) {
  return segment_ground(points, IndexSpan{}, params);
}

GroundSegmenter::GroundSegmenter(const PlaneFitParams& params) {
  setParams(params);
}

void GroundSegmenter::setParams(const PlaneFitParams& params) {
  params.validate();
  params_ = params;
}

const SegmentationResult& GroundSegmenter::segment(const PointView& points, IndexSpan indices) {
  segment_ground(points, indices, params_, workspace_, result_);
  return result_;
}

const SegmentationResult& GroundSegmenter::segment(const PointView& points, IndexSpan indices,
                                                   const SensorPose& pose) {
  segment_ground(points, indices, params_, pose, workspace_, result_);
  return result_;
}

SegmentationResult segment_ground(const PointView& points, IndexSpan indices,
                                  const PlaneFitParams& params) {
  Workspace workspace;
  SegmentationResult result;
  segment_ground(points, indices, params, workspace, result);
  return result;
}

}  // namespace plane_ground