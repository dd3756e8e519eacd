#include <plane_ground/baseline_params.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace plane_ground {

namespace {
void require(bool ok, const char* type, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string(type) + "." + field + " " + rule);
}
bool finite_positive(float v) {
  return std::isfinite(v) && v > 0.f;
}
bool finite_non_negative(float v) {
  return std::isfinite(v) && v >= 0.f;
}
}  // namespace

void RansacParams::validate() const {
  constexpr const char* kType = "RansacParams";
  require(finite_positive(sensor_height_m), kType, "sensor_height_m", "must be finite and > 0");
  require(finite_positive(distance_threshold_m), kType, "distance_threshold_m",
          "must be finite and > 0");
  // PCL's perpendicular-plane model ignores the axis when the eps angle is 0, so 0 would silently
  // allow walls; 90 degrees and beyond say nothing at all.
  require(std::isfinite(max_angle_deg) && max_angle_deg > 0.f && max_angle_deg < 90.f, kType,
          "max_angle_deg", "must be in (0, 90) degrees");
  require(max_iterations >= 1, kType, "max_iterations", "must be >= 1");
  require(num_threads >= 0, kType, "num_threads", "must be >= 0 (0 = all cores)");
}

void GpfParams::validate() const {
  constexpr const char* kType = "GpfParams";
  require(finite_positive(sensor_height_m), kType, "sensor_height_m", "must be finite and > 0");
  require(lowest_point_count >= 1, kType, "lowest_point_count", "must be >= 1");
  require(finite_non_negative(seed_height_margin_m), kType, "seed_height_margin_m",
          "must be finite and >= 0");
  require(finite_positive(distance_threshold_m), kType, "distance_threshold_m",
          "must be finite and > 0");
  require(iterations >= 1 && iterations <= 100, kType, "iterations", "must be in [1, 100]");
  require(segments_along_x >= 1 && segments_along_x <= 10000, kType, "segments_along_x",
          "must be in [1, 10000]");
  layout.validate("GpfParams.layout");
  require(num_threads >= 0, kType, "num_threads", "must be >= 0 (0 = all cores)");
}

}  // namespace plane_ground
