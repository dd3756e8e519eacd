/// @file eval.h
/// @brief plane_ground::eval, the library plane_ground::eval: scores under the field's evaluation
/// rules (eval/metrics.h), bird's-eye pictures (eval/bev.h) and the mount perturbations
/// (eval/perturb.h).
#pragma once

#include <plane_ground/eval/bev.h>
#include <plane_ground/eval/metrics.h>
#include <plane_ground/eval/perturb.h>
