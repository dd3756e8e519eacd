// The portable copies of the core's kernels (kernels.h): what runs without AVX2, and the tail of
// every AVX2 kernel past its last full vector.
#include "kernels.h"

#include <algorithm>
#include <limits>

namespace plane_ground::detail {

void lookup_areas_portable(const AreaGrid& grid, const float* range, const float* turns,
                           const std::uint8_t* finite, std::size_t first, std::size_t n,
                           std::uint32_t* area_ids) {
  for (std::size_t i = first; i < n; ++i) {
    const std::uint32_t area = grid.area_of_polar(range[i], turns[i]);
    area_ids[i] = finite[i] ? area : AreaGrid::kNoArea;
  }
}

std::size_t keep_at_most_portable(const float* values, std::size_t first, std::size_t size,
                                  float bound, std::size_t kept, float* out) {
  for (std::size_t i = first; i < size; ++i) {
    out[kept] = values[i];
    kept += values[i] <= bound;
  }
  return kept;
}

std::size_t screen_candidates_portable(const Screen& screen, const PointColumns& area,
                                       std::size_t first, std::size_t kept, const Candidates& out) {
  for (std::size_t k = first; k < area.size; ++k) {
    const float x = area.x[k], y = area.y[k], z = area.z[k];
    const float r2 = x * x + y * y;
    const float height = screen.height(x, y, z);
    out.x[kept] = x, out.y[kept] = y, out.z[kept] = z, out.height[kept] = height;
    kept += screen.keeps(r2, height);
  }
  return kept;
}

// As bits, a bin's rows are found with a few word operations rather than a
// branch per row, most of them mispredicted; and the AVX2 kernel takes 8 cells per comparison.
void cell_bits_portable(const float* low_top, std::size_t first, std::size_t size, float threshold,
                        std::uint8_t* filled, std::uint8_t* followable, std::uint8_t* ground) {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  for (std::size_t byte = first / 8; byte * 8 < size; ++byte) {
    unsigned has_returns = 0, could_follow = 0, labelled = 0;
    for (std::size_t c = byte * 8; c < std::min(size, byte * 8 + 8); ++c) {
      const float low = low_top[2 * c], top = -low_top[2 * c + 1];
      const bool returns = low != kNone;
      has_returns |= static_cast<unsigned>(returns) << (c % 8);
      could_follow |= static_cast<unsigned>(returns & (top - low <= threshold)) << (c % 8);
      labelled |= static_cast<unsigned>(top == kNone) << (c % 8);
    }
    filled[byte] = static_cast<std::uint8_t>(has_returns);
    followable[byte] = static_cast<std::uint8_t>(could_follow);
    ground[byte] = static_cast<std::uint8_t>(labelled);
  }
}

std::size_t count_nonzero_portable(const std::uint8_t* labels, std::size_t n) {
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

std::size_t select_entries_portable(const std::int32_t* entries, const std::uint8_t* labels,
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

}  // namespace plane_ground::detail
