/// @file impl/ground_filter_base.hpp
/// @brief The PCL template definitions behind GroundFilterBase, for a point type that PCL did not
/// precompile. Every filter's impl/*.hpp includes this header, so that including the filter's
/// impl header alone is enough for a custom point type.
#pragma once

// PCL compiles PCLBase and FilterIndices only for its own point types (unless PCL_NO_PRECOMPILE);
// for any other PointT, GroundFilterBase<PointT> needs their definitions in the including file.
#include <pcl/filters/impl/filter_indices.hpp>
#include <pcl/impl/pcl_base.hpp>

#include <plane_ground/ground_filter_base.h>
