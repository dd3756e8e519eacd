/// @file impl/plane_fit_ground_filter.hpp
/// @brief Template definitions of PlaneFitGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <exception>

#include <pcl/console/print.h>
// PCL precompiles PCLBase and FilterIndices only for its own point types (unless
// PCL_NO_PRECOMPILE): their definitions are needed here so that a custom PointT links by including
// this header alone.
#include <pcl/filters/impl/filter_indices.hpp>
#include <pcl/impl/pcl_base.hpp>

#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>

namespace plane_ground {

template <typename PointT>
PlaneFitGroundFilter<PointT>::PlaneFitGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices) {
  filter_name_ = "PlaneFitGroundFilter";
}

template <typename PointT>
PlaneFitGroundFilter<PointT>::PlaneFitGroundFilter(const PlaneFitParams& params,
                                                   bool extract_removed_indices)
    : PlaneFitGroundFilter(extract_removed_indices) {
  setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::setParams(const PlaneFitParams& params) {
  params.validate();
  params_ = params;
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::setSensorHeight(float height_m) {
  PlaneFitParams params = params_;
  params.sensor_height_m = height_m;
  setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::setDistanceThreshold(float distance_m) {
  PlaneFitParams params = params_;
  params.distance_threshold_m = distance_m;
  setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::setNumberOfThreads(int threads) {
  PlaneFitParams params = params_;
  params.num_threads = threads;
  setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::applyFilter(pcl::Indices& indices) {
  try {
    segment_ground(detail::view_of(*input_), detail::span_of(*indices_), params_, workspace_,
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

#define PLANE_GROUND_INSTANTIATE_PlaneFitGroundFilter(T) \
  template class plane_ground::PlaneFitGroundFilter<T>;
