// Internal: step 5 (src/core/classify.cpp): an area's points labelled by their height above its
// plane, with the column check at the feet of vertical structures; the labels written to the
// area's entries. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include <plane_ground/plane.h>

#include "area_context.h"
#include "workspace.h"

namespace plane_ground::detail {

/// Each point's height above the area's plane (m; NaN when not classified) into
/// scratch.plane_height; returns how many count for the column check (at or above the distance
/// threshold, under the cap).
std::uint32_t area_heights(const AreaContext& ctx, const Plane& plane, const PointColumns& area,
                           AreaScratch& scratch);

// The column grid's cells an area's points span (its box of range bins x azimuth bins; areas never
// wrap around azimuth 0) and each point's cell in it, into scratch.point_cell: the column check and
// slope following both work on this box, a few thousand cells in the thread's cache. Cells are
// numbered azimuth bin by azimuth bin (column * rows + row), so that slope following walks each
// bin's cells in order through memory.
struct CellBox {
  std::uint32_t radial_min = 0, azimuth_min = 0, width = 0, rows = 0;
  std::size_t size() const { return static_cast<std::size_t>(rows) * width; }
};

/// The box of column cells an area's packed `cells` span, and each point's cell in it into
/// scratch.point_cell.
CellBox area_cells(const std::uint32_t* cells, std::uint32_t n, AreaScratch& scratch);

/// A sparse scan's fitting points (ctx.column_window_bins > 0): the area's points less the feet
/// of vertical structures (a point at its column's lowest level with a return at least
/// column_gap_m above it), copied into `out`. Needs area_cells(). Returns their number. With
/// sparse_foot_reach_m > 0, also flags into scratch.point_foot the feet whose return over them
/// lies within that reach.
std::uint32_t points_clear_of_feet(const AreaContext& ctx, const PointColumns& area,
                                   const CellBox& box, AreaScratch& scratch,
                                   CoordinateColumns& out);

/// Step 5 for one area, after area_heights() (and area_cells() with `check_columns`): each point's
/// label into scratch.point_label.
void label_area(const AreaContext& ctx, const PointColumns& area, const CellBox& box,
                bool check_columns, float gap_per_metre, AreaScratch& scratch);

/// On a sparse scan with sparse_foot_reach_m, after label_area(): the feet points_clear_of_feet()
/// flagged within that reach are not ground.
void unfooted_labels(std::uint32_t n, AreaScratch& scratch);

/// An area's labels written to its entries: labels[entries[k]] = point_label[k].
void scatter_labels(const std::uint32_t* entries, const std::uint8_t* point_label, std::uint32_t n,
                    std::uint8_t* labels);

}  // namespace plane_ground::detail
