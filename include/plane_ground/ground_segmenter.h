/// @file ground_segmenter.h
/// @brief The PCL-free core of plane-fitting ground segmentation: points in, per-point labels and
/// per-area planes out.
///
/// Thread safety: segment_ground() reads its inputs and writes only the Workspace and Result it is
/// given: calls with different Workspace / Result objects may run concurrently.
#pragma once

#include <cstdint>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>

namespace plane_ground {

/// Output of segment_ground().
struct SegmentationResult {
  /// One label per entry (per index of the IndexSpan, or per point of the view when it has no
  /// data): 1 ground, 0 non-ground.
  std::vector<std::uint8_t> ground;
  /// One plane per area, in area id order (see AreaGrid): the plane used to classify its points and
  /// why (AreaStatus).
  std::vector<Plane> planes;
  /// The reference normal the normal screening used (unit).
  Eigen::Vector3f reference_normal{0.f, 0.f, 1.f};
  /// The beam spacing the column check used (degrees): the parameter, or the estimate from the
  /// scan.
  float beam_spacing_deg = 0.f;
  /// Entries whose coordinates were not finite (never ground).
  std::uint32_t non_finite_count = 0;
  /// Wall time of each step of the call (milliseconds): where the time goes, for profiling
  /// (plane_ground_bench reports it). The only part of a result that varies from call to call.
  struct StepTimes {
    double areas_ms = 0;  ///< step 1: polar conversion, area and column cell per point
    double sort_ms = 0;   ///< counting sort of the points into area order
    double beam_ms = 0;   ///< beam spacing from the elevation histogram (which the polar pass
                          ///< fills, in areas_ms)
    double prior_ms = 0;  ///< the first ring's ground prior
    double fits_ms = 0;   ///< steps 2-5 per area: screened, iterated fit; heights; column check;
                          ///< labels
  } step_ms;
};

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
  std::vector<float> plane_height;  ///< the area's points' heights above its plane (m)
  std::vector<float> column_floor;  ///< the area's column grid: lowest height above the threshold
  std::vector<std::uint32_t> point_cell;  ///< per point of the area: its cell in the area's grid
  std::vector<float> point_floor;         ///< per point of the area: its column's floor (m)
  std::vector<std::uint8_t> point_label;  ///< per point of the area: its label
  /// Makes room for n candidates (keeps what is there).
  void reserve_points(std::size_t n) {
    if (x.size() < n) x.resize(n), y.resize(n), z.resize(n), height.resize(n), lowest.resize(n);
  }
};

/// Reusable buffers. A Workspace kept across calls makes the steady state allocation-free: after
/// the first scan, a scan of the same size and layout allocates nothing. Not shareable between
/// concurrent calls.
///
/// The pipeline's data layout: a counting sort groups the entries by area, and an area's points
/// end up side by side in columns, where every pass over the area (fits, classification) reads
/// them contiguously: copied in area order by the sort on one thread (area_points), gathered by
/// each area's fit into its thread's AreaScratch on several.
struct Workspace {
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
};

/// Segments ground (DESIGN.md "The method", steps 1-5).
/// @param points  the cloud, metres, sensor frame, z up
/// @param indices entries to segment (nullptr data = every point); duplicates are segmented as
///                often as they appear
/// @param params  validated on entry
/// @param workspace reusable buffers
/// @param result  filled (resized to the entry count and the area count)
/// @throws std::invalid_argument for invalid params or an index outside [0, points.size())
void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    Workspace& workspace, SegmentationResult& result);

/// Convenience overload with a throw-away workspace.
SegmentationResult segment_ground(const PointView& points, const PlaneFitParams& params,
                                  IndexSpan indices = {});

}  // namespace plane_ground
