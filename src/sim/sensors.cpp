// Built-in sensor models (published elevation tables where known, uniform spacing otherwise).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "plane_ground/sim/simulator.h"

namespace plane_ground::sim {
namespace {

// n beams evenly spaced from top to bottom (degrees), appended to out.
void linspace(std::vector<float>& out, double top, double bottom, int n) {
  for (int i = 0; i < n; ++i)
    out.push_back(static_cast<float>(n == 1 ? top : top + (bottom - top) * i / (n - 1)));
}

void fail(const std::string& what) {
  throw std::invalid_argument("plane_ground::sim::SensorModel: " + what);
}

}  // namespace

void SensorModel::validate() const {
  if (beam_elevations_deg.empty()) fail("beam_elevations_deg is empty");
  for (float e : beam_elevations_deg)
    if (!std::isfinite(e) || e < -90.f || e > 90.f)
      fail("beam_elevations_deg holds " + std::to_string(e) + ", outside [-90, 90]");
  if (azimuth_steps < 1) fail("azimuth_steps must be >= 1, got " + std::to_string(azimuth_steps));
  if (!(std::isfinite(min_range_m) && std::isfinite(max_range_m) && min_range_m >= 0.f &&
        min_range_m < max_range_m))
    fail("min_range_m / max_range_m must satisfy 0 <= min < max (finite)");
  if (!(std::isfinite(range_noise_m) && range_noise_m >= 0.f)) fail("range_noise_m must be >= 0");
  if (!(dropout_probability >= 0.f && dropout_probability < 1.f))
    fail("dropout_probability must be in [0, 1)");
}

SensorModel sensor_model(const std::string& name) {
  SensorModel s;
  s.name = name;
  if (name == "hdl64") {
    // HDL-64E S2 (KITTI): an upper block of 32 lasers at ~1/3 deg, a lower block of 32 at ~1/2 deg.
    linspace(s.beam_elevations_deg, 2.0, -8.33, 32);
    linspace(s.beam_elevations_deg, -8.83, -24.8, 32);
    s.azimuth_steps = 2000;
    s.min_range_m = 0.9f;
    s.max_range_m = 120.f;
    s.range_noise_m = 0.015f;
    s.dropout_probability = 0.03f;
  } else if (name == "hdl32") {
    linspace(s.beam_elevations_deg, 10.67, -30.67, 32);  // HDL-32E: 1.33 deg spacing
    s.azimuth_steps = 1080;
    s.min_range_m = 0.5f;
    s.max_range_m = 100.f;
    s.range_noise_m = 0.02f;
    s.dropout_probability = 0.03f;
  } else if (name == "vlp16") {
    linspace(s.beam_elevations_deg, 15.0, -15.0, 16);  // VLP-16: 2 deg spacing
    s.azimuth_steps = 1800;                            // 0.2 deg at 10 Hz
    s.min_range_m = 0.5f;
    s.max_range_m = 100.f;
    s.range_noise_m = 0.015f;
    s.dropout_probability = 0.02f;
  } else if (name == "os128") {
    linspace(s.beam_elevations_deg, 22.5, -22.5, 128);  // OS1-128 rev 6: 45 deg uniform
    s.azimuth_steps = 2048;
    s.min_range_m = 0.3f;
    s.max_range_m = 120.f;
    s.range_noise_m = 0.01f;
    s.dropout_probability = 0.02f;
    s.organized = true;
  } else {
    throw std::invalid_argument("plane_ground::sim::sensor_model: unknown sensor '" + name +
                                "' (known: hdl64, hdl32, vlp16, os128)");
  }
  return s;
}

std::vector<std::string> sensor_names() {
  return {"hdl64", "hdl32", "vlp16", "os128"};
}

}  // namespace plane_ground::sim
