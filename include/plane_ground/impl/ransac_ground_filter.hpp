/// @file impl/ransac_ground_filter.hpp
/// @brief Template definitions of RansacGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <plane_ground/ransac_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>
#include <plane_ground/impl/ground_filter_base.hpp>  // PCL's definitions for a custom PointT

namespace plane_ground {

template <typename PointT>
RansacGroundFilter<PointT>::RansacGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices, "RansacGroundFilter") {}

template <typename PointT>
RansacGroundFilter<PointT>::RansacGroundFilter(const RansacParams& params,
                                               bool extract_removed_indices)
    : RansacGroundFilter(extract_removed_indices) {
  this->setParams(params);
}

template <typename PointT>
void RansacGroundFilter<PointT>::labelEntries(const PointView& points, const pcl::Indices& entries,
                                              SegmentationResult& result) {
  segment_ground_ransac(points, detail::span_of(entries), this->params_, workspace_, result);
  plane_ = result.planes.front();
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_RansacGroundFilter(T) \
  template class plane_ground::RansacGroundFilter<T>;
