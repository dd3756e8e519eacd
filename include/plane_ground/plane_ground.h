/// @file plane_ground.h
/// @brief Umbrella header: every public class and function of plane_ground.
#pragma once

#include <plane_ground/area_grid.h>
#include <plane_ground/baseline_params.h>
#include <plane_ground/bev.h>
#include <plane_ground/cloud_io.h>
#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/io.h>
#include <plane_ground/metrics.h>
#include <plane_ground/params_yaml.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>
#include <plane_ground/ransac_ground_filter.h>
