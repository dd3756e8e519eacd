/// @file impl/plane_fit_ground_filter.hpp
/// @brief Template definitions of PlaneFitGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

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
    : Base(extract_removed_indices, "PlaneFitGroundFilter") {}

template <typename PointT>
PlaneFitGroundFilter<PointT>::PlaneFitGroundFilter(const PlaneFitParams& params,
                                                   bool extract_removed_indices)
    : PlaneFitGroundFilter(extract_removed_indices) {
  this->setParams(params);
}

template <typename PointT>
void PlaneFitGroundFilter<PointT>::segment(const PointView& points, const pcl::Indices& entries,
                                           SegmentationResult& result) {
  // PCL's own 0..n-1 list when the caller set no indices: the core then reads the cloud in order
  // and skips checking every index (same labels).
  const IndexSpan span = this->fake_indices_ ? IndexSpan{} : detail::span_of(entries);
  segment_ground(points, span, this->params_, workspace_, result);
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_PlaneFitGroundFilter(T) \
  template class plane_ground::PlaneFitGroundFilter<T>;
