// Internal: steps 2-4 (src/core/area_fit.cpp): one area's fitting points screened by the ground
// already found and their lowest points' height, its plane fitted iteratively and screened by
// its normal and its step from the neighbour; and the scan's ground prior for the first ring.
// Not installed.
#pragma once

#include <cstdint>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane.h>
#include <plane_ground/point_view.h>

#include "area_context.h"
#include "core_support.h"
#include "workspace.h"

namespace plane_ground::detail {

/// The plane an area inherits when it cannot (or may not) use its own fit: `prior`, with
/// `status` and the area's point count.
Plane borrowed(const Plane& prior, AreaStatus status, std::uint32_t area_points);

/// Steps 2-4 for one area: screen the fitting points, fit iteratively, screen the normal and the
/// step. `prior` is the ground already found: the nearer neighbour's plane (or the scan's ground
/// prior for the first ring). With `allow_lower_ground` (the area pass; not the ground prior's
/// sectors, whose planes start every ring's chain) an area with too few fitting points near the
/// prior may take lower ground (PlaneFitParams::enable_lower_ground). Pure: returns the area's
/// plane, touches only `scratch`.
Plane fit_area(const AreaContext& ctx, const PointColumns& area, const Plane& prior,
               AreaScratch& scratch, bool allow_lower_ground = false);

/// The scan's ground prior for the first ring: a plane fitted to the lowest points all around the
/// sensor in the first ring (z = -ground height when none is found). Where its fit holds under
/// kCrowdedFirstRing of the first ring's points (vehicles crowd the sensor) and `scan_up` is given
/// (the mount estimate's ground normal, in the working frame), the plane takes that normal through
/// its own height under the sensor. The same plane on any number of threads.
Plane estimate_ground_prior(const AreaContext& ctx, const AreaGrid& grid, const PointView& cloud,
                            const EntryMap& map, WorkspaceData& ws, int threads,
                            const Eigen::Vector3f* scan_up = nullptr);

/// The share of the first ring's points under which its ground is too little to set the prior's
/// tilt (see estimate_ground_prior()).
constexpr float kCrowdedFirstRing = 0.3f;

}  // namespace plane_ground::detail
