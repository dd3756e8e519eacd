/// @file io.h
/// @brief plane_ground::io, the library plane_ground::io: scan and label files (io/scans.h), point
/// cloud files for PCL (io/clouds.h) and the methods' parameters as YAML (io/params_yaml.h).
#pragma once

#include <plane_ground/io/clouds.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/io/scans.h>
