#include <plane_ground/ground_segmenter.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "core_support.h"
#include "fast_math.h"
#include "parallel.h"

namespace plane_ground {

namespace {

constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);

using detail::EntryMap;

// Everything one area's fit needs to know, read-only.
struct AreaContext {
  const PointView& points;
  const EntryMap& map;
  const PlaneFitParams& params;
  const Eigen::Vector3f& reference_normal;
  float min_range_m;
  float max_range_m;
};

bool in_fitting_range(const float* p, const AreaContext& ctx) {
  const float r2 = p[0] * p[0] + p[1] * p[1];
  return r2 >= ctx.min_range_m * ctx.min_range_m && r2 < ctx.max_range_m * ctx.max_range_m;
}

// Column of a point for the vertical-structure check (step 5): a thin polar cell (azimuth x range),
// so that the points of one vertical surface seen by successive beams share it.
struct ColumnGrid {
  std::uint32_t azimuth_bins, radial_bins;
  float radial_m;
  static ColumnGrid make(const PlaneFitParams& prm, float max_range_m) {
    const auto azimuth_bins = static_cast<std::uint32_t>(std::ceil(360.f / prm.column_azimuth_deg));
    const auto radial_bins =
        static_cast<std::uint32_t>(std::ceil(max_range_m / prm.column_radial_m)) + 1;
    return {azimuth_bins, radial_bins, prm.column_radial_m};
  }
  std::size_t size() const { return static_cast<std::size_t>(azimuth_bins) * radial_bins; }
  std::uint32_t cell(float range, float azimuth_turns) const {
    // Clamped as a float: a range beyond ~8.6e8 m (or infinite, when hypot overflows) would make
    // the cast to uint32 undefined.
    const auto radial =
        static_cast<std::uint32_t>(std::min(range / radial_m, static_cast<float>(radial_bins - 1)));
    const auto azimuth =
        std::min(static_cast<std::uint32_t>(azimuth_turns * static_cast<float>(azimuth_bins)),
                 azimuth_bins - 1);
    return azimuth * radial_bins + radial;
  }
};

// Step 1: each entry's area id (kNoArea for non-finite coordinates: never ground), its range and
// its column, from one polar conversion per point.
void assign_areas(const PointView& points, const EntryMap& map, const AreaGrid& grid,
                  const ColumnGrid& columns, int threads, Workspace& ws) {
  ws.area_ids.resize(map.entry_count);
  ws.ranges.resize(map.entry_count);
  ws.column_of.resize(map.entry_count);
  detail::parallel_for(static_cast<std::int64_t>(map.entry_count), threads, [&](std::int64_t e) {
    const float* p = points.xyz(map.point(static_cast<std::size_t>(e)));
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    std::uint32_t area = AreaGrid::kNoArea, column = 0;
    float range = 0.f;
    if (finite) {
      range = std::sqrt(p[0] * p[0] + p[1] * p[1]);
      const float turns = detail::azimuth_turns(p[0], p[1]);
      area = grid.area_of_polar(range, turns);
      column = columns.cell(range, turns);
    }
    ws.area_ids[e] = area;
    ws.ranges[e] = range;
    ws.column_of[e] = column;
  });
}

// The plane an area inherits when it cannot (or may not) use its own fit.
Plane borrowed(const Plane& prior, AreaStatus status, std::uint32_t area_points) {
  Plane plane = prior;
  plane.status = status;
  plane.area_point_count = area_points;
  plane.fit_point_count = 0;
  return plane;
}

// Mean height (above the prior) of the `count` lowest values: the area's lowest-point
// representative.
float lowest_point_height(float* heights, std::size_t size, std::uint32_t count) {
  const std::size_t n = std::min<std::size_t>(count, size);
  std::nth_element(heights, heights + (n - 1), heights + size);
  float sum = 0.f;
  for (std::size_t i = 0; i < n; ++i) sum += heights[i];
  return sum / static_cast<float>(n);
}

// Steps 2-4 for one area: screen the fitting points, fit iteratively, screen the normal and the
// step. `prior` is the ground already found: the nearer neighbour's plane (or the scan's ground
// prior for the first ring). Pure: returns the area's plane, touches only `scratch`.
Plane fit_area(const AreaContext& ctx, const std::uint32_t* entries, std::uint32_t entry_count,
               const Plane& prior, AreaScratch& scratch) {
  const PlaneFitParams& prm = ctx.params;
  const bool screen = prm.enable_fitting_point_screening;
  const float prediction_margin =
      screen ? prm.prediction_margin_m : std::numeric_limits<float>::infinity();

  // Candidates: points inside the fitting range and, when screening, neither deep below the
  // predicted ground (reflections, DESIGN.md step 2) nor far above it (cue 2: the ground already
  // found, so a car roof cannot seed the plane). Gathered once, contiguously, with their height
  // above the prior, so the iterations below stream through them.
  // Height above the prior = signed distance / n.z (n.z > 0: the prior passed normal screening).
  const float nx = prior.normal.x(), ny = prior.normal.y(), nz = prior.normal.z(), nd = prior.d;
  const float inverse_nz = 1.f / std::max(nz, 1e-3f);
  const float min_r2 = ctx.min_range_m * ctx.min_range_m,
              max_r2 = ctx.max_range_m * ctx.max_range_m;
  const float lowest_height =
      screen ? -prm.reflection_depth_m : -std::numeric_limits<float>::infinity();
  scratch.reserve_points(entry_count);
  std::size_t kept = 0;
  for (std::uint32_t k = 0; k < entry_count; ++k) {
    const float* p = ctx.points.xyz(ctx.map.point(entries[k]));
    const float x = p[0], y = p[1], z = p[2];
    const float r2 = x * x + y * y;
    const float height = (nx * x + ny * y + nz * z + nd) * inverse_nz;
    // Written unconditionally, kept or not: a branch-free compaction.
    scratch.x[kept] = x, scratch.y[kept] = y, scratch.z[kept] = z, scratch.height[kept] = height;
    kept +=
        (r2 >= min_r2) & (r2 < max_r2) & (height >= lowest_height) & (height <= prediction_margin);
  }
  scratch.count = kept;
  if (kept < prm.min_fit_points) return borrowed(prior, AreaStatus::kBorrowed, entry_count);
  const PointColumns candidates{scratch.x.data(), scratch.y.data(), scratch.z.data(), kept};

  // Cue 1: the average height of the lowest points.
  float seed_ceiling = std::numeric_limits<float>::infinity();
  if (screen) {
    std::copy_n(scratch.height.begin(), kept, scratch.lowest.begin());
    seed_ceiling = lowest_point_height(scratch.lowest.data(), kept, prm.lowest_point_count) +
                   prm.seed_height_margin_m;
  }

  // Points on one scan line (a far ring, a narrow strip) fix a plane's tilt only along the line:
  // across it the fit is free to tip. Such a fit keeps the prior's normal and takes only its
  // height from the points. A strip up a wall is thin too, but its fit stands steep: that one is
  // left to the normal screening.
  const float min_spread2 = prm.min_fit_spread_m * prm.min_fit_spread_m;
  const float steepest_line_fit = prm.max_normal_angle_deg * kDegToRad;
  auto fit = [&](const CovarianceAccumulator& points) {
    Plane plane = fit_plane(points);
    if (plane.fit_point_count >= 3 && plane.eigenvalues[1] < min_spread2 &&
        normal_angle(plane, prior.normal) < steepest_line_fit) {
      plane.normal = prior.normal;
      plane.d = -plane.normal.dot(plane.centroid);
    }
    return plane;
  };
  auto fit_from_seeds = [&](float ceiling) {
    Plane plane = fit(accumulate_below(candidates, scratch.height.data(), ceiling));
    // Step 3: refit to the points within the distance threshold of the current plane (Fig. 11).
    for (std::uint32_t it = 1;
         it < prm.fit_iterations && plane.fit_point_count >= prm.min_fit_points; ++it) {
      const CovarianceAccumulator inliers =
          accumulate_near_plane(candidates, plane, prm.distance_threshold_m);
      if (inliers.count() < prm.min_fit_points) break;
      // As many inliers with the same mean as the plane was fitted to: the same set again, in
      // all likelihood, so the fit has converged and refitting would repeat it.
      if (inliers.count() == plane.fit_point_count &&
          inliers.mean().cast<float>() == plane.centroid)
        break;
      plane = fit(inliers);
    }
    return plane;
  };

  Plane plane = fit_from_seeds(seed_ceiling);
  if (plane.fit_point_count < prm.min_fit_points)
    return borrowed(prior, AreaStatus::kBorrowed, entry_count);

  if (prm.enable_normal_screening) {
    const float max_angle = prm.max_normal_angle_deg * kDegToRad;
    if (normal_angle(plane, ctx.reference_normal) > max_angle && screen) {
      // Step 4, tightened screening: a tilted fit usually means wall or object points got in; refit
      // on the lowest points only before giving up on the area.
      plane = fit_from_seeds(seed_ceiling - 0.5f * prm.seed_height_margin_m);
    }
    if (plane.fit_point_count < prm.min_fit_points ||
        normal_angle(plane, ctx.reference_normal) > max_angle)
      return borrowed(prior, AreaStatus::kRejectedNormal, entry_count);
    // A plane much higher or lower than the neighbour predicts here is other ground (a roof, a
    // platform) or a bad fit, not the continuation of the ground already found.
    // Lower ground (an embankment, a ditch) cannot be a roof or a platform: only the reflection
    // depth bounds a step down.
    const float step = plane.centroid.z() - prior.height_at(plane.centroid.x(), plane.centroid.y());
    if (step > prm.max_height_step_m || step < -prm.reflection_depth_m)
      return borrowed(prior, AreaStatus::kRejectedHeight, entry_count);
  }
  plane.status = AreaStatus::kFitted;
  plane.area_point_count = entry_count;
  return plane;
}

// The scan's ground prior for the first ring: a plane fitted to the lowest points all around the
// sensor in the first ring, so that a tilted mount or a sensor height a little off still starts the
// ring-to-ring chain on the real ground. Falls back to z = -sensor_height.
Plane estimate_ground_prior(const AreaContext& ctx, const AreaGrid& grid, const AreaGroups& groups,
                            AreaScratch& scratch, std::vector<std::uint32_t>& sample) {
  const PlaneFitParams& prm = ctx.params;
  const Plane horizontal = horizontal_plane(prm.sensor_height_m);
  if (!prm.enable_fitting_point_screening) return horizontal;
  // Every kStride-th point of an area is plenty for one plane across the whole first ring, and the
  // first ring holds a third of a scan's points.
  constexpr std::uint32_t kStride = 4;
  const Ring& ring = grid.rings().front();
  CovarianceAccumulator acc;
  for (std::uint32_t a = ring.first_area; a < ring.first_area + ring.sectors; ++a) {
    sample.clear();
    for (std::uint32_t k = groups.begin(a); k < groups.end(a); k += kStride)
      sample.push_back(groups.entries[k]);
    const Plane local = fit_area(ctx, sample.data(), static_cast<std::uint32_t>(sample.size()),
                                 horizontal, scratch);
    if (local.status != AreaStatus::kFitted) continue;
    for (const std::uint32_t entry : sample) {
      const float* p = ctx.points.xyz(ctx.map.point(entry));
      if (in_fitting_range(p, ctx) &&
          std::fabs(local.signed_distance(p[0], p[1], p[2])) < prm.distance_threshold_m)
        acc.add(p[0], p[1], p[2]);
    }
  }
  Plane prior = fit_plane(acc);
  if (prior.fit_point_count < prm.min_fit_points ||
      normal_angle(prior, Eigen::Vector3f::UnitZ()) > prm.max_normal_angle_deg * kDegToRad ||
      std::fabs(prior.height_at(0.f, 0.f) + prm.sensor_height_m) > prm.prediction_margin_m)
    return horizontal;
  prior.status = AreaStatus::kFitted;
  return prior;
}

// The sensor's vertical beam spacing (degrees), read off the scan: the elevation angles of the
// returns pile up at the beams' elevations, so the histogram's peaks are the beams and their median
// spacing is the beam spacing. A few thousand returns beyond 5 m suffice (nearer ones are skewed by
// the lasers' offsets from the sensor origin). 0 when the scan shows no beam structure (fewer than
// half of the neighbouring peaks separated by a valley under half their height).
float estimate_beam_spacing(const PointView& points, const EntryMap& map,
                            std::vector<float>& histogram) {
  constexpr float kBinDeg = 0.1f, kLowestDeg = -45.f;
  constexpr int kBins = 900;  // -45 .. +45 degrees
  constexpr std::size_t kSamples = 16384;
  histogram.assign(kBins, 0.f);
  // An odd stride: scans are often stored firing by firing, beams interleaved in groups of a power
  // of two, and an even stride would see only every other beam (and double the spacing).
  const std::size_t stride = std::max<std::size_t>(1, map.entry_count / kSamples) | 1u;
  for (std::size_t e = 0; e < map.entry_count; e += stride) {
    const float* p = points.xyz(map.point(e));
    const float r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    if (!(r > 5.f) || !std::isfinite(p[2])) continue;
    const float elevation_deg = detail::atan_fast(p[2] / r) * (1.f / kDegToRad);
    const int bin = static_cast<int>((elevation_deg - kLowestDeg) / kBinDeg);
    if (bin >= 0 && bin < kBins) histogram[bin] += 1.f;
  }
  // Smooth with [1 2 1] so that a beam whose returns straddle two bins makes one peak.
  float previous = 0.f, occupied_sum = 0.f;
  int occupied = 0;
  for (int i = 0; i < kBins; ++i) {
    const float here = histogram[i], next = i + 1 < kBins ? histogram[i + 1] : 0.f;
    histogram[i] = previous + 2.f * here + next;
    previous = here;
    if (histogram[i] > 0.f) occupied_sum += histogram[i], ++occupied;
  }
  if (occupied == 0) return 0.f;
  const float floor = 0.5f * occupied_sum / static_cast<float>(occupied);
  constexpr int kHalfWindow = 2;
  float spacing[kBins];
  int peaks = 0, last_peak = -1, separated = 0;
  for (int i = kHalfWindow; i < kBins - kHalfWindow; ++i) {
    const float h = histogram[i];
    if (h < floor || !(h > histogram[i - 1])) continue;
    bool is_max = true;
    for (int k = -kHalfWindow; k <= kHalfWindow && is_max; ++k) is_max = histogram[i + k] <= h;
    if (!is_max) continue;
    if (last_peak >= 0) {
      spacing[peaks++] = static_cast<float>(i - last_peak) * kBinDeg;
      // Beams leave a valley between them; the ripples of a cloud without beams do not.
      float valley = h;
      for (int k = last_peak + 1; k < i; ++k) valley = std::min(valley, histogram[k]);
      separated += valley < 0.9f * std::min(h, histogram[last_peak]);
    }
    last_peak = i;
  }
  if (peaks < 3 || 2 * separated < peaks) return 0.f;
  std::nth_element(spacing, spacing + peaks / 2, spacing + peaks);
  return spacing[peaks / 2];
}

// Step 5: a point is ground when it lies within the distance threshold above its area's plane, not
// deeper below it than max_depth_below_m, and (column check) not at the foot of a vertical
// structure: a wall's or a tyre's lowest returns lie within the threshold of the ground too, but in
// their column the next return above the threshold follows closely.
void classify(const PointView& points, const EntryMap& map,
              const std::vector<std::uint32_t>& area_ids, const std::vector<Plane>& planes,
              const AreaContext& ctx, float beam_spacing_deg, int threads, Workspace& ws,
              std::vector<std::uint8_t>& ground) {
  const float gap_per_metre = ctx.params.column_gap_beams * beam_spacing_deg * kDegToRad;
  const PlaneFitParams& prm = ctx.params;
  ground.resize(map.entry_count);
  ws.heights.resize(map.entry_count);
  const auto count = static_cast<std::int64_t>(map.entry_count);
  constexpr float kNoHeight = std::numeric_limits<float>::quiet_NaN();
  detail::parallel_for(count, threads, [&](std::int64_t e) {
    const std::uint32_t area = area_ids[e];
    float height = kNoHeight;
    if (area != AreaGrid::kNoArea && planes[area].usable()) {
      const float* p = points.xyz(map.point(static_cast<std::size_t>(e)));
      if (prm.classify_out_of_range || in_fitting_range(p, ctx))
        height = planes[area].signed_distance(p[0], p[1], p[2]);
    }
    ws.heights[e] = height;
  });

  const bool columns = prm.enable_column_check;
  if (columns) {
    // Cells are reset lazily by a generation stamp, not by clearing the whole grid every scan.
    if (ws.column_stamp.size() != ws.column_floor.size() || ++ws.column_generation == 0) {
      ws.column_stamp.assign(ws.column_floor.size(), 0);
      ws.column_generation = 1;
    }
    const std::uint32_t generation = ws.column_generation;
    // Serial on purpose: a scatter of minima, memory-bound, and the result is order-free anyway.
    for (std::int64_t e = 0; e < count; ++e) {
      const float height = ws.heights[e];
      if (!(height < prm.column_cap_m)) continue;  // NaN too
      const std::uint32_t cell = ws.column_of[e];
      if (ws.column_stamp[cell] != generation) {
        ws.column_stamp[cell] = generation;
        ws.column_floor[cell] = std::numeric_limits<float>::infinity();
      }
      float& floor = ws.column_floor[cell];
      if (height >= prm.distance_threshold_m && height < floor) floor = height;
    }
  }
  detail::parallel_for(count, threads, [&](std::int64_t e) {
    const float height = ws.heights[e];
    bool is_ground = height < prm.distance_threshold_m && height > -prm.max_depth_below_m;
    if (is_ground && columns) {
      // The lowest non-ground return of the column right above the candidate: a surface rising
      // from it (a wall, a tyre), not an overhang with a gap beneath (a car body, a canopy). The
      // gap a rising surface leaves grows with range: successive beams hit it range x beam
      // spacing apart.
      const float gap = std::max(prm.column_gap_m, gap_per_metre * ws.ranges[e]);
      is_ground = ws.column_floor[ws.column_of[e]] - height >= gap;
    }
    ground[e] = is_ground;
  });
}

void ensure_grid(const PlaneFitParams& params, Workspace& ws) {
  // Compared with the wanted layout without building it: copying the zones would allocate on every
  // call, and the steady state allocates nothing (DESIGN.md).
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
}

}  // namespace

void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    Workspace& ws, SegmentationResult& result) {
  params.validate();
  const EntryMap map = detail::checked_entries("segment_ground", points, indices);
  if (map.entry_count > 0xFFFFFFF0u)
    throw std::invalid_argument("segment_ground: more than 4294967280 entries");
  ensure_grid(params, ws);
  const AreaGrid& grid = ws.grid;
  const int threads = detail::resolve_thread_count(params.num_threads);
  if (ws.scratch.size() < static_cast<std::size_t>(threads)) ws.scratch.resize(threads);

  // Step 1: area division, then a counting sort of the entries by area.
  const ColumnGrid columns = ColumnGrid::make(params, grid.max_range_m());
  if (ws.column_floor.size() != columns.size()) ws.column_floor.resize(columns.size());
  assign_areas(points, map, grid, columns, threads, ws);
  ws.groups.build(ws.area_ids, grid.area_count());
  result.non_finite_count = static_cast<std::uint32_t>(map.entry_count - ws.groups.entries.size());

  // Steps 2-4, ring by ring from the sensor outwards: each area is screened against the plane of
  // its nearer neighbour, so the rings run in order and the sectors of a ring in parallel.
  Eigen::Vector3f reference = Eigen::Vector3f::UnitZ();
  AreaContext ctx{points, map, params, reference, grid.min_range_m(), grid.max_range_m()};
  const Plane prior = estimate_ground_prior(ctx, grid, ws.groups, ws.scratch[0], ws.prior_sample);
  if (params.estimate_reference_normal && prior.status == AreaStatus::kFitted)
    reference = prior.normal;
  result.reference_normal = reference;

  result.planes.assign(grid.area_count(), Plane{});
  for (std::uint32_t r = 0; r < grid.rings().size(); ++r) {
    const Ring& ring = grid.rings()[r];
    const auto sectors = static_cast<std::int64_t>(ring.sectors);
    detail::parallel_for_dynamic(sectors, threads, [&](std::int64_t s) {
      const auto area = ring.first_area + static_cast<std::uint32_t>(s);
      const std::uint32_t begin = ws.groups.begin(area), end = ws.groups.end(area);
      // An empty area still passes its neighbour's plane on outwards (as kEmpty), so the chain of
      // ground already found is never cut by a gap in the scan.
      const Plane& neighbour =
          r == 0 ? prior : result.planes[grid.area_at(r - 1, grid.area_azimuth(area))];
      result.planes[area] =
          begin == end ? borrowed(neighbour, AreaStatus::kEmpty, 0)
                       : fit_area(ctx, ws.groups.entries.data() + begin, end - begin, neighbour,
                                  ws.scratch[threads > 1 ? omp_get_thread_num() : 0]);
    });
  }

  // Step 5.
  result.beam_spacing_deg = params.beam_spacing_deg > 0.f
                                ? params.beam_spacing_deg
                                : estimate_beam_spacing(points, map, ws.elevation_histogram);
  classify(points, map, ws.area_ids, result.planes, ctx, result.beam_spacing_deg, threads, ws,
           result.ground);
}

SegmentationResult segment_ground(const PointView& points, const PlaneFitParams& params,
                                  IndexSpan indices) {
  Workspace workspace;
  SegmentationResult result;
  segment_ground(points, indices, params, workspace, result);
  return result;
}

}  // namespace plane_ground
