// Internal: step 1's second half, the entries sorted into areas (src/core/area_sort.cpp), and the
// gathering of an area's points from the cloud. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include <plane_ground/point_view.h>

#include "core_support.h"
#include "workspace.h"

namespace plane_ground::detail {

/// The entries grouped by area into ws.groups (a stable counting sort: ascending within an area),
/// with their columns into ws.area_column and, with `copy_points`, their coordinates into
/// ws.area_points, all in area order. The same order on any number of threads. After
/// assign_areas(); `counted`: what it returned (the entries' areas counted into ws.groups, on one
/// thread).
void sort_into_areas(const PointView& points, const EntryMap& map, std::uint32_t area_count,
                     bool counted, bool copy_points, int threads, WorkspaceData& ws);

/// The points of area positions begin, begin + stride, ... (< end) gathered from the cloud into
/// `out` (x, y, z columns, from `at` on). An area's entries ascend, so the reads run through the
/// cloud in order.
void gather_area(const PointView& points, const EntryMap& map, const std::uint32_t* entries,
                 std::uint32_t begin, std::uint32_t end, std::uint32_t stride,
                 CoordinateColumns& out, std::size_t at);

}  // namespace plane_ground::detail
