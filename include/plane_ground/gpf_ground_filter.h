/// @file gpf_ground_filter.h
/// @brief GpfGroundFilter: the GPF (Zermas et al. 2017) and R-GPF (ERASOR) baselines of
/// docs/ARCHITECTURE.md Table 1 as a drop-in PCL filter.
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pcl/point_types.h>

#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_filter_base.h>

namespace plane_ground {

/// Ground Plane Fitting: per segment along x (GPF) or per area of a polar grid (R-GPF, with
/// GpfParams::regionwise), seeds from the lowest-point representative and an iterative plane fit;
/// ground = within distance_threshold_m of the region's plane (see GpfParams,
/// segment_ground_gpf()).
///
/// Same contract as PlaneFitGroundFilter: `filter()` keeps the ground points, `setNegative(true)`
/// the others; `*indices_` is honoured, removed indices are filled when constructed with
/// `extract_removed_indices = true`, setKeepOrganized(true) works; non-finite points are never
/// ground; segment() gives both sides from one segmentation.
///
/// @code
///   plane_ground::GpfParams params;
///   params.regionwise = true;  // R-GPF
///   plane_ground::GpfGroundFilter<pcl::PointXYZ> filter(params);
///   filter.setInputCloud(cloud);
///   pcl::Indices ground, obstacles;
///   filter.segment(ground, obstacles);
/// @endcode
///
/// Point types: precompiled for the common PCL types (impl/instantiate.h). For another one with
/// x, y, z as consecutive floats, e.g. your own registered with POINT_CLOUD_REGISTER_POINT_STRUCT,
/// include <plane_ground/impl/gpf_ground_filter.hpp> where you use the filter (no
/// PCL_NO_PRECOMPILE needed); see GroundFilterBase.
template <typename PointT>
class GpfGroundFilter : public GroundFilterBase<PointT, GpfParams> {
  using Base = GroundFilterBase<PointT, GpfParams>;

 public:
  using Ptr = std::shared_ptr<GpfGroundFilter<PointT>>;
  using ConstPtr = std::shared_ptr<const GpfGroundFilter<PointT>>;

  /// @param extract_removed_indices keep the indices that filter() removes (getRemovedIndices())
  explicit GpfGroundFilter(bool extract_removed_indices = false);
  /// @throws std::invalid_argument if `params` is invalid (validate())
  explicit GpfGroundFilter(const GpfParams& params, bool extract_removed_indices = false);

  // setParams / getParams, setSensorHeight, setDistanceThreshold, setNumberOfThreads: see
  // GroundFilterBase. segment(), getLabels(): see GroundFilterBase. getPlanes(): every region's
  // plane from the last filter() or segment() call, segments along x in x order (GPF) or areas in
  // AreaGrid id order (R-GPF).

  /// The area grid the last R-GPF call used (empty for GPF).
  const AreaGrid& getAreaGrid() const { return workspace_.grid(); }

 protected:
  void labelEntries(const PointView& points, const pcl::Indices& entries,
                    SegmentationResult& result) override;

 private:
  GpfWorkspace workspace_;
};

}  // namespace plane_ground

#ifdef PLANE_GROUND_NO_PRECOMPILE
#include <plane_ground/impl/gpf_ground_filter.hpp>
#else
#include <plane_ground/impl/instantiate.h>
namespace plane_ground {
PLANE_GROUND_EXTERN_FILTER(GpfGroundFilter)
}  // namespace plane_ground
#endif
