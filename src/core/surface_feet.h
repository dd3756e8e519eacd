// Internal: a sparse scan's feet found by horizontal distance (src/core/surface_feet.cpp), with
// sparse_surface_m > 0: the fits' screening, the labels' feet and slope following's check, each
// against the surfaces over the area's points rather than the column grid. Not installed.
#pragma once

#include <cstdint>

#include "area_context.h"
#include "workspace.h"

namespace plane_ground::detail {

/// The area's points sorted by 1 m cell, into scratch.surface_order / surface_key, for the searches
/// below.
void sort_for_surfaces(const PointColumns& area, AreaScratch& scratch);

/// A sparse scan's fitting points: the area's points less those with a return at least
/// column_gap_m over them (and within the reach) within kFitClearance_m horizontally, copied into
/// `out` in order. Needs sort_for_surfaces(). Returns their number.
std::uint32_t points_clear_of_surfaces(const AreaContext& ctx, const PointColumns& area,
                                       AreaScratch& scratch, CoordinateColumns& out);

/// After label_area() without the column check (and area_heights()): a ground candidate is a foot,
/// not ground, when a return above the distance threshold (and within the reach over it) lies
/// within sparse_surface_m of it horizontally, or of the line through the two such returns nearest
/// to it within kSurfaceSpan_m. Needs sort_for_surfaces().
void unfoot_by_surfaces(const AreaContext& ctx, const PointColumns& area, AreaScratch& scratch);

/// After follow_slopes(): a point slope following made ground (scratch.point_label set where
/// `plane_label` was not) with a return at least column_gap_m over it (and within the reach)
/// within kFollowClearance_m horizontally is not ground. Needs sort_for_surfaces().
void unfollow_under_surfaces(const AreaContext& ctx, const PointColumns& area,
                             const std::uint8_t* plane_label, AreaScratch& scratch);

}  // namespace plane_ground::detail
