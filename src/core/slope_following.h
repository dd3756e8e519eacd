// Internal: slope following (src/core/slope_following.cpp), step 5's last part: ground rising or
// falling steadily away from its area's plane followed along the column grid's azimuth bins.
// Not installed.
#pragma once

#include <cstdint>
#include <utility>

#include "area_context.h"
#include "classify.h"
#include "polar_pass.h"
#include "workspace.h"

namespace plane_ground::detail {

/// The azimuth bins of the column grid whose centres lie in sector `sector` of a ring of
/// `sectors`: [first, end). Every bin has exactly one owner per ring, whatever the layout.
std::pair<std::uint32_t, std::uint32_t> owned_azimuth_bins(std::uint32_t sector,
                                                           std::uint32_t sectors,
                                                           std::uint32_t azimuth_bins);

/// Slope following for one area after label_area(): adds to scratch.point_label the points of
/// cells that continue the ground along their bin, from the nearer ring's fronts `front_in`; the
/// owned bins' fronts into `front_out`.
void follow_slopes(const AreaContext& ctx, const PointColumns& area, const CellBox& box,
                   const ColumnGrid& columns, std::pair<std::uint32_t, std::uint32_t> owned,
                   float gap_per_metre, const SlopeFront* front_in, SlopeFront* front_out,
                   AreaScratch& scratch);

}  // namespace plane_ground::detail
