#pragma once
// Private helpers of the simulator (not installed): counter-based random numbers.
#include <cmath>
#include <cstdint>

namespace plane_ground::sim::detail {

/// SplitMix64's finaliser: a bijective 64-bit mix, the basis of every random draw in the simulator.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Draw n of stream `key` is mix64(key + n * golden): independent of every other stream, so each
/// ray has its own generator and rays can be simulated in any order or in parallel. Uses its own
/// uniform and Gaussian transforms because std distributions differ between standard libraries.
class CounterRng {
 public:
  explicit CounterRng(std::uint64_t key) : key_(key) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box-Muller, one of the pair).
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  std::uint64_t next() { return mix64(key_ + (++n_) * 0x9e3779b97f4a7c15ull); }

 private:
  std::uint64_t key_;
  std::uint64_t n_ = 0;
};

}  // namespace plane_ground::sim::detail
