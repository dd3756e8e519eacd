#include <plane_ground/plane_fit_params.h>

#include <cmath>
#include <stdexcept>

namespace plane_ground {

namespace {
void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("PlaneFitParams.") + field + " " + rule);
}
bool finite_positive(float v) {
  return std::isfinite(v) && v > 0.f;
}
bool finite_non_negative(float v) {
  return std::isfinite(v) && v >= 0.f;
}
}  // namespace

void PlaneFitParams::validate() const {
  // Any finite height: 0 or below for a cloud whose origin is on or under the ground.
  require(std::isfinite(sensor_height_m), "sensor_height_m", "must be finite");
  for (const float v : {sensor_pose.x_m, sensor_pose.y_m, sensor_pose.z_m, sensor_pose.roll_deg,
                        sensor_pose.pitch_deg, sensor_pose.yaw_deg})
    require(std::isfinite(v), "sensor_pose", "must hold finite numbers");
  require(
      mount_estimation == MountEstimation::kEstimate || mount_estimation == MountEstimation::kFixed,
      "mount_estimation", "must be estimate or fixed");
  require(finite_positive(mount_height_tolerance_m), "mount_height_tolerance_m",
          "must be finite and > 0");
  require(std::isfinite(mount_level_tilt_deg) && mount_level_tilt_deg >= 0.f &&
              mount_level_tilt_deg <= 180.f,
          "mount_level_tilt_deg", "must be in [0, 180] degrees");
  layout.validate("PlaneFitParams.layout");
  require(lowest_point_count >= 1, "lowest_point_count", "must be >= 1");
  require(finite_non_negative(seed_height_margin_m), "seed_height_margin_m",
          "must be finite and >= 0");
  require(finite_positive(prediction_margin_m), "prediction_margin_m", "must be finite and > 0");
  require(finite_positive(reflection_depth_m), "reflection_depth_m", "must be finite and > 0");
  require(min_fit_points >= 3, "min_fit_points", "must be >= 3 (a plane needs three points)");
  require(min_height_fit_points >= 1 && min_height_fit_points <= min_fit_points,
          "min_height_fit_points", "must be in [1, min_fit_points] (min_fit_points = off)");
  require(finite_non_negative(min_fit_spread_m), "min_fit_spread_m", "must be finite and >= 0");
  require(fit_iterations >= 1 && fit_iterations <= 100, "fit_iterations", "must be in [1, 100]");
  require(std::isfinite(max_normal_angle_deg) && max_normal_angle_deg > 0.f &&
              max_normal_angle_deg < 90.f,
          "max_normal_angle_deg", "must be in (0, 90) degrees");
  require(finite_positive(max_height_step_m), "max_height_step_m", "must be finite and > 0");
  require(finite_positive(distance_threshold_m), "distance_threshold_m", "must be finite and > 0");
  require(finite_non_negative(max_depth_below_m), "max_depth_below_m", "must be finite and >= 0");
  require(std::isfinite(column_azimuth_deg) && column_azimuth_deg >= 0.01f &&
              column_azimuth_deg <= 360.f,
          "column_azimuth_deg", "must be in [0.01, 360] degrees");
  require(std::isfinite(column_radial_m) && column_radial_m >= 0.01f, "column_radial_m",
          "must be finite and >= 0.01 m");
  require(finite_positive(column_gap_m), "column_gap_m", "must be finite and > 0");
  require(std::isfinite(max_slope_deg) && max_slope_deg >= 0.f && max_slope_deg <= 80.f,
          "max_slope_deg", "must be in [0, 80] degrees");
  require(finite_non_negative(column_gap_beams), "column_gap_beams", "must be finite and >= 0");
  require(std::isfinite(beam_spacing_deg) && beam_spacing_deg >= 0.f && beam_spacing_deg < 45.f,
          "beam_spacing_deg", "must be in [0, 45) degrees (0 = estimate)");
  require(finite_positive(column_cap_m), "column_cap_m", "must be finite and > 0");
  require(std::isfinite(sparse_foot_reach_m) && sparse_foot_reach_m >= 0.f, "sparse_foot_reach_m",
          "must be finite and >= 0 (0 = off)");
  require(std::isfinite(sparse_surface_m) && sparse_surface_m >= 0.f && sparse_surface_m <= 0.8f,
          "sparse_surface_m", "must be in [0, 0.8] m (0 = off)");
  require(static_cast<double>(360.f / column_azimuth_deg) *
                  (static_cast<double>(layout.max_range_m()) / column_radial_m) <=
              5e7,
          "column_radial_m", "with column_azimuth_deg asks for more than 5e7 column cells");
  require(num_threads >= 0, "num_threads", "must be >= 0 (0 = all cores)");
}

AreaLayout PlaneFitParams::effective_layout() const {
  if (enable_area_division) return layout;
  AreaLayout single;
  single.min_range_m = layout.min_range_m;
  single.zones = {{layout.max_range_m(), 1, 1}};
  return single;
}

}  // namespace plane_ground
