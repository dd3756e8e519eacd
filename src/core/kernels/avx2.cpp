// The core's hand-written AVX2 kernels (kernels.h). Each is compiled for AVX2 by its own target
// attribute, so this file builds with the project's baseline flags; each gives the bits of its
// portable copy (portable.cpp), which tests/core/test_kernels.cpp checks on the same inputs.
#include "kernels.h"

#if PLANE_GROUND_HAVE_AVX2_PATHS

#include <cstring>

#include <immintrin.h>

#include "compress_table.h"

namespace plane_ground::detail {
namespace {
// `count` plus one in the lanes where r >= boundary (a true comparison is all ones: -1).
__attribute__((target("avx2"))) inline __m256i count_if_at_or_over(__m256i count, __m256 r,
                                                                   __m256 boundary) {
  return _mm256_sub_epi32(count, _mm256_castps_si256(_mm256_cmp_ps(r, boundary, _CMP_GE_OQ)));
}
}  // namespace

// Eight entries at a time: the ring from six comparisons (RingTable), the ring's first area and
// sector count from two in-register permutations (a gather is slow on the machines we measure
// on), the sector as AreaGrid::area_of_polar() computes it. The same ids, bit for bit.
__attribute__((target("avx2"))) void lookup_areas_avx2(const AreaGrid& grid, const RingTable& table,
                                                       const float* range, const float* turns,
                                                       const std::uint8_t* finite, std::size_t n,
                                                       std::uint32_t* area_ids) {
  const auto* first_areas = reinterpret_cast<const __m256i*>(table.first_area);
  const auto* sector_counts = reinterpret_cast<const __m256i*>(table.sectors);
  const __m256i first_low = _mm256_load_si256(first_areas),
                first_high = _mm256_load_si256(first_areas + 1);
  const __m256i sectors_low = _mm256_load_si256(sector_counts),
                sectors_high = _mm256_load_si256(sector_counts + 1);
  const __m256i seven = _mm256_set1_epi32(7), one = _mm256_set1_epi32(1);
  const __m256i zero = _mm256_setzero_si256();
  const __m256 group_end_0 = _mm256_set1_ps(table.group_ends[0]),
               group_end_1 = _mm256_set1_ps(table.group_ends[1]),
               group_end_2 = _mm256_set1_ps(table.group_ends[2]);
  const __m256 in_group_0 = _mm256_load_ps(table.in_group[0]),
               in_group_1 = _mm256_load_ps(table.in_group[1]),
               in_group_2 = _mm256_load_ps(table.in_group[2]);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 r = _mm256_loadu_ps(range + i);
    __m256i group = count_if_at_or_over(zero, r, group_end_0);
    group = count_if_at_or_over(group, r, group_end_1);
    group = count_if_at_or_over(group, r, group_end_2);
    __m256i ring = _mm256_slli_epi32(group, 2);
    ring = count_if_at_or_over(ring, r, _mm256_permutevar8x32_ps(in_group_0, group));
    ring = count_if_at_or_over(ring, r, _mm256_permutevar8x32_ps(in_group_1, group));
    ring = count_if_at_or_over(ring, r, _mm256_permutevar8x32_ps(in_group_2, group));
    // The permutation reads an index's low 3 bits: rings 8-15 come from the high halves.
    const __m256i high = _mm256_cmpgt_epi32(ring, seven);
    const __m256i first_area =
        _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(first_low, ring),
                           _mm256_permutevar8x32_epi32(first_high, ring), high);
    const __m256i sectors =
        _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(sectors_low, ring),
                           _mm256_permutevar8x32_epi32(sectors_high, ring), high);
    const __m256i sector = _mm256_min_epi32(
        _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_loadu_ps(turns + i), _mm256_cvtepi32_ps(sectors))),
        _mm256_sub_epi32(sectors, one));
    std::uint64_t finite_bytes;
    std::memcpy(&finite_bytes, finite + i, sizeof finite_bytes);
    const __m256i not_finite = _mm256_cmpeq_epi32(
        _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(finite_bytes))), zero);
    // kNoArea is all ones.
    const __m256i area = _mm256_or_si256(_mm256_add_epi32(first_area, sector), not_finite);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(area_ids + i), area);
  }
  lookup_areas_portable(grid, range, turns, finite, i, n, area_ids);
}

__attribute__((target("avx2,popcnt"))) std::size_t keep_at_most_avx2(const float* values,
                                                                     std::size_t size, float bound,
                                                                     float* out) {
  const __m256 limit = _mm256_set1_ps(bound);
  std::size_t kept = 0, i = 0;
  for (; i + 8 <= size; i += 8) {
    const __m256 v = _mm256_loadu_ps(values + i);
    const int mask = _mm256_movemask_ps(_mm256_cmp_ps(v, limit, _CMP_LE_OQ));
    const __m256i order = detail::compress_order(mask);
    _mm256_storeu_ps(out + kept, _mm256_permutevar8x32_ps(v, order));
    kept += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  return keep_at_most_portable(values, i, size, bound, kept, out);
}

// The same, 8 points at a time: the lanes' kept mask picks a permutation (detail::kCompress) that
// moves the kept lanes to the front, and the 8 lanes are stored at the next free slot. Every lane's
// height is computed as the scalar code computes it (products and sums in the same order, no
// fused multiply-add), so both give the same candidates, bit for bit. Without this, the scalar
// compaction is a chain through its store index, one point at a time.
__attribute__((target("avx2,popcnt"))) std::size_t screen_candidates_avx2(const Screen& screen,
                                                                          const PointColumns& area,
                                                                          const Candidates& out) {
  const __m256 nx = _mm256_set1_ps(screen.nx), ny = _mm256_set1_ps(screen.ny),
               nz = _mm256_set1_ps(screen.nz), nd = _mm256_set1_ps(screen.nd),
               inverse_nz = _mm256_set1_ps(screen.inverse_nz);
  const __m256 min_r2 = _mm256_set1_ps(screen.min_r2), max_r2 = _mm256_set1_ps(screen.max_r2),
               lowest = _mm256_set1_ps(screen.lowest), highest = _mm256_set1_ps(screen.highest);
  float *out_x = out.x, *out_y = out.y, *out_z = out.z, *out_height = out.height;
  std::size_t kept = 0, k = 0;
  for (; k + 8 <= area.size; k += 8) {
    const __m256 x = _mm256_loadu_ps(area.x + k), y = _mm256_loadu_ps(area.y + k),
                 z = _mm256_loadu_ps(area.z + k);
    const __m256 r2 = _mm256_add_ps(_mm256_mul_ps(x, x), _mm256_mul_ps(y, y));
    const __m256 sum =
        _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(nx, x), _mm256_mul_ps(ny, y)),
                                    _mm256_mul_ps(nz, z)),
                      nd);
    const __m256 height = _mm256_mul_ps(sum, inverse_nz);
    const __m256 keep = _mm256_and_ps(
        _mm256_and_ps(_mm256_cmp_ps(r2, min_r2, _CMP_GE_OQ), _mm256_cmp_ps(r2, max_r2, _CMP_LT_OQ)),
        _mm256_and_ps(_mm256_cmp_ps(height, lowest, _CMP_GE_OQ),
                      _mm256_cmp_ps(height, highest, _CMP_LE_OQ)));
    const int mask = _mm256_movemask_ps(keep);
    const __m256i order = detail::compress_order(mask);
    _mm256_storeu_ps(out_x + kept, _mm256_permutevar8x32_ps(x, order));
    _mm256_storeu_ps(out_y + kept, _mm256_permutevar8x32_ps(y, order));
    _mm256_storeu_ps(out_z + kept, _mm256_permutevar8x32_ps(z, order));
    _mm256_storeu_ps(out_height + kept, _mm256_permutevar8x32_ps(height, order));
    kept += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  return screen_candidates_portable(screen, area, k, kept, out);
}

// Cells 0 1 4 5 | 2 3 6 7 (a shuffle's order, per 128-bit lane) put back in order 0-7.
__attribute__((target("avx2"))) static inline __m256 cells_in_order(__m256 v) {
  return _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(v), _MM_SHUFFLE(3, 1, 2, 0)));
}

// Eight cells at a time: their 16 floats deinterleaved into the lowest and minus the highest z
// (the pairs' even and odd lanes, put back in cell order by a 64-bit lane permutation).
__attribute__((target("avx2"))) void cell_bits_avx2(const float* low_top, std::size_t size,
                                                    float threshold, std::uint8_t* filled,
                                                    std::uint8_t* followable,
                                                    std::uint8_t* ground) {
  const __m256 none = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 limit = _mm256_set1_ps(threshold);
  const __m256 sign = _mm256_set1_ps(-0.f);
  std::size_t c = 0;
  for (; c + 8 <= size; c += 8) {
    const __m256 first = _mm256_loadu_ps(low_top + 2 * c);
    const __m256 second = _mm256_loadu_ps(low_top + 2 * c + 8);
    const __m256 lowest = cells_in_order(_mm256_shuffle_ps(first, second, _MM_SHUFFLE(2, 0, 2, 0)));
    const __m256 highest = _mm256_xor_ps(
        cells_in_order(_mm256_shuffle_ps(first, second, _MM_SHUFFLE(3, 1, 3, 1))), sign);
    const __m256 returns = _mm256_cmp_ps(lowest, none, _CMP_NEQ_OQ);
    const __m256 flat = _mm256_cmp_ps(_mm256_sub_ps(highest, lowest), limit, _CMP_LE_OQ);
    filled[c / 8] = static_cast<std::uint8_t>(_mm256_movemask_ps(returns));
    followable[c / 8] = static_cast<std::uint8_t>(_mm256_movemask_ps(_mm256_and_ps(returns, flat)));
    ground[c / 8] =
        static_cast<std::uint8_t>(_mm256_movemask_ps(_mm256_cmp_ps(highest, none, _CMP_EQ_OQ)));
  }
  cell_bits_portable(low_top, c, size, threshold, filled, followable, ground);
}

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

// Eight entries at a time, as two halves of four: each half's mask of labels picks the byte
// shuffle that moves its selected entries to the front, and its 4 lanes are stored at the next
// free slot. In 128-bit halves rather than one 256-bit permutation, which was slower on Zen 1
// (docs/ARCHITECTURE.md, "Measured choices").
__attribute__((target("avx2,popcnt"))) std::size_t select_entries_avx2(const std::int32_t* entries,
                                                                       const std::uint8_t* labels,
                                                                       std::size_t n, bool ground,
                                                                       std::int32_t* out) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i lane_numbers = _mm_setr_epi32(0, 1, 2, 3), four = _mm_set1_epi32(4);
  const int flip = ground ? 0xFF : 0;  // the mask below marks the zero labels
  std::size_t selected = 0, e = 0;
  for (; e + 8 <= n; e += 8) {
    std::uint64_t bytes;
    std::memcpy(&bytes, labels + e, sizeof bytes);
    const __m128i label = _mm_cvtsi64_si128(static_cast<long long>(bytes));
    const int mask = (_mm_movemask_epi8(_mm_cmpeq_epi8(label, zero)) & 0xFF) ^ flip;
    __m128i low, high;
    if (entries) {
      low = _mm_loadu_si128(reinterpret_cast<const __m128i*>(entries + e));
      high = _mm_loadu_si128(reinterpret_cast<const __m128i*>(entries + e + 4));
    } else {
      low = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(e)), lane_numbers);
      high = _mm_add_epi32(low, four);
    }
    const int low_mask = mask & 0xF, high_mask = mask >> 4;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + selected),
                     _mm_shuffle_epi8(low, compress_order4(low_mask)));
    selected += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(low_mask)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + selected),
                     _mm_shuffle_epi8(high, compress_order4(high_mask)));
    selected += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(high_mask)));
  }
  return select_entries_portable(entries, labels, e, n, ground, selected, out);
}

}  // namespace plane_ground::detail

#endif  // PLANE_GROUND_HAVE_AVX2_PATHS
