/// @file ransac_segmenter.h
/// @brief The PCL-free core of the RANSAC baseline (RansacParams): points in, per-point labels and
/// the one ground plane out, in the same shape as segment_ground().
///
/// Thread safety: segment_ground_ransac() reads its inputs and writes only the RansacWorkspace and
/// Result it is given: calls with different RansacWorkspace / Result objects may run concurrently.
#pragma once

#include <plane_ground/baseline_params.h>
#include <plane_ground/buffers.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/point_view.h>

namespace plane_ground {

namespace detail {
struct RansacWorkspaceData;  // src/core/workspace.h
}

/// Reusable buffers of segment_ground_ransac(), opaque: the candidates' coordinates and the
/// sampler's permutation. Kept across calls, a scan of the same size allocates nothing. Not
/// shareable between concurrent calls. Copies and moved-from objects start empty.
class RansacWorkspace {
 public:
  /// Internal: the buffers (src/core/workspace.h), created when missing.
  detail::RansacWorkspaceData& data() { return buffers_.data(); }

 private:
  detail::Buffers<detail::RansacWorkspaceData> buffers_;
};

/// Segments ground with one RANSAC plane for the whole scan (RansacParams).
///
/// Candidates are the finite entries in the band RansacParams describes around z =
/// -sensor_height_m. The search is PCL's SACMODEL_PERPENDICULAR_PLANE with SAC_RANSAC and its
/// fixed seed, step for step: three candidates drawn by a partial shuffle driven by a Mersenne
/// Twister seeded with 12345, a sample kept when its points span a triangle, a plane counted only
/// when its normal is within max_angle_deg of +z, the inliers |n . p + d| < distance_threshold_m
/// counted, the trial count adapted to the best inlier share for 99% confidence and capped at
/// max_iterations. The best plane is refitted by least squares to its inliers (kept only when the
/// refit still satisfies the angle), and its inliers are selected again. Same scan, same plane, on
/// every run and for any num_threads (the inlier counts are integer sums).
///
/// @param points  the cloud, metres, sensor frame, z up
/// @param indices entries to segment (nullptr data = every point)
/// @param params  validated on entry
/// @param workspace reusable buffers
/// @param result  `ground` resized to the entry count (1 ground: within distance_threshold_m of the
///                plane, above or below it; non-finite entries are never ground); `planes` holds
///                the one plane: kFitted (fit_point_count = inliers, area_point_count =
///                candidates), kEmpty when no plane was found, kRejectedHeight when its height
///                under the sensor is more than RansacParams::kMaxHeightErrorM from
///                -sensor_height_m (then nothing is ground); `reference_normal` is +z.
/// @throws std::invalid_argument for invalid params or an index outside [0, points.size())
void segment_ground_ransac(const PointView& points, IndexSpan indices, const RansacParams& params,
                           RansacWorkspace& workspace, SegmentationResult& result);

/// Convenience overload with a throw-away workspace (the arguments in the order above).
SegmentationResult segment_ground_ransac(const PointView& points, IndexSpan indices,
                                         const RansacParams& params);
/// The same for every point of `points`.
SegmentationResult segment_ground_ransac(const PointView& points, const RansacParams& params);

}  // namespace plane_ground
