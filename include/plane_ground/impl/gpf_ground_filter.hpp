/// @file impl/gpf_ground_filter.hpp
/// @brief Template definitions of GpfGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <exception>

#include <pcl/console/print.h>

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>

namespace plane_ground {

template <typename PointT>
GpfGroundFilter<PointT>::GpfGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices) {
  filter_name_ = "GpfGroundFilter";
}

template <typename PointT>
GpfGroundFilter<PointT>::GpfGroundFilter(const GpfParams& params, bool extract_removed_indices)
    : GpfGroundFilter(extract_removed_indices) {
  setParams(params);
}

template <typename PointT>
void GpfGroundFilter<PointT>::setParams(const GpfParams& params) {
  params.validate();
  params_ = params;
}

template <typename PointT>
void GpfGroundFilter<PointT>::setSensorHeight(float height_m) {
  GpfParams params = params_;
  params.sensor_height_m = height_m;
  setParams(params);
}

template <typename PointT>
void GpfGroundFilter<PointT>::setDistanceThreshold(float distance_m) {
  GpfParams params = params_;
  params.distance_threshold_m = distance_m;
  setParams(params);
}

template <typename PointT>
void GpfGroundFilter<PointT>::setNumberOfThreads(int threads) {
  GpfParams params = params_;
  params.num_threads = threads;
  setParams(params);
}

template <typename PointT>
void GpfGroundFilter<PointT>::applyFilter(pcl::Indices& indices) {
  try {
    segment_ground_gpf(detail::view_of(*input_), detail::span_of(*indices_), params_, workspace_,
                       result_);
  } catch (const std::exception& error) {
    result_ = SegmentationResult{};
    detail::fail_filter(getClassName(), error.what(), input_->size(), this->keep_organized_,
                        indices, *removed_indices_);
    return;
  }
  detail::split_indices(*indices_, result_.ground, negative_, extract_removed_indices_, indices,
                        *removed_indices_);
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_GpfGroundFilter(T) template class plane_ground::GpfGroundFilter<T>;
