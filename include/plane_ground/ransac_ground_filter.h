/// @file ransac_ground_filter.h
/// @brief RansacGroundFilter: the RANSAC baseline (one ground plane per scan, docs/ARCHITECTURE.md
/// Table 1) as a drop-in PCL filter.
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pcl/point_types.h>

#include <plane_ground/baseline_params.h>
#include <plane_ground/ground_filter_base.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/ransac_segmenter.h>

namespace plane_ground {

/// One ground plane for the whole scan, found by RANSAC (segment_ground_ransac(): the steps and the
/// fixed-seed draws of PCL's SACSegmentation with SACMODEL_PERPENDICULAR_PLANE around +z, eps angle
/// max_angle_deg) among the candidate points of RansacParams (a height band around the expected
/// ground); a point is ground when its distance to that plane is below distance_threshold_m, above
/// or below it. Repeatable: the same plane on every run and for any thread count.
///
/// Same contract as PlaneFitGroundFilter: `filter()` keeps the ground points, `setNegative(true)`
/// the others; `*indices_` is honoured, removed indices are filled when constructed with
/// `extract_removed_indices = true`, setKeepOrganized(true) works; non-finite points are never
/// ground; segment() gives both sides from one segmentation. No plane found, or a plane further
/// than RansacParams::kMaxHeightErrorM from the expected ground height: nothing is ground
/// (getPlane().status says kEmpty or kRejectedHeight).
///
/// Point types: precompiled for the common PCL types (impl/instantiate.h). For another one with
/// x, y, z as consecutive floats, e.g. your own registered with POINT_CLOUD_REGISTER_POINT_STRUCT,
/// include <plane_ground/impl/ransac_ground_filter.hpp> where you use the filter (no
/// PCL_NO_PRECOMPILE needed); see GroundFilterBase.
template <typename PointT>
class RansacGroundFilter : public GroundFilterBase<PointT, RansacParams> {
  using Base = GroundFilterBase<PointT, RansacParams>;

 public:
  using Ptr = std::shared_ptr<RansacGroundFilter<PointT>>;
  using ConstPtr = std::shared_ptr<const RansacGroundFilter<PointT>>;

  /// @param extract_removed_indices keep the indices that filter() removes (getRemovedIndices())
  explicit RansacGroundFilter(bool extract_removed_indices = false);
  /// @throws std::invalid_argument if `params` is invalid (validate())
  explicit RansacGroundFilter(const RansacParams& params, bool extract_removed_indices = false);

  // setParams / getParams, setSensorHeight, setDistanceThreshold (inlier and classification
  // distance), setNumberOfThreads (the inlier counts and the classification), segment(),
  // getLabels(): see GroundFilterBase. getPlanes(): the plane as a one-area list.

  /// The ground plane of the last filter() or segment() call (status kFitted, or kEmpty /
  /// kRejectedHeight when no plane was accepted); fit_point_count = RANSAC inliers,
  /// area_point_count = candidates.
  const Plane& getPlane() const { return plane_; }

 protected:
  void labelEntries(const PointView& points, const pcl::Indices& entries,
                    SegmentationResult& result) override;
  void clearAfterFailure() override { plane_ = Plane{}; }

 private:
  RansacWorkspace workspace_;  ///< reused across calls
  Plane plane_;
};

}  // namespace plane_ground

#ifdef PLANE_GROUND_NO_PRECOMPILE
#include <plane_ground/impl/ransac_ground_filter.hpp>
#else
#include <plane_ground/impl/instantiate.h>
namespace plane_ground {
PLANE_GROUND_EXTERN_FILTER(RansacGroundFilter)
}  // namespace plane_ground
#endif
