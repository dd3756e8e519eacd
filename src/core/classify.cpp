#include "classify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "kernels/cpu.h"

namespace plane_ground::detail {

// Step 5's first part, for one area right after its fit (while its points are in cache), as a
// vector loop: each point's height above the area's plane, NaN when it is not classified (out of
// the fitting range with classify_out_of_range off), into the thread's scratch: a buffer that stays
// in cache, where a scan-long array would cost its write-back. Returns how many heights count for
// the column check (at or above the distance threshold, under the cap).
PLANE_GROUND_VECTOR_CLONES
std::uint32_t area_heights(const AreaContext& ctx, const Plane& plane, const PointColumns& area,
                           AreaScratch& scratch) {
  const float *x = area.x, *y = area.y, *z = area.z;
  const auto n = static_cast<std::uint32_t>(area.size);
  if (scratch.plane_height.size() < n) scratch.plane_height.resize(n);
  float* heights = scratch.plane_height.data();
  const float min_r2 = ctx.min_range_m * ctx.min_range_m;
  const float max_r2 = ctx.max_range_m * ctx.max_range_m;
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  const bool everywhere = ctx.params.classify_out_of_range;
  const float threshold = ctx.params.distance_threshold_m, cap = ctx.params.column_cap_m;
  constexpr float kNoHeight = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t above = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const float r2 = x[k] * x[k] + y[k] * y[k];
    const bool in_range = everywhere | ((r2 >= min_r2) & (r2 < max_r2));
    const float height = nx * x[k] + ny * y[k] + nz * z[k] + d;
    heights[k] = in_range ? height : kNoHeight;
    above += in_range & (height >= threshold) & (height < cap);
  }
  return above;
}

PLANE_GROUND_VECTOR_CLONES
CellBox area_cells(const std::uint32_t* cells, std::uint32_t n, AreaScratch& scratch) {
  // Branch-free minima and maxima.
  std::uint32_t radial_min = 0xFFFF, radial_max = 0, azimuth_min = 0xFFFF, azimuth_max = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t radial = cells[k] >> 16, azimuth = cells[k] & 0xFFFF;
    radial_min = std::min(radial_min, radial), radial_max = std::max(radial_max, radial);
    azimuth_min = std::min(azimuth_min, azimuth), azimuth_max = std::max(azimuth_max, azimuth);
  }
  const CellBox box{radial_min, azimuth_min, azimuth_max - azimuth_min + 1,
                    radial_max - radial_min + 1};
  // Each point's cell in the box, once, as a vector loop: the loops that use it are a load or a
  // store at a time.
  if (scratch.point_cell.size() < n) scratch.point_cell.resize(n);
  std::uint32_t* local = scratch.point_cell.data();
  for (std::uint32_t k = 0; k < n; ++k)
    local[k] = ((cells[k] & 0xFFFF) - azimuth_min) * box.rows + ((cells[k] >> 16) - radial_min);
  return box;
}

// On a sparse scan (ctx.column_window_bins > 0) an area holds a few ground returns and, where a
// wall or a car stands, its lowest returns: these lie within the distance threshold of the ground
// but, fitted with it, tip the plane, which the areas beyond then borrow (a simulated Mid-360's
// 0.1 s street: over half of its fits tilted 2 to 16 degrees, on level ground). The column check
// cannot take them out of the fit, its heights being above the plane yet to be fitted; their
// column can: a point is a foot when a column cell of its window holds it at its lowest level
// (within column_gap_m of the cell's lowest return) and a return at least column_gap_m over it,
// however high: so sparse a scan leaves a wall a return every metre or two, and whatever stands
// over a point (a canopy too) makes it no open ground to fit to. Nothing over it, or only noise,
// leaves it a fitting point. Needs area_cells(); the area's other points are copied into `out`,
// in order. With sparse_foot_reach_m, each point's flag for a foot with its return over it within
// that reach goes into scratch.point_foot, for unfooted_labels().
std::uint32_t points_clear_of_feet(const AreaContext& ctx, const PointColumns& area,
                                   const CellBox& box, AreaScratch& scratch,
                                   CoordinateColumns& out) {
  const PlaneFitParams& prm = ctx.params;
  const float rise = prm.column_gap_m;
  const auto n = static_cast<std::uint32_t>(area.size);
  const std::size_t size = box.size();
  constexpr float kNone = std::numeric_limits<float>::infinity();
  const std::uint32_t* local = scratch.point_cell.data();
  const float* z = area.z;
  if (scratch.cell_lowest.size() < size) scratch.cell_lowest.resize(size);
  if (scratch.cell_next_up.size() < size) scratch.cell_next_up.resize(size);
  float* lowest = scratch.cell_lowest.data();
  float* next_up = scratch.cell_next_up.data();
  const std::uint32_t window = std::min(ctx.column_window_bins, box.width - 1);
  const std::uint32_t rows = box.rows;
  // Each point's window of cells, as bin and row.
  auto window_of = [&](std::uint32_t k) {
    const std::uint32_t bin = local[k] / rows, row = local[k] % rows;
    return std::array<std::uint32_t, 3>{bin > window ? bin - window : 0,
                                        std::min(box.width - 1, bin + window), row};
  };
  // A sparse area's box holds many more cells than points (the Mid-360's outer areas: hundreds
  // or thousands against a few dozen), so only the cells the points' windows reach are set.
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto [first, last, row] = window_of(k);
    for (std::uint32_t other = first; other <= last; ++other) {
      const std::size_t cell = static_cast<std::size_t>(other) * rows + row;
      lowest[cell] = kNone, next_up[cell] = kNone;
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) lowest[local[k]] = std::min(lowest[local[k]], z[k]);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t cell = local[k];
    if (z[k] >= lowest[cell] + rise) next_up[cell] = std::min(next_up[cell], z[k]);
  }
  out.resize(n);
  const float reach = prm.sparse_foot_reach_m;
  if (reach > 0.f && scratch.point_foot.size() < n) scratch.point_foot.resize(n);
  std::uint32_t kept = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto [first, last, row] = window_of(k);
    bool foot = false, foot_within_reach = false;
    for (std::uint32_t other = first; other <= last; ++other) {
      const std::size_t cell = static_cast<std::size_t>(other) * rows + row;
      const float over = next_up[cell] - z[k];
      const bool at_foot = (z[k] < lowest[cell] + rise) & (over >= rise) & (next_up[cell] < kNone);
      foot |= at_foot;
      foot_within_reach |= at_foot & (over < reach);
    }
    if (reach > 0.f) scratch.point_foot[k] = foot_within_reach;
    // Written whether kept or not: a branch-free compaction.
    out.x[kept] = area.x[k], out.y[kept] = area.y[k], out.z[kept] = z[k];
    kept += !foot;
  }
  return kept;
}

// Step 5 for one area, right after its fit and heights: a point is ground when it lies within the
// distance threshold above the area's plane, not deeper below it than max_depth_below_m, and
// (column check) not at the foot of a vertical structure: a wall's or a tyre's lowest returns lie
// within the threshold of the ground too, but in their column the next return above the threshold
// follows closely. A vertical structure's returns share their projection, and so their area: the
// columns are gathered per area, on a grid covering the bins the area's points span (a few thousand
// cells, in the thread's cache), never across areas. Writes the labels of the area's entries.
PLANE_GROUND_VECTOR_CLONES
void label_area(const AreaContext& ctx, const PointColumns& area, const CellBox& box,
                bool check_columns, float gap_per_metre, AreaScratch& scratch) {
  const PlaneFitParams& prm = ctx.params;
  // Indexed from the area's first position.
  const auto n = static_cast<std::uint32_t>(area.size);
  const float* heights = scratch.plane_height.data();
  const float threshold = prm.distance_threshold_m, depth = -prm.max_depth_below_m;
  if (scratch.point_label.size() < n) scratch.point_label.resize(n);
  std::uint8_t* point_label = scratch.point_label.data();
  // Without a height in any column, every column's floor is infinite: the check passes.
  if (!check_columns) {
    for (std::uint32_t k = 0; k < n; ++k)
      point_label[k] = (heights[k] < threshold) & (heights[k] > depth);
    return;
  }
  const std::size_t size = box.size();
  if (scratch.column_floor.size() < size) scratch.column_floor.resize(size);
  float* floor = scratch.column_floor.data();
  constexpr float kNone = std::numeric_limits<float>::infinity();
  std::fill(floor, floor + size, kNone);
  const std::uint32_t* local = scratch.point_cell.data();
  // The lowest height above the threshold (and under the cap) in each column. Neighbouring
  // entries often share a column, so one pass in order would wait on each update's store before
  // the next load; the area's four quarters are taken in turn instead (a minimum in any order is
  // the same; docs/ARCHITECTURE.md, "Measured choices").
  // Each point's contribution first, as a vector loop: in the scatter the compiler turned the
  // select into branches, mispredicted wherever ground and non-ground points alternate.
  const float cap = prm.column_cap_m;
  if (scratch.point_floor.size() < n) scratch.point_floor.resize(n);
  float* __restrict floor_candidate = scratch.point_floor.data();
  for (std::uint32_t k = 0; k < n; ++k) {
    const float height = heights[k];
    const bool counts = (height >= threshold) & (height < cap);  // false for NaN
    floor_candidate[k] = counts ? height : kNone;
  }
  auto lower_floor = [&](std::uint32_t k) {
    float& lowest = floor[local[k]];
    lowest = std::min(lowest, floor_candidate[k]);
  };
  const std::uint32_t quarter = n / 4;
  for (std::uint32_t k = 0; k < quarter; ++k)
    lower_floor(k), lower_floor(quarter + k), lower_floor(2 * quarter + k),
        lower_floor(3 * quarter + k);
  for (std::uint32_t k = 4 * quarter; k < n; ++k) lower_floor(k);
  // On a sparse scan a candidate's column spans its cell and ctx.column_window_bins azimuth bins
  // on either side (within the area's box): the least floor over them, a row at a time.
  const std::uint32_t window = std::min(ctx.column_window_bins, box.width - 1);
  if (window > 0) {
    if (scratch.window_floor.size() < size) scratch.window_floor.resize(size);
    float* wide = scratch.window_floor.data();
    const std::uint32_t rows = box.rows;
    for (std::uint32_t bin = 0; bin < box.width; ++bin) {
      const std::uint32_t first = bin > window ? bin - window : 0;
      const std::uint32_t last = std::min(box.width - 1, bin + window);
      float* out = wide + static_cast<std::size_t>(bin) * rows;
      std::copy_n(floor + static_cast<std::size_t>(first) * rows, rows, out);
      for (std::uint32_t other = first + 1; other <= last; ++other) {
        const float* in = floor + static_cast<std::size_t>(other) * rows;
        for (std::uint32_t row = 0; row < rows; ++row) out[row] = std::min(out[row], in[row]);
      }
    }
    floor = wide;
  }
  // The lowest non-ground return of the column right above the candidate: a surface rising from
  // it (a wall, a tyre), not an overhang with a gap beneath (a car body, a canopy). The gap a
  // rising surface leaves grows with range: successive beams hit it range x beam spacing apart.
  // Only here: an area without a column grid needs no gaps.
  // In three loops: each point's column floor (loads only), its label (a vector loop), the labels
  // written to the area's entries; one loop doing all three ran a point at a time.
  const float *x = area.x, *y = area.y;
  const float min_gap = prm.column_gap_m;
  float* column_floor = scratch.point_floor.data();  // the candidates' values are spent
  for (std::uint32_t k = 0; k < n; ++k) column_floor[k] = floor[local[k]];
  for (std::uint32_t k = 0; k < n; ++k) {
    const float height = heights[k];
    const float gap = std::max(min_gap, gap_per_metre * std::sqrt(x[k] * x[k] + y[k] * y[k]));
    point_label[k] = (height < threshold) & (height > depth) & (column_floor[k] - height >= gap);
  }
}

void unfooted_labels(std::uint32_t n, AreaScratch& scratch) {
  std::uint8_t* label = scratch.point_label.data();
  const std::uint8_t* foot = scratch.point_foot.data();
  for (std::uint32_t k = 0; k < n; ++k) label[k] &= static_cast<std::uint8_t>(foot[k] ^ 1u);
}

// An area's labels written to its entries: labels[entries[k]] = point_label[k]. Scans come beam
// by beam, so an area's entries run in consecutive numbers (KITTI: 20 on average, many longer);
// where 8 of them do, their labels go in one 8-byte store rather than 8 byte stores.
void scatter_labels(const std::uint32_t* entries, const std::uint8_t* point_label, std::uint32_t n,
                    std::uint8_t* labels) {
  std::uint32_t k = 0;
  for (; k + 8 <= n; k += 8) {
    if (entries[k + 7] - entries[k] == 7) {  // ascending and distinct, so consecutive
      std::memcpy(labels + entries[k], point_label + k, 8);
    } else {
      for (std::uint32_t j = k; j < k + 8; ++j) labels[entries[j]] = point_label[j];
    }
  }
  for (; k < n; ++k) labels[entries[k]] = point_label[k];
}

}  // namespace plane_ground::detail
