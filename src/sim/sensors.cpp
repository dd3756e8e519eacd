// Built-in sensor models (published elevation tables where known, approximations otherwise; the
// header says which) and SensorModel::validate().
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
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

void append(std::vector<float>& out, std::initializer_list<float> elevations_deg) {
  out.insert(out.end(), elevations_deg.begin(), elevations_deg.end());
}

void fail(const std::string& what) {
  throw std::invalid_argument("plane_ground::sim::SensorModel: " + what);
}

// A scan's ray count must fit Scan::width (uint32) with room to spare.
constexpr double kMaxPatternRays = 2147483648.0;  // 2^31

// The pattern's firings in one scan, before rounding.
double pattern_rays(const SensorModel& s) {
  return static_cast<double>(s.points_per_second) * static_cast<double>(s.frame_time_s);
}

void validate_spinning(const SensorModel& s) {
  if (s.beam_elevations_deg.empty()) fail("beam_elevations_deg is empty");
  for (float e : s.beam_elevations_deg)
    if (!std::isfinite(e) || e < -90.f || e > 90.f)
      fail("beam_elevations_deg holds " + std::to_string(e) + ", outside [-90, 90]");
  if (s.azimuth_steps < 1)
    fail("azimuth_steps must be >= 1, got " + std::to_string(s.azimuth_steps));
}

void validate_pattern(const SensorModel& s) {
  if (s.organized) fail("organized must be false for a non-repetitive pattern (it has no grid)");
  if (!(std::isfinite(s.points_per_second) && s.points_per_second > 0.f))
    fail("points_per_second must be > 0 (finite), got " + std::to_string(s.points_per_second));
  if (!(std::isfinite(s.frame_time_s) && s.frame_time_s > 0.f))
    fail("frame_time_s must be > 0 (finite), got " + std::to_string(s.frame_time_s));
  const double rays = std::round(pattern_rays(s));
  if (rays < 1.0) fail("points_per_second * frame_time_s must give at least one ray");
  if (rays > kMaxPatternRays) fail("points_per_second * frame_time_s gives more than 2^31 rays");
  if (!(std::isfinite(s.frame_start_s) && s.frame_start_s >= 0.0))
    fail("frame_start_s must be >= 0 (finite), got " + std::to_string(s.frame_start_s));
  // The firing index n = round(frame_start_s * points_per_second) + k must stay exact in a double.
  if (s.frame_start_s * s.points_per_second + rays > 9.0e15)
    fail("frame_start_s is too far into the pattern (its firing index exceeds 2^53)");
  if (!(std::isfinite(s.elevation_min_deg) && s.elevation_min_deg >= -90.f))
    fail("elevation_min_deg must be >= -90, got " + std::to_string(s.elevation_min_deg));
  if (!(std::isfinite(s.elevation_max_deg) && s.elevation_max_deg <= 90.f))
    fail("elevation_max_deg must be <= 90, got " + std::to_string(s.elevation_max_deg));
  if (!(s.elevation_min_deg < s.elevation_max_deg))
    fail("elevation_min_deg must be < elevation_max_deg");
  if (s.pattern == ScanPattern::kRosette && s.horizontal_fov_deg > 180.f)
    fail("horizontal_fov_deg must be <= 180 for a rosette (a forward field), got " +
         std::to_string(s.horizontal_fov_deg));
}

}  // namespace

void SensorModel::validate() const {
  switch (pattern) {
    case ScanPattern::kSpinning:
      validate_spinning(*this);
      break;
    case ScanPattern::kRosette:
    case ScanPattern::kMid360:
      validate_pattern(*this);
      break;
    default:
      fail("pattern is not a ScanPattern value");
  }
  if (!(std::isfinite(horizontal_fov_deg) && horizontal_fov_deg > 0.f &&
        horizontal_fov_deg <= 360.f))
    fail("horizontal_fov_deg must be in (0, 360], got " + std::to_string(horizontal_fov_deg));
  if (!(std::isfinite(min_range_m) && std::isfinite(max_range_m) && min_range_m >= 0.f &&
        min_range_m < max_range_m))
    fail("min_range_m / max_range_m must satisfy 0 <= min < max (finite)");
  if (!(std::isfinite(range_noise_m) && range_noise_m >= 0.f)) fail("range_noise_m must be >= 0");
  if (!(dropout_probability >= 0.f && dropout_probability < 1.f))
    fail("dropout_probability must be in [0, 1)");
}

std::size_t SensorModel::ray_count() const {
  if (pattern == ScanPattern::kSpinning)
    return beam_elevations_deg.size() * static_cast<std::size_t>(std::max(azimuth_steps, 0));
  const double rays = std::round(pattern_rays(*this));
  return rays >= 1.0 && rays <= kMaxPatternRays ? static_cast<std::size_t>(rays) : 0;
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
  } else if (name == "vlp32c") {
    // VLP-32C: Velodyne's elevation table, top down; 1/3 deg steps from +1.667 to -4 deg, where a
    // car-mounted sensor looks at the road 20-100 m ahead.
    append(s.beam_elevations_deg, {15.f, 10.333f, 7.f, 4.667f, 3.333f, 2.333f, 1.667f, 1.333f});
    append(s.beam_elevations_deg, {1.f, 0.667f, 0.333f, 0.f, -0.333f, -0.667f, -1.f, -1.333f});
    append(s.beam_elevations_deg, {-1.667f, -2.f, -2.333f, -2.667f, -3.f, -3.333f, -3.667f, -4.f});
    append(s.beam_elevations_deg,
           {-4.667f, -5.333f, -6.148f, -7.254f, -8.843f, -11.31f, -15.639f, -25.f});
    s.azimuth_steps = 1800;  // 0.2 deg at 10 Hz
    s.min_range_m = 1.f;
    s.max_range_m = 120.f;  // datasheet 200 m
    s.range_noise_m = 0.015f;
    s.dropout_probability = 0.02f;
  } else if (name == "os64") {
    linspace(s.beam_elevations_deg, 22.5, -22.5, 64);  // OS1-64 rev 6: 45 deg uniform
    s.azimuth_steps = 1024;                            // the 1024 x 10 mode
    s.min_range_m = 0.3f;
    s.max_range_m = 120.f;
    s.range_noise_m = 0.01f;
    s.dropout_probability = 0.02f;
    s.organized = true;
  } else if (name == "os0_128") {
    linspace(s.beam_elevations_deg, 45.0, -45.0, 128);  // OS0-128 rev 6: 90 deg uniform
    s.azimuth_steps = 2048;
    s.min_range_m = 0.3f;
    s.max_range_m = 50.f;  // the OS0 is the short-range model
    s.range_noise_m = 0.015f;
    s.dropout_probability = 0.02f;
    s.organized = true;
  } else if (name == "pandar64") {
    // Pandar64: sparse above, a dense 1/6 deg band from +2 to -6 deg around the horizon, 1 deg
    // steps below it, then two far-down beams (rounded from Hesai's table; 5 + 49 + 8 + 2 = 64).
    append(s.beam_elevations_deg, {15.f, 11.f, 8.f, 5.f, 3.f});
    linspace(s.beam_elevations_deg, 2.0, -6.0, 49);
    linspace(s.beam_elevations_deg, -7.0, -14.0, 8);
    append(s.beam_elevations_deg, {-19.f, -25.f});
    s.azimuth_steps = 1800;  // 0.2 deg at 10 Hz
    s.min_range_m = 0.3f;
    s.max_range_m = 120.f;  // datasheet 200 m
    s.range_noise_m = 0.02f;
    s.dropout_probability = 0.02f;
  } else if (name == "xt32") {
    linspace(s.beam_elevations_deg, 15.0, -16.0, 32);  // PandarXT-32: 1 deg uniform
    s.azimuth_steps = 2000;                            // 0.18 deg at 10 Hz
    s.min_range_m = 0.05f;
    s.max_range_m = 120.f;
    s.range_noise_m = 0.01f;
    s.dropout_probability = 0.02f;
  } else if (name == "helios32") {
    // RS-Helios-5515, approximated: dense near the horizon, coarse far down (the wide field is for
    // the ground near a low robot or a car's flanks): 5 + 2 + 9 + 6 + 10 = 32 beams.
    linspace(s.beam_elevations_deg, 15.0, 7.0, 5);      // 2 deg
    append(s.beam_elevations_deg, {5.5f, 4.f});         // 1.5 deg
    linspace(s.beam_elevations_deg, 2.667, -8.0, 9);    // 1.33 deg
    linspace(s.beam_elevations_deg, -10.0, -20.0, 6);   // 2 deg
    linspace(s.beam_elevations_deg, -23.5, -55.0, 10);  // 3.5 deg
    s.azimuth_steps = 1800;                             // 0.2 deg at 10 Hz
    s.min_range_m = 0.2f;
    s.max_range_m = 110.f;
    s.range_noise_m = 0.02f;
    s.dropout_probability = 0.02f;
  } else if (name == "avia") {
    s.pattern = ScanPattern::kRosette;
    s.horizontal_fov_deg = 70.4f;
    s.elevation_min_deg = -38.6f;
    s.elevation_max_deg = 38.6f;
    s.points_per_second = 240000.f;  // single return
    s.min_range_m = 1.f;
    s.max_range_m = 190.f;
    s.range_noise_m = 0.02f;
    s.dropout_probability = 0.02f;
  } else if (name == "mid360") {
    s.pattern = ScanPattern::kMid360;
    s.horizontal_fov_deg = 360.f;
    s.elevation_min_deg = -7.f;
    s.elevation_max_deg = 52.f;
    s.points_per_second = 200000.f;
    s.min_range_m = 0.1f;
    s.max_range_m = 70.f;
    s.range_noise_m = 0.02f;
    s.dropout_probability = 0.02f;
  } else {
    std::string known;
    for (const std::string& n : sensor_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("plane_ground::sim::sensor_model: unknown sensor '" + name +
                                "' (known: " + known + ")");
  }
  return s;
}

std::vector<std::string> sensor_names() {
  return {"hdl64",   "hdl32",    "vlp16", "os128",    "vlp32c", "os64",
          "os0_128", "pandar64", "xt32",  "helios32", "avia",   "mid360"};
}

}  // namespace plane_ground::sim
