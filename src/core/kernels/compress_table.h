// Internal: the lane permutations of the AVX2 compactions (a vector's kept lanes moved to the
// front, then stored at the next free slot). Not installed.
#pragma once

#include <cstdint>

#include "cpu.h"

#if PLANE_GROUND_HAVE_AVX2_PATHS
#include <immintrin.h>
#endif

namespace plane_ground::detail {

#if PLANE_GROUND_HAVE_AVX2_PATHS
/// The lanes set in `mask` among the first `width`, in order, into `lanes`; returns their number.
inline int lanes_set(int mask, int width, int* lanes) {
  int n = 0;
  for (int lane = 0; lane < width; ++lane)
    if (mask & (1 << lane)) lanes[n++] = lane;
  return n;
}

/// lanes[mask] lists the lanes set in `mask` first (then zeros), so that a permutation by it moves
/// an 8-lane vector's kept lanes to the front.
struct CompressTable {
  alignas(32) std::int32_t lanes[256][8];
  CompressTable() {
    for (int mask = 0; mask < 256; ++mask)
      for (int n = lanes_set(mask, 8, lanes[mask]); n < 8; ++n) lanes[mask][n] = 0;
  }
};
inline const CompressTable kCompress;

/// The permutation that moves the lanes set in `mask` (0-255) to the front.
__attribute__((target("avx2"))) inline __m256i compress_order(int mask) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.lanes[mask]));
}

/// The same for 4 lanes of 32 bits, as byte shuffles (pshufb): bytes[mask] moves the lanes set in
/// `mask` (0-15) to the front. On Zen 1 a 128-bit shuffle and store are single operations, where
/// the 256-bit permutation takes several and an unaligned 256-bit store often splits a line.
struct CompressTable4 {
  alignas(16) std::uint8_t bytes[16][16];
  CompressTable4() {
    for (int mask = 0; mask < 16; ++mask) {
      int order[4];
      const int n = lanes_set(mask, 4, order);
      for (int k = 0; k < 4; ++k)
        for (int byte = 0; byte < 4; ++byte)  // 0x80: a zero byte
          bytes[mask][4 * k + byte] = static_cast<std::uint8_t>(k < n ? 4 * order[k] + byte : 0x80);
    }
  }
};
inline const CompressTable4 kCompress4;

/// The byte shuffle that moves the 32-bit lanes set in `mask` (0-15) to the front.
__attribute__((target("avx2"))) inline __m128i compress_order4(int mask) {
  return _mm_load_si128(reinterpret_cast<const __m128i*>(kCompress4.bytes[mask]));
}
#endif

}  // namespace plane_ground::detail
