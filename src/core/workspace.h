// Internal: the buffers a Workspace holds (segment_ground()'s data layout). Not installed: the
// public header declares Workspace opaque, so that none of this is API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/point_view.h>
#include <plane_ground/ransac_segmenter.h>

#include "area_groups.h"

namespace plane_ground::detail {

/// Points as three coordinate arrays (metres) that only grow: `resize()` keeps the capacity, so
/// reusing one allocates nothing once it has held the largest scan.
struct CoordinateColumns {
  std::vector<float> x, y, z;
  void resize(std::size_t n) {
    if (x.size() < n) x.resize(n), y.resize(n), z.resize(n);
  }
  /// Points first .. first + n - 1 as PointColumns (no copy).
  PointColumns view(std::size_t first, std::size_t n) const {
    return {x.data() + first, y.data() + first, z.data() + first, n};
  }
};

/// Per-thread buffers of the area fits: the area's candidate fitting points as columns. The
/// buffers only grow, so steady state allocates nothing.
struct AreaScratch {
  std::vector<float> x, y, z;  ///< coordinates (m)
  std::vector<float> height;   ///< height above the predicted ground (m)
  std::vector<float> lowest;   ///< the lowest-point selection's candidates
  CoordinateColumns area;      ///< the area's points, gathered from the cloud (m; threads > 1), or
                               ///< a first-ring sector's sample for the ground prior
  CoordinateColumns fit_points;          ///< a sparse scan's area: its points clear of feet (m)
  std::vector<float> cell_lowest;        ///< points_clear_of_feet(): per cell, its lowest z (m)
  std::vector<float> cell_next_up;       ///< ... and its lowest z column_gap_m over that (m)
  std::vector<std::uint8_t> point_foot;  ///< points_clear_of_feet(): per point of the area, 1 for
                                         ///< a foot within sparse_foot_reach_m; with
                                         ///< sparse_surface_m, points_clear_of_surfaces(): 1 for
                                         ///< a point left out of the fit
  std::vector<float> plane_height;       ///< the area's points' heights above its plane (m)
  std::vector<std::pair<std::uint64_t, std::uint32_t>> surface_entries;  ///< sort_for_surfaces():
                                                                         ///< (cell and z, index)
  std::vector<std::uint32_t> surface_order;  ///< ... then the area's points by cell
  std::vector<std::uint32_t> surface_key;    ///< ... and their cells in that order
  std::vector<float> surface_z;              ///< ... and their z (m)
  std::vector<std::uint32_t> surface_next;   ///< ... and where each one's cell ends
  std::vector<std::uint8_t> surface_mark;    ///< ... and whether its cell holds a return over
                                             ///< the distance threshold
  std::vector<std::uint8_t> plane_label;     ///< with sparse_surface_m: the labels before slope
                                             ///< following
  std::vector<float> column_floor;  ///< the area's column grid: lowest height above the threshold
  std::vector<float> window_floor;  ///< column_floor's least over each cell's azimuth window (m)
  std::vector<std::uint32_t> point_cell;  ///< per point of the area: its cell in the area's grid
  std::vector<float> point_floor;         ///< per point of the area: its floor candidate, then
                                          ///< its column's floor (m; label_area())
  std::vector<std::uint8_t> point_label;  ///< per point of the area: its label
  std::vector<float> cell_low_top;   ///< slope following: per cell of the area, its lowest z and
                                     ///< minus its highest (m; -inf: plane ground), side by side
  std::vector<float> cell_limit;     ///< slope following: highest z followed per cell (m)
  std::vector<float> slope_point_z;  ///< slope following: per point, its pair for its cell (m)
  std::vector<std::int32_t> bin_last_filled;  ///< slope following: per bin of the area, its last
                                              ///< row with returns (-1: none)
  std::vector<std::uint8_t> cell_bits;        ///< slope following: cells with returns, followable
  /// Makes room for n candidates (keeps what is there).
  void reserve_points(std::size_t n) {
    if (x.size() < n) x.resize(n), y.resize(n), z.resize(n), height.resize(n), lowest.resize(n);
  }
};

/// Slope following's state along one azimuth bin of the column grid: the last cell followed and
/// the last cell labelled ground by its area's plane (range and lowest z, m). NaN ranges: none.
struct SlopeFront {
  float range_m = std::numeric_limits<float>::quiet_NaN();
  float z_m = 0.f;
  float anchor_range_m = std::numeric_limits<float>::quiet_NaN();
  float anchor_z_m = 0.f;
  bool valid() const { return range_m == range_m; }
};

/// Reusable buffers. A Workspace kept across calls makes the steady state allocation-free: after
/// the first scan, a scan of the same size and layout allocates nothing. Not shareable between
/// concurrent calls.
///
/// The pipeline's data layout: a counting sort groups the entries by area, and an area's points
/// end up side by side in columns, where every pass over the area (fits, classification) reads
/// them contiguously: copied in area order by the sort on one thread (area_points), gathered by
/// each area's fit into its thread's AreaScratch on several.
struct WorkspaceData {
  AreaGrid grid;
  AreaLayout grid_layout;  ///< the layout `grid` was built from (rebuilt when it changes)
  bool grid_valid = false;
  std::vector<std::uint32_t> area_ids;   ///< per entry: area id, or AreaGrid::kNoArea
  std::vector<std::uint32_t> column_of;  ///< per entry: column cell of the vertical check
  AreaGroups groups;                     ///< entries by area (`groups.entries`: area order)
  /// Per area: the nearer ring's area at its centre azimuth (kNoArea in the first ring).
  std::vector<std::uint32_t> nearer_neighbour;
  std::vector<std::uint32_t> area_column;  ///< per position in area order: column cell (range
                                           ///< bin << 16 | azimuth bin)
  /// Per position in area order, on one thread (m): several gather per area instead.
  CoordinateColumns area_points;
  std::vector<AreaScratch> scratch;                  ///< per-thread buffers of the area fits
  std::vector<std::uint32_t> elevation_histogram;    ///< beam spacing estimate (a row per thread)
  std::vector<CovarianceAccumulator> prior_inliers;  ///< per first-ring sector: its inliers' sums
  CoordinateColumns mount_points;       ///< the mount estimate's sample, sensor frame (m)
  std::size_t mount_sample_size = 0;    ///< its points (those in range)
  std::size_t mount_sample_stride = 1;  ///< one entry of every this many was sampled
  CoordinateColumns elevation_sample;   ///< the beam spacing's sample, sensor frame (m)
  std::size_t elevation_sample_size = 0;
  std::vector<SlopeFront> slope_fronts;  ///< slope following: per ring and azimuth bin
  std::vector<float> frame_points;  ///< per entry, its point in the working frame (3 floats, m),
                                    ///< when the cloud is not in a level sensor frame
};

/// What a GpfWorkspace holds: segment_ground_gpf()'s buffers. Kept across calls, the steady state
/// allocates nothing (a scan of the same size and layout reuses every buffer). Not shareable
/// between concurrent calls.
struct GpfWorkspaceData {
  AreaGrid grid;           ///< R-GPF's areas (empty for GPF)
  AreaLayout grid_layout;  ///< the layout `grid` was built from (rebuilt when it changes)
  bool grid_valid = false;
  std::vector<std::uint32_t> region_ids;    ///< per entry: segment (GPF) or area (R-GPF)
  AreaGroups groups;                        ///< entries grouped by region
  std::vector<std::vector<float>> scratch;  ///< per-thread heights for the lowest-point selection
};

/// What a RansacWorkspace holds: segment_ground_ransac()'s buffers. Kept across calls, a scan of
/// the same size allocates nothing. Not shareable between concurrent calls.
struct RansacWorkspaceData {
  CoordinateColumns candidates;         ///< the candidates' coordinates, in entry order (m)
  std::vector<std::uint32_t> shuffled;  ///< the sampler's permutation of candidate positions
};

}  // namespace plane_ground::detail
