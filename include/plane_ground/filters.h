/// @file filters.h
/// @brief The library plane_ground::pcl: the method and its two baselines as PCL filters
/// (pcl::FilterIndices), for the point types PCL precompiles; a custom point type includes the
/// filter's impl/*.hpp too.
#pragma once

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>
