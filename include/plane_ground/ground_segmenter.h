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
};

/// Per-thread buffers of the area fits: the area's candidate fitting points as columns. The
/// buffers only grow (`count` says how much is in use), so steady state allocates nothing.
struct AreaScratch {
  std::vector<float> x, y, z;  ///< coordinates (m)
  std::vector<float> height;   ///< height above the predicted ground (m)
  std::vector<float> lowest;   ///< copy of `height` for the lowest-point selection
  std::size_t count = 0;       ///< candidates in use
  /// Makes room for n candidates (keeps what is there).
  void reserve_points(std::size_t n) {
    if (x.size() < n) x.resize(n), y.resize(n), z.resize(n), height.resize(n), lowest.resize(n);
  }
};

/// Reusable buffers. A Workspace kept across calls makes the steady state allocation-free: after
/// the first scan, a scan of the same size and layout allocates nothing. Not shareable between
/// concurrent calls.
struct Workspace {
  AreaGrid grid;
  AreaLayout grid_layout;  ///< the layout `grid` was built from (rebuilt when it changes)
  bool grid_valid = false;
  std::vector<std::uint32_t> area_ids;  ///< per entry
  AreaGroups groups;
  std::vector<AreaScratch> scratch;         ///< per-thread buffers of the area fits
  std::vector<float> ranges;                ///< per entry: projection distance (m)
  std::vector<float> heights;               ///< per entry: height above its area's plane (m)
  std::vector<std::uint32_t> column_of;     ///< per entry: column cell of the vertical check
  std::vector<float> column_floor;          ///< per column cell: lowest non-ground height (m)
  std::vector<std::uint32_t> column_stamp;  ///< per column cell: generation of column_floor
  std::uint32_t column_generation = 0;      ///< bumped every scan (lazy reset of the cells)
  std::vector<float> elevation_histogram;   ///< beam spacing estimate
  std::vector<std::uint32_t> prior_sample;  ///< first-ring entries the ground prior is fitted to
};

/// Segments ground (DESIGN.md "The method", steps 1-5).
/// @param points  the cloud, metres, sensor frame, z up
/// @param indices entries to segment (nullptr data = every point); duplicates are segmented as
/// often
///                as they appear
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
