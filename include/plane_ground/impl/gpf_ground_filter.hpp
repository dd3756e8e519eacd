/// @file impl/gpf_ground_filter.hpp
/// @brief Template definitions of GpfGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>
#include <plane_ground/impl/ground_filter_base.hpp>  // PCL's definitions for a custom PointT

namespace plane_ground {

template <typename PointT>
GpfGroundFilter<PointT>::GpfGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices, "GpfGroundFilter") {}

template <typename PointT>
GpfGroundFilter<PointT>::GpfGroundFilter(const GpfParams& params, bool extract_removed_indices)
    : GpfGroundFilter(extract_removed_indices) {
  this->setParams(params);
}

template <typename PointT>
void GpfGroundFilter<PointT>::labelEntries(const PointView& points, const pcl::Indices& entries,
                                           SegmentationResult& result) {
  segment_ground_gpf(points, detail::span_of(entries), this->params_, workspace_, result);
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_GpfGroundFilter(T) template class plane_ground::GpfGroundFilter<T>;
