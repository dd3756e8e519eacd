/// @file core.h
/// @brief The library plane_ground::core, without PCL: the method on a view of any point array
/// (ground_segmenter.h), the GPF baselines' core (gpf_segmenter.h), their parameters, areas and
/// planes.
#pragma once

#include <plane_ground/area_grid.h>
#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>
