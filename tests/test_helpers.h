// Shared by the test files: a portable seeded generator, tiny hand-made clouds for the contract
// tests, and the path of the real scans. Scene-level tests use the LiDAR simulator instead
// (plane_ground/sim/simulator.h): the project has one scene generator.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace plane_ground::test {

/// The folder of the real scans (ctest sets PLANE_GROUND_DATA_DIR), or an empty path when unset.
inline std::filesystem::path data_dir() {
  const char* env = std::getenv("PLANE_GROUND_DATA_DIR");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path();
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

/// Flat ground at z = -ground_depth_m (1 cm noise) sampled uniformly over the annulus 3-40 m, plus
/// four 2 m x 2 m x 1.5 m boxes (their faces and tops) standing on it. Small enough for the
/// contract tests, realistic enough that the default parameters find the ground.
inline TinyCloud ground_with_boxes(std::uint64_t seed, std::size_t ground_points = 6000,
                                   double ground_depth_m = 1.73) {
  Rng rng(seed);
  TinyCloud cloud;
  for (std::size_t i = 0; i < ground_points; ++i) {
    // Uniform in r gives the near-dense, far-sparse density of a spinning sensor.
    const double r = rng.uniform(3.0, 40.0), a = rng.uniform(0.0, 2.0 * M_PI);
    cloud.add(r * std::cos(a), r * std::sin(a), -ground_depth_m + 0.01 * rng.normal(), true);
  }
  const double centres[4][2] = {{8, 3}, {-10, -6}, {15, -12}, {-5, 14}};
  for (const auto& c : centres) {
    for (int i = 0; i < 250; ++i) {
      // Side faces (x or y fixed at the box's edge) and the top.
      const double u = rng.uniform(-1, 1), v = rng.uniform(0.2, 1.5);
      const int face = static_cast<int>(rng.next() % 5);
      double x = c[0], y = c[1], z = -ground_depth_m + v;
      if (face == 0) x += -1, y += u;
      if (face == 1) x += 1, y += u;
      if (face == 2) y += -1, x += u;
      if (face == 3) y += 1, x += u;
      if (face == 4) x += u, y += rng.uniform(-1, 1), z = -ground_depth_m + 1.5;
      cloud.add(x, y, z, false);
    }
  }
  return cloud;
}

}  // namespace plane_ground::test
