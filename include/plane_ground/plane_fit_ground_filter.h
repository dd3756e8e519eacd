/// @file plane_fit_ground_filter.h
/// @brief PlaneFitGroundFilter: the plane-fitting ground segmentation as a drop-in PCL filter.
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <pcl/filters/filter_indices.h>
#include <pcl/point_types.h>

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
class PlaneFitGroundFilter : public pcl::FilterIndices<PointT> {
 protected:
  using Base = pcl::FilterIndices<PointT>;
  using typename Base::PointCloud;

 public:
  using Ptr = std::shared_ptr<PlaneFitGroundFilter<PointT>>;
  using ConstPtr = std::shared_ptr<const PlaneFitGroundFilter<PointT>>;

  /// @param extract_removed_indices keep the indices that filter() removes (getRemovedIndices())
  explicit PlaneFitGroundFilter(bool extract_removed_indices = false);
  /// @throws std::invalid_argument if `params` is invalid (validate())
  explicit PlaneFitGroundFilter(const PlaneFitParams& params, bool extract_removed_indices = false);

  /// Replaces every parameter. @throws std::invalid_argument naming the bad field.
  void setParams(const PlaneFitParams& params);
  const PlaneFitParams& getParams() const { return params_; }

  /// Sensor height above the ground (metres). @throws std::invalid_argument unless finite and > 0.
  void setSensorHeight(float height_m);
  float getSensorHeight() const { return params_.sensor_height_m; }
  /// Classification distance above a plane (metres). @throws std::invalid_argument unless > 0.
  void setDistanceThreshold(float distance_m);
  float getDistanceThreshold() const { return params_.distance_threshold_m; }
  /// OpenMP threads (0 = all cores). @throws std::invalid_argument if negative.
  void setNumberOfThreads(int threads);
  int getNumberOfThreads() const { return params_.num_threads; }

  /// Every area's plane from the last filter() call, in area id order: normal, d, centroid,
  /// eigenvalues, point counts and status (fitted, borrowed, or why rejected). Empty before the
  /// first call or after a call that failed.
  const std::vector<Plane>& getPlanes() const { return result_.planes; }
  /// The whole result of the last call: per-entry ground labels (in `*indices_` order), planes,
  /// reference normal.
  const SegmentationResult& getResult() const { return result_; }
  /// The area grid the last call used (to map getPlanes() entries to rings and sectors).
  const AreaGrid& getAreaGrid() const { return workspace_.grid; }

 protected:
  using Base::applyFilter;  // keep PCL's applyFilter(PointCloud&), which handles keep-organized
  void applyFilter(pcl::Indices& indices) override;

  using Base::extract_removed_indices_;
  using Base::filter_name_;
  using Base::getClassName;
  using Base::indices_;
  using Base::input_;
  using Base::negative_;
  using Base::removed_indices_;

 private:
  PlaneFitParams params_;
  Workspace workspace_;
  SegmentationResult result_;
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
