/// @file plane_fit_ground_filter.h
/// @brief PlaneFitGroundFilter: the plane-fitting ground segmentation as a drop-in PCL filter.
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <pcl/point_types.h>

#include <plane_ground/ground_filter_base.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_params.h>

namespace plane_ground {

/// Ground segmentation by plane fitting per area (Wang et al. 2023; see docs/ARCHITECTURE.md):
/// `filter()` keeps the ground points, `setNegative(true)` keeps the non-ground (obstacle) points.
/// Works on `*indices_` when setIndices() was called, fills the removed indices when constructed
/// with `extract_removed_indices = true`, and keeps the cloud organized with
/// setKeepOrganized(true). Non-finite points, and points at exactly (0, 0, 0) (a driver's padding
/// for a missing return), are never ground. segment() gives the ground and the
/// non-ground indices from one segmentation.
///
/// @code
///   plane_ground::PlaneFitGroundFilter<pcl::PointXYZ> filter;
///   filter.setInputCloud(cloud);
///   pcl::PointCloud<pcl::PointXYZ> ground;
///   filter.filter(ground);                     // ground points only
///
///   pcl::Indices ground_indices, obstacle_indices;
///   filter.segment(ground_indices, obstacle_indices);  // both sides, one segmentation
/// @endcode
///
/// Point types: precompiled for the common PCL types (impl/instantiate.h). For another one with
/// x, y, z as consecutive floats, e.g. your own registered with POINT_CLOUD_REGISTER_POINT_STRUCT,
/// include <plane_ground/impl/plane_fit_ground_filter.hpp> where you use the filter (no
/// PCL_NO_PRECOMPILE needed); see GroundFilterBase.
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
  // GroundFilterBase. segment(), getLabels(): see GroundFilterBase. getPlanes(): every area's
  // plane from the last filter() or segment() call, in area id order (normal, d, centroid,
  // eigenvalues, point counts, status: fitted, borrowed, or why rejected). getResult(): per-entry
  // labels in `*indices_` order, planes, reference normal, beam spacing.

  /// The area grid the last call used (to map getPlanes() entries to rings and sectors).
  const AreaGrid& getAreaGrid() const { return workspace_.grid(); }

  /// The last call's diagnosis: area counts, the ground height and tilt estimated from the scan
  /// against the configured ones, the beam spacing used, the ground fraction and the warnings.
  /// Each warning is also reported through PCL_WARN, at most once per warning kind every
  /// setWarningInterval() seconds (a 10 Hz stream does not flood the log).
  const ScanDiagnosis& getDiagnostics() const { return this->result_.diagnosis; }

  /// Take the sensor's pose from the input cloud's `sensor_origin_` and `sensor_orientation_`
  /// (a PCD file's VIEWPOINT) whenever they are not the identity (default true); the parameters'
  /// sensor_pose is used otherwise.
  void setUseCloudSensorPose(bool use) { use_cloud_pose_ = use; }
  bool getUseCloudSensorPose() const { return use_cloud_pose_; }

  /// Least time between two PCL_WARN messages of one warning kind (seconds, default 10; 0 reports
  /// every scan's warnings). Warnings are always in getDiagnostics().
  void setWarningInterval(double seconds) { warning_interval_s_ = seconds; }
  double getWarningInterval() const { return warning_interval_s_; }

 protected:
  void labelEntries(const PointView& points, const pcl::Indices& entries,
                    SegmentationResult& result) override;

 private:
  // PCL_WARN for the last result's warnings, rate-limited per kind.
  void report_warnings(const ScanDiagnosis& diagnosis);

  Workspace workspace_;
  bool use_cloud_pose_ = true;
  double warning_interval_s_ = 10.0;
  std::array<std::chrono::steady_clock::time_point, kScanWarningKinds> last_warned_{};
  std::array<bool, kScanWarningKinds> warned_once_{};
  std::array<std::uint32_t, kScanWarningKinds> suppressed_{};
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
