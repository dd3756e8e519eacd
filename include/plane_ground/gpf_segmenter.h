/// @file gpf_segmenter.h
/// @brief The PCL-free core of the GPF and R-GPF baselines (GpfParams): points in, per-point labels
/// and per-region planes out, in the same shape as segment_ground().
///
/// Thread safety: segment_ground_gpf() reads its inputs and writes only the Workspace and Result it
/// is given: calls with different Workspace / Result objects may run concurrently.
#pragma once

#include <cstdint>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/baseline_params.h>
#include <plane_ground/buffers.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/point_view.h>

namespace plane_ground {

namespace detail {
struct GpfWorkspaceData;  // src/core/workspace.h
}

/// Reusable buffers of segment_ground_gpf(), opaque. Kept across calls, the steady state allocates
/// nothing (a scan of the same size and layout reuses every buffer). Not shareable between
/// concurrent calls. Copies and moved-from objects start empty, like Workspace's.
class GpfWorkspace {
 public:
  /// The area grid the last call built from its parameters' layout (empty before the first
  /// call): maps the planes of a result to rings and sectors.
  const AreaGrid& grid() const;

  /// Internal: the buffers (src/core/workspace.h), created when missing.
  detail::GpfWorkspaceData& data() { return buffers_.data(); }

 private:
  detail::Buffers<detail::GpfWorkspaceData> buffers_;
};

/// Segments ground with GPF (Zermas et al. 2017, Algorithm 1), per segment along x, or with R-GPF
/// (`params.regionwise`), per area of `params.layout` (see GpfParams for the steps).
/// @param points  the cloud, metres, sensor frame, z up
/// @param indices entries to segment (nullptr data = every point); duplicates are segmented as
/// often
///                as they appear
/// @param params  validated on entry
/// @param workspace reusable buffers (the area grid is rebuilt only when the layout changes)
/// @param result  `ground` resized to the entry count (1 ground, 0 non-ground; non-finite entries
/// are
///                never ground); `planes` holds one plane per region: segments_along_x planes
///                ordered by x for GPF, one per area in AreaGrid id order for R-GPF. A region with
///                fewer than GpfParams::kMinRegionPoints usable points has status kEmpty and no
///                ground; `reference_normal` is +z.
/// @throws std::invalid_argument for invalid params or an index outside [0, points.size())
void segment_ground_gpf(const PointView& points, IndexSpan indices, const GpfParams& params,
                        GpfWorkspace& workspace, SegmentationResult& result);

/// Convenience overload with a throw-away workspace (the arguments in the order above).
SegmentationResult segment_ground_gpf(const PointView& points, IndexSpan indices,
                                      const GpfParams& params);
/// The same for every point of `points`.
SegmentationResult segment_ground_gpf(const PointView& points, const GpfParams& params);

}  // namespace plane_ground
