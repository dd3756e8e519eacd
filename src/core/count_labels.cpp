// The labels' count, shared by the core (the diagnosis' ground count) and the filters (their index
// lists' sizes); declared in core_support.h and impl/filter_support.hpp.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "core_support.h"
#include "fast_math.h"

#if PLANE_GROUND_HAVE_AVX2_PATHS
#include <immintrin.h>
#endif

namespace plane_ground::detail {
namespace {

#if PLANE_GROUND_HAVE_AVX2_PATHS
// The non-zero labels, 32 at a time.
__attribute__((target("avx2,popcnt"))) std::size_t count_nonzero_avx2(const std::uint8_t* labels,
                                                                      std::size_t n) {
  const __m256i zero = _mm256_setzero_si256();
  std::size_t zeros = 0, e = 0;
  for (; e + 32 <= n; e += 32) {
    const __m256i label = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(labels + e));
    zeros += static_cast<std::size_t>(__builtin_popcount(
        static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(label, zero)))));
  }
  for (; e < n; ++e) zeros += labels[e] == 0;
  return n - zeros;
}
#endif

}  // namespace

std::size_t count_nonzero(const std::uint8_t* labels, std::size_t n) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return count_nonzero_avx2(labels, n);
#endif
  // In blocks whose count fits a 32-bit lane: the compiler vectorises this, not a 64-bit sum.
  std::size_t count = 0;
  for (std::size_t first = 0; first < n; first += 65536) {
    const std::size_t last = std::min(n, first + 65536);
    std::uint32_t block = 0;
    for (std::size_t e = first; e < last; ++e) block += labels[e] != 0;
    count += block;
  }
  return count;
}

}  // namespace plane_ground::detail
