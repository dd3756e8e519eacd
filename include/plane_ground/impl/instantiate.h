/// @file impl/instantiate.h
/// @brief The point types every plane_ground filter is precompiled for (docs/ARCHITECTURE.md,
/// "Instantiation"), as one list shared by the filters' `extern template` declarations.
#pragma once

#include <pcl/point_types.h>

/// Declares `Filter<T>` as explicitly instantiated in the library (src/*.cpp) for the common PCL
/// point types, so including a filter's header does not compile its templates again. Also used
/// for the PCL class templates that PCL's own libraries instantiate for these types
/// (impl/ransac_ground_filter.hpp).
#define PLANE_GROUND_EXTERN_FILTER(Filter)            \
  extern template class Filter<pcl::PointXYZ>;        \
  extern template class Filter<pcl::PointXYZI>;       \
  extern template class Filter<pcl::PointXYZRGB>;     \
  extern template class Filter<pcl::PointXYZRGBA>;    \
  extern template class Filter<pcl::PointXYZL>;       \
  extern template class Filter<pcl::PointXYZINormal>; \
  extern template class Filter<pcl::PointNormal>;

/// Explicitly instantiates `Filter<T>` for the same point types (in the filter's src/*.cpp).
#define PLANE_GROUND_INSTANTIATE_FILTER(Filter) \
  template class Filter<pcl::PointXYZ>;         \
  template class Filter<pcl::PointXYZI>;        \
  template class Filter<pcl::PointXYZRGB>;      \
  template class Filter<pcl::PointXYZRGBA>;     \
  template class Filter<pcl::PointXYZL>;        \
  template class Filter<pcl::PointXYZINormal>;  \
  template class Filter<pcl::PointNormal>;
