#include "surface_feet.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <utility>

namespace plane_ground::detail {

namespace {

// Measured on the simulated Livox Mid-360's 0.1 s frames, urban_flat and hills over seeds 1-3, 7
// and 11 (docs/SENSORS.md, "Feet by distance"). The fits leave out points with a return over them
// this close horizontally (m): the columns' feet instead cost urban_flat 0.2 to 0.6, 0.3 m up to
// 0.3, 1.0 m hills up to 4.
constexpr float kFitClearance_m = 0.5f;
// Slope following gives up points with a return over them this close (m): most of what it took
// on a 0.1 s frame were the sides of cars and walls, a return or two a metre, and a slope leaves
// none this close over it (its next return up lies further along it). 0.5 m gave urban_flat a
// third to half the gain; 2 m cost hills 1.4 to 1.8.
constexpr float kFollowClearance_m = 1.0f;
// A surface's line is taken through the two returns over a candidate nearest to it within this
// (m), at least kDistinctReturns_m apart: one return alone gives no direction. 0.5 and 1.2 m
// gave within 0.11 of 0.8.
constexpr float kSurfaceSpan_m = 0.8f;
constexpr float kDistinctReturns_m = 0.05f;
// ... and counts where the candidate's foot on it lies within this many of the two returns'
// spacings of them: a scan line climbing a fence leaves its returns above and beside the fence's
// foot, not around it (0.5: urban_flat 0.2 to 0.3 lower; unbounded: up to 0.2 lower, the line
// carried past where the surface ends or turns).
constexpr float kAlongMargin = 1.5f;

// How high over a point a return still counts as standing over it (m): sparse_foot_reach_m, or
// without one, the column cap.
float reach_of(const PlaneFitParams& params) {
  return params.sparse_foot_reach_m > 0.f ? params.sparse_foot_reach_m : params.column_cap_m;
}

// The searches below look up the points near a point in a grid of cells this wide (m), as the
// area's points sorted by cell (x's column, then y's row) and, within a cell, from the highest
// down: a point within r of another lies in one of the cells within ceil(r / kCell_m) columns and
// rows of the other's, a run of the sorted order per column, and a search for a return at least
// so high over a point leaves each cell at its first lower one. (1 m cells, 3 x 3 of them, and
// no such exit cost a 0.1 s Mid-360 frame twice the time of the rest.)
constexpr float kCell_m = 0.25f;

// How many cells a search reaches on either side: ceil(the largest radius / kCell_m).
constexpr std::uint32_t kMaxCells = 4;
static_assert(kFollowClearance_m <= kMaxCells * kCell_m && kSurfaceSpan_m <= kMaxCells * kCell_m &&
                  kFitClearance_m <= kMaxCells * kCell_m,
              "a search reaches beyond kMaxCells cells");

// A cell's key: its column (of x) over its row (of y), each counted from the area's least
// coordinate plus kMaxCells (so that a search's neighbours never go below 0), and held under
// 2^16 - kMaxCells: an area reaching further (one classified out of range, out to any distance)
// has its outermost cells merged, which only makes a search look at more points.
std::uint32_t key_of(std::uint32_t column, std::uint32_t row) {
  return (column << 16) | row;
}

// The runs of the sorted order that hold the cells within ceil(radius / kCell_m) columns and rows
// of a cell: one per column.
struct Runs {
  std::uint32_t first[2 * kMaxCells + 1], last[2 * kMaxCells + 1];
  std::uint32_t count = 0;
};

// Runs for cells taken in the sorted order: each run's ends only move on (a cell's neighbours in
// one column come after the last cell's), so a sweep finds them all in one pass per column, where
// two binary searches per column and cell took most of the searches' time.
class RunSweep {
 public:
  RunSweep(const AreaScratch& scratch, std::uint32_t n, float radius)
      : keys_(scratch.surface_key.data()),
        n_(n),
        cells_(static_cast<std::uint32_t>(std::ceil(radius / kCell_m))) {
    runs_.count = 2 * cells_ + 1;
    std::fill(runs_.first, runs_.first + runs_.count, 0u);
    std::fill(runs_.last, runs_.last + runs_.count, 0u);
  }
  // The runs around the cell `cell_key`, no smaller than the last call's.
  const Runs& around(std::uint32_t cell_key) {
    const std::uint32_t column = cell_key >> 16, row = cell_key & 0xFFFFu;
    for (std::uint32_t r = 0; r < runs_.count; ++r) {
      const std::uint32_t c = column - cells_ + r;
      const std::uint32_t from = key_of(c, row - cells_), to = key_of(c, row + cells_);
      std::uint32_t& first = runs_.first[r];
      std::uint32_t& last = runs_.last[r];
      while (first < n_ && keys_[first] < from) ++first;
      last = std::max(last, first);
      while (last < n_ && keys_[last] <= to) ++last;
    }
    return runs_;
  }

 private:
  const std::uint32_t* keys_;
  std::uint32_t n_, cells_;
  Runs runs_;
};

// visit(j) for every point j of the runs (point k's cell's, around it) whose cell is marked in
// `cell_marked` (a flag per sorted position, the same over a cell), the others skipped a cell at a
// time.
template <class Visit>
void for_each_near(const AreaScratch& scratch, const Runs& runs, const std::uint8_t* cell_marked,
                   Visit visit) {
  const std::uint32_t* next_cell = scratch.surface_next.data();
  for (std::uint32_t r = 0; r < runs.count; ++r) {
    for (std::uint32_t at = runs.first[r]; at < runs.last[r];) {
      if (!cell_marked[at]) {
        at = next_cell[at];
        continue;
      }
      visit(scratch.surface_order[at]);
      ++at;
    }
  }
}

// Whether a return at least `rise` and less than `reach` over point k lies within `radius` of it
// horizontally, in the runs around its cell: each cell from its highest return down to the first
// lower than `rise` over the point, then on to the next cell (scratch.surface_next).
bool any_over_within(const PointColumns& area, const AreaScratch& scratch, const Runs& runs,
                     std::uint32_t k, float radius, float rise, float reach) {
  const float* sorted_z = scratch.surface_z.data();
  const std::uint32_t* next_cell = scratch.surface_next.data();
  const float r2 = radius * radius, low = area.z[k] + rise, high = area.z[k] + reach;
  for (std::uint32_t r = 0; r < runs.count; ++r) {
    for (std::uint32_t at = runs.first[r]; at < runs.last[r];) {
      if (sorted_z[at] < low) {  // this one and the rest of its cell are too low
        at = next_cell[at];
        continue;
      }
      const std::uint32_t j = scratch.surface_order[at];
      const float dx = area.x[j] - area.x[k], dy = area.y[j] - area.y[k];
      if (sorted_z[at] < high && dx * dx + dy * dy < r2) return true;
      ++at;
    }
  }
  return false;
}

// visit(k, runs) for every point k of the area with wanted(k), a cell at a time in the sorted
// order, with the runs around its cell.
template <class Wanted, class Visit>
void for_each_by_cell(const PointColumns& area, const AreaScratch& scratch, float radius,
                      Wanted wanted, Visit visit) {
  const auto n = static_cast<std::uint32_t>(area.size);
  RunSweep sweep(scratch, n, radius);
  for (std::uint32_t begin = 0, end; begin < n; begin = end) {
    end = scratch.surface_next[begin];
    const Runs* runs = nullptr;
    for (std::uint32_t at = begin; at < end; ++at) {
      const std::uint32_t k = scratch.surface_order[at];
      if (!wanted(k)) continue;
      if (runs == nullptr) runs = &sweep.around(scratch.surface_key[begin]);
      visit(k, *runs);
    }
  }
}

}  // namespace

void sort_for_surfaces(const PointColumns& area, AreaScratch& scratch) {
  const auto n = static_cast<std::uint32_t>(area.size);
  const float *x = area.x, *y = area.y, *z = area.z;
  if (scratch.surface_order.size() < n) scratch.surface_order.resize(n);
  if (scratch.surface_key.size() < n) scratch.surface_key.resize(n);
  if (scratch.surface_z.size() < n) scratch.surface_z.resize(n);
  if (scratch.surface_next.size() < n) scratch.surface_next.resize(n);
  float least_x = std::numeric_limits<float>::infinity(), least_y = least_x;
  for (std::uint32_t k = 0; k < n; ++k)
    least_x = std::min(least_x, x[k]), least_y = std::min(least_y, y[k]);
  constexpr float kLastCell = static_cast<float>(0xFFFF - 2 * kMaxCells);
  auto cell = [&](float from_least) {
    return kMaxCells + static_cast<std::uint32_t>(std::min(from_least / kCell_m, kLastCell));
  };
  // Sorted as one 64-bit key per point, with its index: its cell's key over its z, highest
  // first (the float's bits made to order as unsigned integers, then inverted); ties by index
  // (the pairs' own order), so the order is the same whatever the sort does with equal keys.
  auto& entries = scratch.surface_entries;
  if (entries.size() < n) entries.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    std::uint32_t bits;
    std::memcpy(&bits, z + k, sizeof bits);
    bits = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);  // ascending as z
    const std::uint32_t cell_key = key_of(cell(x[k] - least_x), cell(y[k] - least_y));
    entries[k] = {(static_cast<std::uint64_t>(cell_key) << 32) | ~bits, k};
  }
  std::sort(entries.begin(), entries.begin() + n);
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint32_t k = entries[s].second;
    scratch.surface_order[s] = k;
    scratch.surface_key[s] = static_cast<std::uint32_t>(entries[s].first >> 32);
    scratch.surface_z[s] = z[k];
  }
  // Where each cell's run ends.
  const std::uint32_t* keys = scratch.surface_key.data();
  for (std::uint32_t s = n; s-- > 0;)
    scratch.surface_next[s] =
        s + 1 < n && keys[s + 1] == keys[s] ? scratch.surface_next[s + 1] : s + 1;
}

std::uint32_t points_clear_of_surfaces(const AreaContext& ctx, const PointColumns& area,
                                       AreaScratch& scratch, CoordinateColumns& out) {
  const float rise = ctx.params.column_gap_m, reach = reach_of(ctx.params);
  const auto n = static_cast<std::uint32_t>(area.size);
  if (scratch.point_foot.size() < n) scratch.point_foot.resize(n);
  std::uint8_t* covered = scratch.point_foot.data();
  for_each_by_cell(
      area, scratch, kFitClearance_m, [](std::uint32_t) { return true; },
      [&](std::uint32_t k, const Runs& runs) {
        covered[k] = any_over_within(area, scratch, runs, k, kFitClearance_m, rise, reach);
      });
  // In the area's order: the fit's sums run in it.
  out.resize(n);
  std::uint32_t kept = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    out.x[kept] = area.x[k], out.y[kept] = area.y[k], out.z[kept] = area.z[k];
    kept += covered[k] ^ 1u;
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
  const float distinct2 = kDistinctReturns_m * kDistinctReturns_m;
  // Which cells hold a return above the threshold at all: most near a candidate hold only ground,
  // and are skipped whole.
  if (scratch.surface_mark.size() < n) scratch.surface_mark.resize(n);
  std::uint8_t* holds_over = scratch.surface_mark.data();
  for (std::uint32_t begin = 0, end; begin < n; begin = end) {
    end = scratch.surface_next[begin];
    bool any = false;
    for (std::uint32_t at = begin; at < end; ++at)
      any |= heights[scratch.surface_order[at]] >= threshold;  // false for NaN
    std::fill(holds_over + begin, holds_over + end, static_cast<std::uint8_t>(any));
  }
  auto wanted = [&](std::uint32_t k) { return label[k] != 0; };
  for_each_by_cell(area, scratch, kSurfaceSpan_m, wanted, [&](std::uint32_t k, const Runs& runs) {
    // A return over the candidate: above the threshold (not ground itself), within the reach.
    auto over = [&](std::uint32_t j) {
      return heights[j] >= threshold && z[j] - z[k] < reach;  // false for NaN
    };
    // The nearest return over it, then the nearest other at least kDistinctReturns_m from that.
    float nearest2 = span2, second2 = span2;
    std::uint32_t nearest = n, second = n;
    for_each_near(scratch, runs, holds_over, [&](std::uint32_t j) {
      const float dx = x[j] - x[k], dy = y[j] - y[k], d2 = dx * dx + dy * dy;
      if (d2 < nearest2 && over(j)) nearest2 = d2, nearest = j;
    });
    if (nearest == n) return;
    if (nearest2 < tolerance * tolerance) {
      label[k] = 0;
      return;
    }
    for_each_near(scratch, runs, holds_over, [&](std::uint32_t j) {
      const float dx = x[j] - x[k], dy = y[j] - y[k], d2 = dx * dx + dy * dy;
      const float ax = x[j] - x[nearest], ay = y[j] - y[nearest];
      if (d2 < second2 && ax * ax + ay * ay >= distinct2 && over(j)) second2 = d2, second = j;
    });
    if (second == n) return;
    // The candidate's distance from the line through the two, and where its foot on it lies
    // (0 at the nearest, 1 at the other).
    const float ux = x[second] - x[nearest], uy = y[second] - y[nearest];
    const float px = x[k] - x[nearest], py = y[k] - y[nearest];
    const float length2 = ux * ux + uy * uy;
    const float across = std::fabs(px * uy - py * ux) / std::sqrt(length2);
    const float along = (px * ux + py * uy) / length2;
    if (across < tolerance && along > -kAlongMargin && along < 1.f + kAlongMargin) label[k] = 0;
  });
}

void unfollow_under_surfaces(const AreaContext& ctx, const PointColumns& area,
                             const std::uint8_t* plane_label, AreaScratch& scratch) {
  const float rise = ctx.params.column_gap_m, reach = reach_of(ctx.params);
  std::uint8_t* label = scratch.point_label.data();
  auto followed = [&](std::uint32_t k) { return label[k] && !plane_label[k]; };
  for_each_by_cell(
      area, scratch, kFollowClearance_m, followed, [&](std::uint32_t k, const Runs& runs) {
        label[k] = !any_over_within(area, scratch, runs, k, kFollowClearance_m, rise, reach);
      });
}

}  // namespace plane_ground::detail
