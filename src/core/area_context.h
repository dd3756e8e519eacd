// Internal: what the per-area steps (fit, classification, slope following) read about the scan.
// Not installed.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include <plane_ground/plane_fit_params.h>

namespace plane_ground::detail {

constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);

// Everything one area's fit needs to know, read-only.
struct AreaContext {
  const PlaneFitParams& params;
  const Eigen::Vector3f& reference_normal;
  float min_range_m;
  float max_range_m;
  float ground_height_m;  // the sensor's height above the ground in use: the prior or the estimate
  float rise_per_metre;   // slope following's steepest rise: tan(max_slope_deg), once per scan
  // The column check's window: a candidate's column is its cell and this many azimuth bins on
  // either side (0 unless a beam's successive returns lie two columns apart or more).
  std::uint32_t column_window_bins = 0;
};

}  // namespace plane_ground::detail
