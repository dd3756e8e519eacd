/// @file core.h
/// @brief The library plane_ground::core, without PCL: the method on a view of any point array
/// (ground_segmenter.h), the GPF and RANSAC baselines' cores (gpf_segmenter.h,
/// ransac_segmenter.h), their parameters, areas and planes.
#pragma once

#include <plane_ground/area_grid.h>
#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>
#include <plane_ground/ransac_segmenter.h>
#include <plane_ground/sensor_presets.h>
