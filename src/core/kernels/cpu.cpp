#include "cpu.h"

#include <atomic>

namespace plane_ground::detail {
namespace {
bool cpu_runs_avx2_kernels() {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#else
  return false;
#endif
}
std::atomic<bool> avx2_kernels{cpu_runs_avx2_kernels()};
}  // namespace

bool avx2_kernels_enabled() {
  return avx2_kernels.load(std::memory_order_relaxed);
}

bool use_avx2_kernels(bool wanted) {
  const bool on = wanted && cpu_runs_avx2_kernels();
  avx2_kernels.store(on, std::memory_order_relaxed);
  return on;
}
}  // namespace plane_ground::detail
