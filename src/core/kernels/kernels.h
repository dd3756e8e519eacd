// Internal: the core's SIMD kernels, each a hand-written AVX2 copy (avx2.cpp) beside a portable
// one (portable.cpp), with the dispatch between them (cpu.h). The two give the same bits on every
// input: the AVX2 copies do the portable code's arithmetic in the same order, lane by lane, and
// finish on the portable code (or its loop) past their last full vector.
// tests/core/test_kernels.cpp runs both on the same inputs. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane.h>

#include "cpu.h"

namespace plane_ground::detail {

// ---- Area lookup (step 1, polar_pass.cpp) ----

// The area lookup of a layout of at most kMaxRings rings, for the AVX2 kernel lookup_areas_avx2():
// a range's ring is the number of inner rings' outer radii at or under it (what AreaGrid::ring_of()
// finds through its slot table), and a ring's first area and sector count are looked up in
// registers. The ring count is found in two steps over the (ascending) boundaries b[0..14]: the
// group g of four it lies in, from the 3 boundaries b[3], b[7], b[11], then 4g plus how many of the
// group's b[4g], b[4g+1], b[4g+2] lie at or under it, picked by g in registers: 6 comparisons
// instead of one per boundary. Missing boundaries are NaN, which no range reaches (an ordered
// comparison with NaN is false), so the count is the same as one comparison per boundary.
struct RingTable {
  static constexpr std::size_t kMaxRings = 16;
  static constexpr std::size_t kGroup = 4, kGroups = kMaxRings / kGroup;
  bool usable = false;                             // the layout has at most kMaxRings rings
  float group_ends[kGroups - 1] = {};              // b[3], b[7], b[11]
  alignas(32) float in_group[kGroup - 1][8] = {};  // in_group[i][g] = b[4g + i]
  alignas(32) std::int32_t first_area[kMaxRings] = {};
  alignas(32) std::int32_t sectors[kMaxRings] = {};
  static RingTable make(const AreaGrid& grid) {
    RingTable table;
    const std::vector<Ring>& rings = grid.rings();
    if (rings.empty() || rings.size() > kMaxRings) return table;
    table.usable = true;
    // Ring k's outer edge is boundary k, for every ring but the last.
    auto boundary = [&](std::size_t k) {
      return k + 1 < rings.size() ? rings[k].outer_radius_m
                                  : std::numeric_limits<float>::quiet_NaN();
    };
    for (std::size_t g = 0; g + 1 < kGroups; ++g) table.group_ends[g] = boundary(kGroup * g + 3);
    for (std::size_t i = 0; i + 1 < kGroup; ++i)
      for (std::size_t g = 0; g < 8; ++g)
        table.in_group[i][g] = g < kGroups ? boundary(kGroup * g + i) : 0.f;
    for (std::size_t k = 0; k < rings.size(); ++k) {
      table.first_area[k] = static_cast<std::int32_t>(rings[k].first_area);
      table.sectors[k] = static_cast<std::int32_t>(rings[k].sectors);
    }
    return table;
  }
};

/// Each entry's area id from its range (m) and azimuth (turns), kNoArea where `finite` is 0:
/// area_ids[i] for i in [first, n).
void lookup_areas_portable(const AreaGrid& grid, const float* range, const float* turns,
                           const std::uint8_t* finite, std::size_t first, std::size_t n,
                           std::uint32_t* area_ids);
/// The same for i in [0, n), eight entries at a time (`table` usable).
void lookup_areas_avx2(const AreaGrid& grid, const RingTable& table, const float* range,
                       const float* turns, const std::uint8_t* finite, std::size_t n,
                       std::uint32_t* area_ids);
inline void lookup_areas(const AreaGrid& grid, const RingTable& table, const float* range,
                         const float* turns, const std::uint8_t* finite, std::size_t n,
                         std::uint32_t* area_ids) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (table.usable && avx2_kernels_enabled())
    return lookup_areas_avx2(grid, table, range, turns, finite, n, area_ids);
#else
  (void)table;  // only the vector path reads it
#endif
  lookup_areas_portable(grid, range, turns, finite, 0, n, area_ids);
}

// ---- Fitting-point screen (step 2, area_fit.cpp) ----

// The fitting-point screen of one area (fit_area()): a candidate lies inside the fitting range
// (min_r2 <= x^2 + y^2 < max_r2) and its height above the prior, (n . p + d) / n.z, lies in
// [lowest, highest].
struct Screen {
  float nx, ny, nz, nd, inverse_nz;
  float min_r2, max_r2, lowest, highest;
  float height(float x, float y, float z) const {
    return (nx * x + ny * y + nz * z + nd) * inverse_nz;
  }
  bool keeps(float r2, float height) const {
    return (r2 >= min_r2) & (r2 < max_r2) & (height >= lowest) & (height <= highest);
  }
};

// The AVX2 screen stores 8 lanes at a time past the last kept candidate.
constexpr std::size_t kScreenOverhang = 8;

/// Where screen_candidates() puts the candidates: coordinates (m) and heights above the prior (m),
/// each with room for the area's size + kScreenOverhang.
struct Candidates {
  float *x, *y, *z, *height;
};

/// The candidates among area points [first, area.size), with their heights, copied contiguously
/// into `out` from position `kept` on; returns the new count. Written unconditionally, kept or
/// not: a branch-free compaction.
std::size_t screen_candidates_portable(const Screen& screen, const PointColumns& area,
                                       std::size_t first, std::size_t kept, const Candidates& out);
std::size_t screen_candidates_avx2(const Screen& screen, const PointColumns& area,
                                   const Candidates& out);
inline std::size_t screen_candidates(const Screen& screen, const PointColumns& area,
                                     const Candidates& out) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return screen_candidates_avx2(screen, area, out);
#endif
  return screen_candidates_portable(screen, area, 0, 0, out);
}

// ---- Lowest points' selection (step 2, area_fit.cpp) ----

/// The values of values[first, size) at or under `bound` appended to `out` from position `kept`
/// (room for size + 8: the AVX2 copy stores 8 lanes past the last kept value); returns the count.
std::size_t keep_at_most_portable(const float* values, std::size_t first, std::size_t size,
                                  float bound, std::size_t kept, float* out);
std::size_t keep_at_most_avx2(const float* values, std::size_t size, float bound, float* out);
inline std::size_t keep_at_most(const float* values, std::size_t size, float bound, float* out) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return keep_at_most_avx2(values, size, bound, out);
#endif
  return keep_at_most_portable(values, 0, size, bound, 0, out);
}

// ---- Slope following's cells (step 5, slope_following.cpp) ----

/// Slope following's cells as bits (bit c of byte c / 8, from the lowest), from cell `first` (a
/// multiple of 8) on, the bytes written whole. Cell c's lowest z is low_top[2 c], minus its
/// highest z low_top[2 c + 1] (m): `filled`, cells with returns (lowest z finite); `followable`,
/// those whose highest z lies within `threshold` (m) of the lowest; `ground`, cells labelled
/// ground (highest z +infinity).
void cell_bits_portable(const float* low_top, std::size_t first, std::size_t size, float threshold,
                        std::uint8_t* filled, std::uint8_t* followable, std::uint8_t* ground);
void cell_bits_avx2(const float* low_top, std::size_t size, float threshold, std::uint8_t* filled,
                    std::uint8_t* followable, std::uint8_t* ground);
inline void cell_bits(const float* low_top, std::size_t size, float threshold, std::uint8_t* filled,
                      std::uint8_t* followable, std::uint8_t* ground) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled())
    return cell_bits_avx2(low_top, size, threshold, filled, followable, ground);
#endif
  cell_bits_portable(low_top, 0, size, threshold, filled, followable, ground);
}

// ---- Labels' count and index lists (the diagnosis; the filters' output, labels.cpp) ----

/// count_nonzero() (core_support.h): the non-zero labels among labels[0, n).
std::size_t count_nonzero_portable(const std::uint8_t* labels, std::size_t n);
std::size_t count_nonzero_avx2(const std::uint8_t* labels, std::size_t n);

/// select_entries() (impl/filter_support.hpp) for entries [first, n), appended from `selected`.
std::size_t select_entries_portable(const std::int32_t* entries, const std::uint8_t* labels,
                                    std::size_t first, std::size_t n, bool ground,
                                    std::size_t selected, std::int32_t* out);
std::size_t select_entries_avx2(const std::int32_t* entries, const std::uint8_t* labels,
                                std::size_t n, bool ground, std::int32_t* out);

}  // namespace plane_ground::detail
