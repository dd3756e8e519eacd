/// @file plane_fit_ground_filter.h
/// @brief PlaneFitGroundFilter: the plane-fitting ground segmentation as a drop-in PCL filter.
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pcl/point_types.h>

#include <plane_ground/ground_filter_base.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_params.h>

namespace plane_ground {

/// Ground segmentation by plane fitting per area (Wang et al. 2023; see PAPER.md): `filter()` keeps
/// the ground points, `setNegative(true)` keeps the non-ground (obstacle) points. Works on
/// `*indices_` when setIndices() was called, fills the removed indices when constructed with
/// `extract_removed_indices = true`, and keeps the cloud organized with setKeepOrganized(true).
/// Non-finite points are never ground.
///
/// @code
///   plane_ground::PlaneFitGroundFilter<pcl::PointXYZ> filter;
///   filter.setInputCloud(cloud);
///   pcl::PointCloud<pcl::PointXYZ> ground;
///   filter.filter(ground);                     // ground points
///   filter.setNegative(true);
///   filter.filter(obstacles);                  // everything else
/// @endcode
template <typename PointT>
class PlaneFitGroundFilter : public GroundFilterBase<PointT, PlaneFitParams> {
  using Base = GroundFilterBase<PointT, PlaneFitParams>;

 public:
  using Ptr = std::shared_ptr<PlaneFitGroundFilter<PointT>>;
  using ConstPtr = std::shared_ptr<const PlaneFitGroundFilter<PointT>>;

  /// @param extract_removed_indices keep the indices that filter() removes (getRemovedIndices())
  explicit PlaneFitGroundFilter(bool extract_removed_indices = false);
  /// @throws std::invalid_argument if `params` is invalid (validate())
  explicit PlaneFitGroundFilter(const PlaneFitParams& params, bool extract_removed_indices = false);

  // setParams / getParams, setSensorHeight, setDistanceThreshold, setNumberOfThreads: see
  // GroundFilterBase. getPlanes(): every area's plane from the last filter() call, in area id
  // order (normal, d, centroid, eigenvalues, point counts, status: fitted, borrowed, or why
  // rejected). getResult(): per-entry labels in `*indices_` order, planes, reference normal, beam
  // spacing.

  /// The area grid the last call used (to map getPlanes() entries to rings and sectors).
  const AreaGrid& getAreaGrid() const { return workspace_.grid; }

 protected:
  void segment(const PointView& points, const pcl::Indices& entries,
               SegmentationResult& result) override;

 private:
  Workspace workspace_;
};

}  // namespace plane_ground

#ifdef PLANE_GROUND_NO_PRECOMPILE
#include <plane_ground/impl/plane_fit_ground_filter.hpp>
#else
#include <plane_ground/impl/instantiate.h>
namespace plane_ground {
PLANE_GROUND_EXTERN_FILTER(PlaneFitGroundFilter)
}  // namespace plane_ground
#endif
