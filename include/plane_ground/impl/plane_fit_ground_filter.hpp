/// @file impl/plane_fit_ground_filter.hpp
/// @brief Template definitions of PlaneFitGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>
#include <plane_ground/impl/ground_filter_base.hpp>  // PCL's definitions for a custom PointT

namespace plane_ground {

template <typename PointT>
PlaneFitGroundFilter<PointT>::PlaneFitGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices, "PlaneFitGroundFilter") {}

template <typename PointT>
PlaneFitGroundFilter<PointT>::PlaneFitGroundFilter(const PlaneFitParams& params,
                                                   bool extract_removed_indices)
    : PlaneFitGroundFilter(extract_removed_indices) {
  this->setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::labelEntries(const PointView& points,
                                                const pcl::Indices& entries,
                                                SegmentationResult& result) {
  // PCL's own 0..n-1 list when the caller set no indices: the core then reads the cloud in order
  // and skips checking every index (same labels).
  const IndexSpan span = this->fake_indices_ ? IndexSpan{} : detail::span_of(entries);
  const pcl::PointCloud<PointT>& cloud = *this->input_;
  const Eigen::Vector3f origin = cloud.sensor_origin_.template head<3>();
  const Eigen::Matrix3f orientation = cloud.sensor_orientation_.toRotationMatrix();
  // PCL's defaults (origin 0, identity orientation) mean "not set".
  const bool cloud_pose_set =
      use_cloud_pose_ && (!origin.isZero(0.f) || !orientation.isIdentity(1e-6f));
  if (cloud_pose_set) {
    segment_ground(points, span, this->params_, SensorPose::from(orientation, origin), workspace_,
                   result);
  } else {
    segment_ground(points, span, this->params_, workspace_, result);
  }
  report_warnings(result.diagnosis);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::report_warnings(const ScanDiagnosis& diagnosis) {
  if (diagnosis.ok()) return;
  const auto now = std::chrono::steady_clock::now();
  const std::vector<ScanWarning>& kinds = all_scan_warnings();
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (!diagnosis.has(kinds[k])) continue;
    const double since = std::chrono::duration<double>(now - last_warned_[k]).count();
    if (warned_once_[k] && since < warning_interval_s_) {
      ++suppressed_[k];
      continue;
    }
    const std::string message = warning_message(diagnosis, kinds[k]);
    if (suppressed_[k] > 0) {
      PCL_WARN(
          "[plane_ground::%s] %s (and %u more scans with this warning since the last report)\n",
          this->getClassName().c_str(), message.c_str(), suppressed_[k]);
    } else {
      PCL_WARN("[plane_ground::%s] %s\n", this->getClassName().c_str(), message.c_str());
    }
    warned_once_[k] = true;
    last_warned_[k] = now;
    suppressed_[k] = 0;
  }
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_PlaneFitGroundFilter(T) \
  template class plane_ground::PlaneFitGroundFilter<T>;
