// Shared by the test files: a portable seeded generator, a small simulated scan for the contract
// tests, and the path of the real scans. Every scene comes from the LiDAR simulator
// (plane_ground/sim/simulator.h): the project has one scene generator. Tests that include this
// file link plane_ground_sim.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <plane_ground/sim/simulator.h>

namespace plane_ground::test {

/// The folder of the real scans (ctest sets PLANE_GROUND_DATA_DIR), or an empty path when unset.
inline std::filesystem::path data_dir() {
  const char* env = std::getenv("PLANE_GROUND_DATA_DIR");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path();
}

/// The `.bin` scans of a sequence folder (`<dir>/velodyne/*.bin`), sorted by name (= frame order).
inline std::vector<std::filesystem::path> sorted_scans(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> scans;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "velodyne"))
    scans.push_back(entry.path());
  std::sort(scans.begin(), scans.end());
  return scans;
}

/// SplitMix64 with hand-rolled uniform / normal draws: unlike std::*_distribution, the same seed
/// gives the same numbers with every standard library, so the figures in the tests are portable.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t state_;
};

/// A packed x, y, z cloud with a truth flag per point (1 = ground).
struct TinyCloud {
  std::vector<float> xyz;
  std::vector<std::uint8_t> truth;
  std::size_t size() const { return truth.size(); }
  void add(double x, double y, double z, bool ground) {
    xyz.push_back(static_cast<float>(x));
    xyz.push_back(static_cast<float>(y));
    xyz.push_back(static_cast<float>(z));
    truth.push_back(ground ? 1 : 0);
  }
};

/// A small simulated scan (the project's one scene generator, plane_ground/sim/simulator.h): an
/// HDL-64 mounted ground_depth_m (metres) above a flat road, so the road lies at z =
/// -ground_depth_m in the sensor frame, with four 2 m x 2 m x 1.5 m boxes standing on it, seen to
/// 40 m. The azimuth steps are chosen for about ground_points ground returns (within a few per
/// cent: dropout is seeded), so callers can ask for clouds of different sizes. Every return lies
/// within 3.7-37.2 m of the sensor (the lowest and the highest beam that reach the road), inside
/// the default 2.7-80 m area grid. Truth: 1 where sim::is_ground_label(label). Small enough for
/// the contract tests, realistic enough that the default parameters find the ground.
inline TinyCloud ground_with_boxes(std::uint64_t seed, std::size_t ground_points = 6000,
                                   double ground_depth_m = 1.73) {
  namespace sim = plane_ground::sim;
  sim::Scene scene;
  scene.flat_ground();
  const float centres[4][2] = {{8, 3}, {-10, -6}, {15, -12}, {-5, 14}};
  for (const auto& c : centres) scene.box(c[0], c[1], 2.f, 2.f, 1.5f, 0.f, sim::label::kCar);
  sim::SensorModel sensor = sim::sensor_model("hdl64");
  sensor.max_range_m = 40.f;
  // Ground returns per azimuth step of an HDL-64 at KITTI's height seen to 40 m (measured: the
  // ~49 beams below -2.5 deg, less dropout and the boxes' shadows).
  constexpr double kGroundPerColumn = 46.0;
  sensor.azimuth_steps = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(ground_points) / kGroundPerColumn)));
  sim::Mount mount;
  mount.height_m = static_cast<float>(ground_depth_m);
  const sim::Scan scan = sim::simulate(scene, sensor, mount, seed);
  TinyCloud cloud;
  cloud.xyz = scan.xyz;
  cloud.truth.reserve(scan.size());
  for (const std::uint32_t label : scan.labels) cloud.truth.push_back(sim::is_ground_label(label));
  return cloud;
}

}  // namespace plane_ground::test
