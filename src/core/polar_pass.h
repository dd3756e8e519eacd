// Internal: step 1, the polar pass (src/core/polar_pass.cpp): each entry's area and column cell,
// and the elevation histogram the beam spacing is read from. Not installed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>

#include "core_support.h"
#include "workspace.h"

namespace plane_ground::detail {

// Whether a point is a return: finite coordinates (|v| <= max finds NaN and infinity in one
// comparison per coordinate) and not exactly (0, 0, 0). Drivers pad organized clouds with the
// origin where a beam saw nothing (Ouster, RELLIS-3D), and near the ground's height, as the first
// ring's plane classifies it, it was ground (34,102 of an Ouster sample's 240,000 points).
// Branch-free, so the loops calling it vectorise.
inline bool is_return(float x, float y, float z) {
  constexpr float kMax = std::numeric_limits<float>::max();
  return (std::fabs(x) <= kMax) & (std::fabs(y) <= kMax) & (std::fabs(z) <= kMax) &
         !((x == 0.f) & (y == 0.f) & (z == 0.f));
}

// Column of a point for the vertical-structure check (step 5): a thin polar cell (azimuth x range),
// so that the points of one vertical surface seen by successive beams share it. A cell is kept as
// its range bin and azimuth bin packed in 16 bits each; the check runs area by area (label_area())
// on the bins the area's points span. Ranges beyond 65534 range bins (6.5 km at the default 0.2 m)
// share the last one.
struct ColumnGrid {
  std::uint32_t azimuth_bins, radial_bins;
  float radial_m;
  static ColumnGrid make(const PlaneFitParams& prm, float max_range_m) {
    // validate() keeps column_azimuth_deg >= 0.01: at most 36000 azimuth bins.
    const auto azimuth_bins = static_cast<std::uint32_t>(std::ceil(360.f / prm.column_azimuth_deg));
    const auto radial_bins = static_cast<std::uint32_t>(
        std::min(std::ceil(max_range_m / prm.column_radial_m) + 1.f, 65535.f));
    return {azimuth_bins, radial_bins, prm.column_radial_m};
  }
  /// The packed cell (range bin << 16 | azimuth bin) of a range (m, >= 0, finite or +infinity) and
  /// an azimuth in [0, 1) turns. Branch-free, so a loop over points vectorises. The range is
  /// clamped as a float: for a huge or infinite range the cast would be undefined.
  std::uint32_t cell(float range, float azimuth_turns) const {
    const auto radial =
        static_cast<std::int32_t>(std::min(range / radial_m, static_cast<float>(radial_bins - 1)));
    const auto azimuth =
        std::min(static_cast<std::int32_t>(azimuth_turns * static_cast<float>(azimuth_bins)),
                 static_cast<std::int32_t>(azimuth_bins - 1));
    return static_cast<std::uint32_t>(radial) << 16 | static_cast<std::uint32_t>(azimuth);
  }
};

// Step 1, block by block: the block's coordinates gathered into columns (whatever the cloud's point
// stride or index list), then each entry's area id (kNoArea for non-finite coordinates: never
// ground) and its column, from one polar conversion per point, as a vector loop over the block;
// the table lookups of the area follow from the block's ranges and azimuths. Only the ids are
// stored: the counting sort reads the cloud once more, which costs less memory traffic than a
// copy of every coordinate.
constexpr std::int64_t kBlock = 256;

// The elevation histogram the beam spacing is read from (estimate_beam_spacing()): 0.1-degree bins
// over -45 .. +45 degrees, filled from every `stride`-th entry (entry number a multiple of it).
// About kSamples entries are plenty, and the stride is odd: scans are often stored firing by
// firing, beams interleaved in groups of a power of two, and an even stride would see only every
// other beam (and double the spacing).
struct ElevationBins {
  static constexpr float kBinDeg = 0.1f, kLowestDeg = -45.f;
  static constexpr int kBins = 900;
  static constexpr std::size_t kSamples = 16384;
  static std::size_t stride(std::size_t entry_count) {
    return std::max<std::size_t>(1, entry_count / kSamples) | 1u;
  }
};

/// The elevations (degrees, seen from the origin) of points [0, n) of the columns x, y, z (m)
/// added to an ElevationBins histogram: those beyond 5 m, finite.
void add_elevations(const float* x, const float* y, const float* z, std::size_t n,
                    std::uint32_t* histogram);

/// Step 1 over every entry: ws.area_ids and ws.column_of; with `with_histogram`, the beam
/// spacing's elevation histogram into ws.elevation_histogram too (one row per thread, summed in
/// thread order: integers, exact). On one thread the entries' areas are counted into ws.groups
/// as well (AreaGroups::start_count(), add_to_count()). Returns whether they were: then
/// sort_into_areas() only finishes the count.
bool assign_areas(const PointView& points, const EntryMap& map, const AreaGrid& grid,
                  const ColumnGrid& columns, bool with_histogram, int threads, WorkspaceData& ws);

}  // namespace plane_ground::detail
