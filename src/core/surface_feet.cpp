#include "surface_feet.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace plane_ground::detail {

namespace {

// Measured on the simulated Livox Mid-360's 0.1 s frames (docs/SENSORS.md, "Feet by distance"):
// the fits leave out points with a return over them this close horizontally (m): 0.3 gave a
// tenth of the gain, 1.0 lost hills.
constexpr float kFitClearance_m = 0.5f;
// Slope following gives up points with a return over them this close (m): most of what it took
// on a 0.1 s frame were the sides of cars and walls, a return or two a metre, and a real slope
// leaves none this close over it (its next return up is further along it).
constexpr float kFollowClearance_m = 1.0f;
// A surface's line is taken through the two returns over a candidate nearest to it within this
// (m), at least kDistinctReturns_m apart: one return alone gives no direction.
constexpr float kSurfaceSpan_m = 0.8f;
constexpr float kDistinctReturns_m = 0.05f;
// ... and counts where the candidate's foot on it lies within half the two returns' spacing of
// them (beyond, the surface may have ended or turned).
constexpr float kAlongMargin = 1.5f;

// How high over a point a return still counts as standing over it (m): sparse_foot_reach_m, or
// without one, the column cap.
float reach_of(const PlaneFitParams& params) {
  return params.sparse_foot_reach_m > 0.f ? params.sparse_foot_reach_m : params.column_cap_m;
}

// The sorted positions [first, last) whose x lies within `radius` of x0.
std::pair<std::uint32_t, std::uint32_t> within_x(const std::vector<float>& sorted_x,
                                                 std::uint32_t n, float x0, float radius) {
  const float* begin = sorted_x.data();
  const auto first = std::lower_bound(begin, begin + n, x0 - radius) - begin;
  const auto last = std::upper_bound(begin + first, begin + n, x0 + radius) - begin;
  return {static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last)};
}

// Whether a point j with over(j) lies within `radius` of point k horizontally.
template <class Over>
bool any_over_within(const PointColumns& area, const AreaScratch& scratch, std::uint32_t k,
                     float radius, Over over) {
  const auto n = static_cast<std::uint32_t>(area.size);
  const auto [first, last] = within_x(scratch.surface_x, n, area.x[k], radius);
  const float r2 = radius * radius;
  for (std::uint32_t s = first; s < last; ++s) {
    const std::uint32_t j = scratch.surface_order[s];
    const float dx = area.x[j] - area.x[k], dy = area.y[j] - area.y[k];
    if (dx * dx + dy * dy < r2 && over(j)) return true;
  }
  return false;
}

}  // namespace

void sort_for_surfaces(const PointColumns& area, AreaScratch& scratch) {
  const auto n = static_cast<std::uint32_t>(area.size);
  if (scratch.surface_order.size() < n) scratch.surface_order.resize(n);
  if (scratch.surface_x.size() < n) scratch.surface_x.resize(n);
  std::uint32_t* order = scratch.surface_order.data();
  std::iota(order, order + n, 0u);
  // Ties by index: the same order whatever the sort does with equal keys.
  std::sort(order, order + n, [&](std::uint32_t a, std::uint32_t b) {
    return area.x[a] < area.x[b] || (area.x[a] == area.x[b] && a < b);
  });
  for (std::uint32_t s = 0; s < n; ++s) scratch.surface_x[s] = area.x[order[s]];
}

std::uint32_t points_clear_of_surfaces(const AreaContext& ctx, const PointColumns& area,
                                       AreaScratch& scratch, CoordinateColumns& out) {
  const float rise = ctx.params.column_gap_m, reach = reach_of(ctx.params);
  const auto n = static_cast<std::uint32_t>(area.size);
  const float* z = area.z;
  out.resize(n);
  std::uint32_t kept = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const bool covered = any_over_within(area, scratch, k, kFitClearance_m, [&](std::uint32_t j) {
      const float over = z[j] - z[k];
      return over >= rise && over < reach;
    });
    out.x[kept] = area.x[k], out.y[kept] = area.y[k], out.z[kept] = z[k];
    kept += !covered;
  }
  return kept;
}

void unfoot_by_surfaces(const AreaContext& ctx, const PointColumns& area, AreaScratch& scratch) {
  const PlaneFitParams& prm = ctx.params;
  const float threshold = prm.distance_threshold_m, reach = reach_of(prm);
  const float tolerance = prm.sparse_surface_m;
  const auto n = static_cast<std::uint32_t>(area.size);
  const float *x = area.x, *y = area.y, *z = area.z;
  const float* heights = scratch.plane_height.data();
  std::uint8_t* label = scratch.point_label.data();
  const float span2 = kSurfaceSpan_m * kSurfaceSpan_m;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (!label[k]) continue;
    // A return over the candidate: above the threshold (not ground itself), within the reach.
    auto over = [&](std::uint32_t j) {
      return heights[j] >= threshold && z[j] - z[k] < reach;  // false for NaN
    };
    const auto [first, last] = within_x(scratch.surface_x, n, x[k], kSurfaceSpan_m);
    // The nearest return over it, then the nearest other at least kDistinctReturns_m from that.
    float nearest2 = span2, second2 = span2;
    std::uint32_t nearest = n, second = n;
    for (std::uint32_t s = first; s < last; ++s) {
      const std::uint32_t j = scratch.surface_order[s];
      const float dx = x[j] - x[k], dy = y[j] - y[k], d2 = dx * dx + dy * dy;
      if (d2 < nearest2 && over(j)) nearest2 = d2, nearest = j;
    }
    if (nearest == n) continue;
    if (nearest2 < tolerance * tolerance) {
      label[k] = 0;
      continue;
    }
    const float distinct2 = kDistinctReturns_m * kDistinctReturns_m;
    for (std::uint32_t s = first; s < last; ++s) {
      const std::uint32_t j = scratch.surface_order[s];
      const float dx = x[j] - x[k], dy = y[j] - y[k], d2 = dx * dx + dy * dy;
      const float ax = x[j] - x[nearest], ay = y[j] - y[nearest];
      if (d2 < second2 && ax * ax + ay * ay >= distinct2 && over(j)) second2 = d2, second = j;
    }
    if (second == n) continue;
    // The candidate's distance from the line through the two, and where its foot on it lies
    // (0 at the nearest, 1 at the other).
    const float ux = x[second] - x[nearest], uy = y[second] - y[nearest];
    const float px = x[k] - x[nearest], py = y[k] - y[nearest];
    const float length2 = ux * ux + uy * uy;
    const float across = std::fabs(px * uy - py * ux) / std::sqrt(length2);
    const float along = (px * ux + py * uy) / length2;
    if (across < tolerance && along > -kAlongMargin && along < 1.f + kAlongMargin) label[k] = 0;
  }
}

void unfollow_under_surfaces(const AreaContext& ctx, const PointColumns& area,
                             const std::uint8_t* plane_label, AreaScratch& scratch) {
  const float rise = ctx.params.column_gap_m, reach = reach_of(ctx.params);
  const auto n = static_cast<std::uint32_t>(area.size);
  const float* z = area.z;
  std::uint8_t* label = scratch.point_label.data();
  for (std::uint32_t k = 0; k < n; ++k) {
    if (!label[k] || plane_label[k]) continue;
    label[k] = !any_over_within(area, scratch, k, kFollowClearance_m, [&](std::uint32_t j) {
      const float over = z[j] - z[k];
      return over >= rise && over < reach;
    });
  }
}

}  // namespace plane_ground::detail
