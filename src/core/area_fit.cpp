#include "area_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "area_sort.h"
#include "kernels/cpu.h"
#include "kernels/kernels.h"
#include "parallel.h"

namespace plane_ground::detail {

Plane borrowed(const Plane& prior, AreaStatus status, std::uint32_t area_points) {
  Plane plane = prior;
  plane.status = status;
  plane.area_point_count = area_points;
  plane.fit_point_count = 0;
  return plane;
}

namespace {

// A fit that tips away from its neighbour's plane (more than kTilt), falling away from the sensor,
// on under a tenth of its area's points: an area crowded with objects, the ground a patch or two
// between them, where the sills and bumpers within the seed margin tip the plane down outwards.
// Borrowed on through the empty areas behind the objects, such a plane lay metres under the ground
// beyond them (simulated VLP-32C among parked cars: 12 degrees, 17 m under the ground 95 m out).
// Rising ground is left alone: a hillside's first fit beside the road holds as few of its area's
// points (vegetation) and tips up as much, and must be kept. Measured over 960 simulated sequences
// (seeds 1-3, 7, 11 at 0.1 s; 1-3 at 1 s): +0.064 to +0.072 F1 on average per set, VLP-32C
// far_sparse 89 -> 97, no sequence down more than 0.01; a fifth of the points instead of a
// tenth moved dev 07 down (95.82 -> 95.78); any tilt from 3 to 10 degrees gave the same.
constexpr float kTilt = 5.f * kDegToRad;
constexpr float kObjectShare = 0.1f;

bool falls_away_among_objects(const Plane& plane, const Plane& prior, std::uint32_t area_points) {
  if (static_cast<float>(plane.fit_point_count) >= kObjectShare * static_cast<float>(area_points) ||
      normal_angle(plane, prior.normal) <= kTilt)
    return false;
  // The rise of each plane per metre outwards, at the fit's centroid.
  const Eigen::Vector2f outwards = plane.centroid.head<2>().normalized();
  auto rise = [&](const Plane& p) { return -p.normal.head<2>().dot(outwards) / p.normal.z(); };
  return rise(plane) < rise(prior);
}

// The `n` lowest of values[0..size) into `lowest`, ascending (n <= size), by insertion: cheap for
// the few dozen values it is given here.
void insert_lowest(const float* values, std::size_t size, std::size_t n, float* lowest) {
  std::size_t held = 0;
  for (std::size_t k = 0; k < size; ++k) {
    const float v = values[k];
    if (held == n && !(v < lowest[n - 1])) continue;
    std::size_t i = held < n ? held++ : n - 1;  // a full buffer drops its highest
    for (; i > 0 && lowest[i - 1] > v; --i) lowest[i] = lowest[i - 1];
    lowest[i] = v;
  }
}

// Mean of the `count` lowest of `size` heights (above the prior): the area's lowest-point
// representative, summed lowest first. The count is small next to an area's points, so rather than
// partially sorting all of them: deal the heights out to `groups` groups (height i to group
// i % groups) and take each group's minimum; the count-th lowest of those minima bounds the
// count-th lowest height from above (count groups each hold a height at or under it). Only heights
// at or under the bound (usually not many more than the count) are copied out and selected from.
// The group minima are a vector loop (a row of `groups` heights at a time), the copy a branch-free
// compaction. `spare` has room for size + 8 values. Whatever the grouping, the result is the same:
// the count lowest heights, summed in ascending order.
PLANE_GROUND_VECTOR_CLONES
float lowest_point_height(const float* heights, std::size_t size, std::uint32_t count,
                          float* spare) {
  const std::size_t n = std::min<std::size_t>(count, size);
  // Four groups per wanted height (a multiple of 8, for the vector loop): a tight bound.
  constexpr std::size_t kGroupsPerHeight = 4, kMaxGroups = 256;
  // The insertion selection is for small counts; a large one sorts its candidates instead.
  constexpr std::size_t kMaxInserted = 32;
  const std::size_t groups = std::min((kGroupsPerHeight * n + 7) / 8 * 8, kMaxGroups);
  float bound = std::numeric_limits<float>::infinity();
  if (size >= groups && groups > n) {  // else every height is a candidate
    float minima[kMaxGroups];
    std::copy(heights, heights + groups, minima);
    // A select and an unconditional store (std::min on the element would be a conditional store,
    // which does not vectorise).
    auto take_row = [&](const float* row, std::size_t length) {
      for (std::size_t g = 0; g < length; ++g) {
        const float h = row[g], m = minima[g];
        minima[g] = h < m ? h : m;
      }
    };
    std::size_t i = groups;
    for (; i + groups <= size; i += groups) take_row(heights + i, groups);
    take_row(heights + i, size - i);
    if (n <= kMaxInserted) {
      float lowest_minima[kMaxInserted];
      insert_lowest(minima, groups, n, lowest_minima);
      bound = lowest_minima[n - 1];
    } else {
      std::nth_element(minima, minima + (n - 1), minima + groups);
      bound = minima[n - 1];
    }
  }
  const std::size_t kept = keep_at_most(heights, size, bound, spare);
  float sum = 0.f;
  if (n <= kMaxInserted) {
    float lowest[kMaxInserted];
    insert_lowest(spare, kept, n, lowest);
    for (std::size_t i = 0; i < n; ++i) sum += lowest[i];
  } else {
    std::nth_element(spare, spare + (n - 1), spare + kept);
    std::sort(spare, spare + n);
    for (std::size_t i = 0; i < n; ++i) sum += spare[i];
  }
  return sum / static_cast<float>(n);
}

// An area with fewer screened candidates than a plane needs (n of them, with their heights above
// the prior): the prior's normal through the mean of those within the distance threshold of the
// lowest (seeded like a fit: its lowest points, not a wall's or a car's above them), when at least
// min_height_fit_points are and the plane moves by at most max_height_step_m either way. Else the
// prior, borrowed. A borrowed plane carries its neighbour's tilt on outwards: a degree over 30 m is
// half a metre off the ground, and chains of borrowing areas went metres off on the simulated
// Mid-360's 0.1 s frames, whose far areas hold a few ground returns each (docs/SENSORS.md).
Plane height_fitted(const Plane& prior, const Candidates& candidates, std::size_t n,
                    const PlaneFitParams& prm, std::uint32_t area_points) {
  const float* heights = candidates.height;
  float lowest = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < n; ++k) lowest = std::min(lowest, heights[k]);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  float height_sum = 0.f;
  std::uint32_t count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(heights[k] < lowest + prm.distance_threshold_m)) continue;
    sum += Eigen::Vector3f(candidates.x[k], candidates.y[k], candidates.z[k]);
    height_sum += heights[k];
    ++count;
  }
  if (count < prm.min_height_fit_points ||
      std::fabs(height_sum / static_cast<float>(count)) > prm.max_height_step_m)
    return borrowed(prior, AreaStatus::kBorrowed, area_points);
  Plane plane = prior;
  plane.centroid = sum / static_cast<float>(count);
  plane.d = -plane.normal.dot(plane.centroid);
  plane.eigenvalues.setZero();  // no fit of its own: no spread measured
  plane.status = AreaStatus::kFitted;
  plane.fit_point_count = count;
  plane.area_point_count = area_points;
  return plane;
}

}  // namespace

// Steps 2-4 for one area: screen the fitting points, fit iteratively, screen the normal and the
// step. `prior` is the ground already found: the nearer neighbour's plane (or the scan's ground
// prior for the first ring). Pure: returns the area's plane, touches only `scratch`.
PLANE_GROUND_VECTOR_CLONES
Plane fit_area(const AreaContext& ctx, const PointColumns& area, const Plane& prior,
               AreaScratch& scratch, bool allow_lower_ground) {
  const auto entry_count = static_cast<std::uint32_t>(area.size);
  const PlaneFitParams& prm = ctx.params;
  const bool screen = prm.enable_fitting_point_screening;
  const float prediction_margin =
      screen ? prm.prediction_margin_m : std::numeric_limits<float>::infinity();

  // Candidates: points inside the fitting range and, when screening, neither deep below the
  // predicted ground (reflections, docs/ARCHITECTURE.md step 2) nor far above it (cue 2: the ground
  // already found, so a car roof cannot seed the plane). Gathered once, contiguously, with their
  // height above the prior, so the iterations below stream through them. Height above the prior =
  // signed distance / n.z (n.z > 0: the prior passed normal screening).
  const float nx = prior.normal.x(), ny = prior.normal.y(), nz = prior.normal.z(), nd = prior.d;
  const float inverse_nz = 1.f / std::max(nz, 1e-3f);
  const float min_r2 = ctx.min_range_m * ctx.min_range_m,
              max_r2 = ctx.max_range_m * ctx.max_range_m;
  const float lowest_height =
      screen ? -prm.reflection_depth_m : -std::numeric_limits<float>::infinity();
  scratch.reserve_points(entry_count + kScreenOverhang);
  const Screen screening{
      nx, ny, nz, nd, inverse_nz, min_r2, max_r2, lowest_height, prediction_margin};
  const Candidates out{scratch.x.data(), scratch.y.data(), scratch.z.data(), scratch.height.data()};
  std::size_t kept = screen_candidates(screening, area, out);
  // Too few for a plane, enough for a height: the neighbour's plane moved to them.
  if (kept < prm.min_fit_points && kept >= prm.min_height_fit_points && screen) {
    const Plane plane = height_fitted(prior, out, kept, prm, entry_count);
    if (plane.status == AreaStatus::kFitted) return plane;
  }
  // Lower ground (enable_lower_ground): with next to nothing near the predicted ground, the points
  // deeper than the reflection depth are the candidates instead. The ground may have dropped out
  // of sight (a ditch's floor behind the slope down to it, which faces away from the sensor); the
  // plane they give is kept below only where it is level and most of them lie on it.
  // Only with both screenings on: the normal screening is what keeps such a plane level.
  const bool lower_ground = kept < prm.min_fit_points && allow_lower_ground &&
                            prm.enable_lower_ground && screen && prm.enable_normal_screening;
  if (lower_ground) {
    Screen deeper = screening;
    deeper.lowest = -std::numeric_limits<float>::infinity();
    deeper.highest = lowest_height;
    kept = screen_candidates(deeper, area, out);
  }
  if (kept < prm.min_fit_points) return borrowed(prior, AreaStatus::kBorrowed, entry_count);
  const PointColumns candidates{scratch.x.data(), scratch.y.data(), scratch.z.data(), kept};

  // Cue 1: the average height of the lowest points.
  float seed_ceiling = std::numeric_limits<float>::infinity();
  if (screen) {
    seed_ceiling = lowest_point_height(scratch.height.data(), kept, prm.lowest_point_count,
                                       scratch.lowest.data()) +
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
  if (screen && falls_away_among_objects(plane, prior, entry_count)) {
    // As step 4 does for a plane too steep: refit on the lowest points only, and keep that fit
    // where it leans less.
    const Plane lower = fit_from_seeds(seed_ceiling - 0.5f * prm.seed_height_margin_m);
    if (lower.fit_point_count >= prm.min_fit_points &&
        normal_angle(lower, prior.normal) < normal_angle(plane, prior.normal))
      plane = lower;
  }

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
    if (lower_ground) {
      // Reflections are not lower ground. Carried on along their rays to random depths, they lie
      // scattered under the ground: a plane through some of them holds less than half, or its
      // fitting points spread over the band of a threshold either side of it (uniformly: a
      // standard deviation of 0.58 thresholds; a quarter is allowed), where a floor's returns
      // spread little (under 0.01 m simulated, 0.005 m on most real ones). One beam's reflections
      // lie on the cone of its rays: their plane passes through the sensor, while ground out of
      // sight behind a drop lies under the ground already found all the way to the sensor.
      const float max_spread = 0.25f * prm.distance_threshold_m;
      if (2 * static_cast<std::size_t>(plane.fit_point_count) < kept ||
          plane.eigenvalues[0] > max_spread * max_spread || plane.d < prior.d)
        return borrowed(prior, AreaStatus::kRejectedHeight, entry_count);
    } else {
      // A plane much higher than the neighbour predicts here is other ground (a roof, a platform)
      // or a bad fit, not the continuation of the ground already found. Lower ground (an
      // embankment, a ditch) cannot be a roof or a platform: only the reflection depth bounds a
      // step down.
      const float step =
          plane.centroid.z() - prior.height_at(plane.centroid.x(), plane.centroid.y());
      if (step > prm.max_height_step_m || step < -prm.reflection_depth_m)
        return borrowed(prior, AreaStatus::kRejectedHeight, entry_count);
    }
  }
  plane.status = AreaStatus::kFitted;
  plane.area_point_count = entry_count;
  return plane;
}

// The scan's ground prior for the first ring: a plane fitted to the lowest points all around the
// sensor in the first ring, so that a tilted mount or a sensor height a little off still starts the
// ring-to-ring chain on the real ground. Falls back to z = -ground height. The sectors' local fits
// run on up to `threads` threads, each summing its inliers; the sums are merged in sector order, so
// the plane is the same on any number of threads.
Plane estimate_ground_prior(const AreaContext& ctx, const AreaGrid& grid, const PointView& cloud,
                            const EntryMap& map, WorkspaceData& ws, int threads,
                            const Eigen::Vector3f* scan_up) {
  const PlaneFitParams& prm = ctx.params;
  const Plane horizontal = horizontal_plane(ctx.ground_height_m);
  if (!prm.enable_fitting_point_screening) return horizontal;
  // Every kStride-th point of an area is plenty for one plane across the whole first ring, and the
  // first ring holds a third of a scan's points.
  constexpr std::uint32_t kStride = 4;
  const Ring& ring = grid.rings().front();
  const AreaGroups& groups = ws.groups;
  ws.prior_inliers.resize(ring.sectors);
  detail::parallel_for_dynamic(ring.sectors, threads, [&](std::int64_t sector) {
    const std::uint32_t a = ring.first_area + static_cast<std::uint32_t>(sector);
    const std::uint32_t begin = groups.begin(a), end = groups.end(a);
    const std::uint32_t sample_size = (end - begin + kStride - 1) / kStride;
    // The sample goes into the thread's scratch, where the fit reads it from cache.
    AreaScratch& scratch = ws.scratch[threads > 1 ? omp_get_thread_num() : 0];
    scratch.area.resize(sample_size);
    gather_area(cloud, map, groups.entries.data(), begin, end, kStride, scratch.area, 0);
    const PointColumns sample = scratch.area.view(0, sample_size);
    const Plane local = fit_area(ctx, sample, horizontal, scratch);
    // The sector's inliers: its sample points in the fitting range near its local plane. A sector
    // with only a height of its own (fewer than min_fit_points) counts too: leaving its few points
    // out moved only far_sparse, down (the simulated Mid-360's by up to 1.5 F1).
    ws.prior_inliers[sector] = local.status == AreaStatus::kFitted
                                   ? accumulate_near_plane(sample, local, prm.distance_threshold_m,
                                                           ctx.min_range_m, ctx.max_range_m)
                                   : CovarianceAccumulator{};
  });
  CovarianceAccumulator acc;
  for (std::uint32_t s = 0; s < ring.sectors; ++s) acc.merge(ws.prior_inliers[s]);
  Plane prior = fit_plane(acc);
  if (prior.fit_point_count < prm.min_fit_points ||
      normal_angle(prior, Eigen::Vector3f::UnitZ()) > prm.max_normal_angle_deg * kDegToRad ||
      std::fabs(prior.height_at(0.f, 0.f) + ctx.ground_height_m) > prm.prediction_margin_m)
    return horizontal;
  prior.status = AreaStatus::kFitted;
  // Where vehicles crowd the sensor, the first ring's ground is a patch or two between them, and
  // the plane through those patches (and the sills and bumpers beside them) may tilt a degree:
  // carried on outwards through the areas the vehicles hide, a metre off 60 m out, where the far
  // ground then lay outside the prediction margin (simulated far_sparse: 0.86 degrees on the
  // HDL-64E, whose mount estimate, from the whole scan, found 0.1). There the estimate's normal is
  // taken, through the prior's height under the sensor. Measured over 960 simulated sequences:
  // +0.17 F1 on average, HDL-64E far_sparse 84 -> 89, Pandar64 91 -> 95, no sequence down more
  // than 0.01; the dev scans' first rings hold 39 % or more of ground (nuScenes) and keep their
  // fit (a share of a half moved 1072 down 0.07).
  std::uint32_t first_ring_sample = 0;
  for (std::uint32_t s = 0; s < ring.sectors; ++s) {
    const std::uint32_t a = ring.first_area + s;
    first_ring_sample += (groups.end(a) - groups.begin(a) + kStride - 1) / kStride;
  }
  const bool crowded = static_cast<float>(prior.fit_point_count) <
                       kCrowdedFirstRing * static_cast<float>(first_ring_sample);
  if (scan_up != nullptr && crowded && scan_up->z() > 0.f) {
    const float height = prior.height_at(0.f, 0.f);
    prior.normal = scan_up->normalized();
    prior.d = -prior.normal.z() * height;
  }
  return prior;
}

}  // namespace plane_ground::detail
