#include <plane_ground/impl/filter_support.hpp>

#include <cstring>

#include "compress_table.h"
#include "fast_math.h"

#if PLANE_GROUND_HAVE_AVX2_PATHS
#include <immintrin.h>
#endif

namespace plane_ground::detail {
namespace {

std::size_t select_entries_scalar(const std::int32_t* entries, const std::uint8_t* labels,
                                  std::size_t first, std::size_t n, bool ground,
                                  std::size_t selected, std::int32_t* out) {
  // Every entry is stored and the cursor advances past the selected ones: ground and non-ground
  // interleave as the scene does, which a branch predictor cannot learn.
  for (std::size_t e = first; e < n; ++e) {
    out[selected] = entries ? entries[e] : static_cast<std::int32_t>(e);
    selected += (labels[e] != 0) == ground;
  }
  return selected;
}

#if PLANE_GROUND_HAVE_AVX2_PATHS
// Eight entries at a time: the labels' mask picks the permutation that moves the selected entries
// to the front, and all 8 lanes are stored at the next free slot.
__attribute__((target("avx2,popcnt"))) std::size_t select_entries_avx2(const std::int32_t* entries,
                                                                       const std::uint8_t* labels,
                                                                       std::size_t n, bool ground,
                                                                       std::int32_t* out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i lane_numbers = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const int flip = ground ? 0xFF : 0;  // the mask below marks the zero labels
  std::size_t selected = 0, e = 0;
  for (; e + 8 <= n; e += 8) {
    std::uint64_t bytes;
    std::memcpy(&bytes, labels + e, sizeof bytes);
    const __m256i label = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(bytes)));
    const int mask =
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(label, zero))) ^ flip;
    const __m256i order = compress_order(mask);
    const __m256i values =
        entries ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(entries + e))
                : _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(e)), lane_numbers);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + selected),
                        _mm256_permutevar8x32_epi32(values, order));
    selected += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  return select_entries_scalar(entries, labels, e, n, ground, selected, out);
}
#endif

}  // namespace

std::size_t select_entries(const std::int32_t* entries, const std::uint8_t* labels, std::size_t n,
                           bool ground, std::int32_t* out) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return select_entries_avx2(entries, labels, n, ground, out);
#endif
  return select_entries_scalar(entries, labels, 0, n, ground, 0, out);
}

}  // namespace plane_ground::detail
