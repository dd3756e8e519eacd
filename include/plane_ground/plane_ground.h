/// @file plane_ground.h
/// @brief The ground segmentation: the PCL-free core (core.h) and the PCL filters (filters.h).
/// Files and evaluation are apart, in io.h (plane_ground::io) and eval.h (plane_ground::eval).
#pragma once

#include <plane_ground/core.h>
#include <plane_ground/filters.h>
