#include "slope_following.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "kernels/cpu.h"
#include "kernels/kernels.h"

namespace plane_ground::detail {

std::pair<std::uint32_t, std::uint32_t> owned_azimuth_bins(std::uint32_t sector,
                                                           std::uint32_t sectors,
                                                           std::uint32_t azimuth_bins) {
  // Bin c's centre (c + 1/2) / A turns lies in [s / S, (s + 1) / S) when
  // 2 s A <= (2 c + 1) S < 2 (s + 1) A.
  const std::uint64_t a = azimuth_bins, count = sectors;
  auto first_at_or_after = [&](std::uint64_t s) {
    const std::uint64_t bound = 2 * s * a;  // smallest c with (2 c + 1) S >= bound
    return bound <= count
               ? 0u
               : static_cast<std::uint32_t>((bound - count + 2 * count - 1) / (2 * count));
  };
  return {std::min<std::uint32_t>(first_at_or_after(sector), azimuth_bins),
          std::min<std::uint32_t>(first_at_or_after(sector + 1), azimuth_bins)};
}

namespace {

// `count` (1-64) bits of `bits` from bit `offset` on, the first the lowest. Reads up to 9 bytes
// from byte offset / 8: the arrays carry that much padding.
std::uint64_t bits_at(const std::uint8_t* bits, std::size_t offset, std::uint32_t count) {
  std::uint64_t word;
  std::memcpy(&word, bits + offset / 8, sizeof word);
  const auto shift = static_cast<std::uint32_t>(offset % 8);
  // The ninth byte's bits go above the word's 64 - shift: shifted in two steps, so that with no
  // shift they all leave it. Without a branch: whether it is needed varies bin by bin.
  const std::uint64_t ninth = bits[offset / 8 + 8];
  word = (word >> shift) | ((ninth << 1) << (63 - shift));
  return count == 64 ? word : word & ((std::uint64_t{1} << count) - 1);
}

// pair[0] = std::min(pair[0], other[0]), pair[1] = std::min(pair[1], other[1]), as one 8-byte
// minimum where the CPU has one (min_ps(b, a) picks as std::min(a, b) does: b only where b < a).
inline void lower_pair(float* pair, const float* other) {
#if defined(__SSE2__)
  // loadl/storel_epi64 take __m128i pointers, which may alias anything.
  const __m128 held = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(pair)));
  const __m128 mine = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(other)));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(pair), _mm_castps_si128(_mm_min_ps(mine, held)));
#else
  pair[0] = std::min(pair[0], other[0]);
  pair[1] = std::min(pair[1], other[1]);
#endif
}

// The set bits of one column of a bit array, rows [from, end) in ascending order, a word of 64
// rows at a time: next() gives the next set row, or `end` when there is none.
class SetRows {
 public:
  SetRows(const std::uint8_t* bits, std::size_t first_cell, std::uint32_t from, std::uint32_t end)
      : bits_(bits), first_cell_(first_cell), base_(from), end_(end) {
    load();
  }
  std::uint32_t next() {
    while (word_ == 0) {
      base_ += 64;
      if (base_ >= end_) return end_;
      load();
    }
    const auto row = base_ + static_cast<std::uint32_t>(__builtin_ctzll(word_));
    word_ &= word_ - 1;
    return row;
  }

 private:
  void load() {
    word_ = base_ < end_
                ? bits_at(bits_, first_cell_ + base_, std::min<std::uint32_t>(64, end_ - base_))
                : 0;
  }
  const std::uint8_t* bits_;
  std::size_t first_cell_;
  std::uint32_t base_, end_;
  std::uint64_t word_ = 0;
};

}  // namespace

// Slope following (step 5, after the column check; docs/ARCHITECTURE.md): ground that rises or
// falls steadily away from the plane of its area (an embankment, a ditch, a hillside beside the
// road) is followed along each azimuth bin of the column grid, outwards from the cells the plane
// labelled ground. A cell continues the ground when its lowest return lies within max_slope_deg of
// the last ground cell seen along the bin (see the walk below for the exact rule), its returns
// span no more than the distance threshold in height (a wall's, a car side's or a car body's over
// it do), the next cell out does not climb steeply and none of the next few drops back steeply;
// its returns within the distance threshold of its lowest are ground. Any other cell ends the
// ground along the bin until the next labelled ground cell. The last ground cell of each bin is
// handed to the next ring through `front_out` (one per bin), read from `front_in` by the ring
// after.
PLANE_GROUND_VECTOR_CLONES
void follow_slopes(const AreaContext& ctx, const PointColumns& area, const CellBox& box,
                   const ColumnGrid& columns, std::pair<std::uint32_t, std::uint32_t> owned,
                   float gap_per_metre, const SlopeFront* front_in, SlopeFront* front_out,
                   AreaScratch& scratch) {
  const PlaneFitParams& prm = ctx.params;
  const auto n = static_cast<std::uint32_t>(area.size);
  const float* heights = scratch.plane_height.data();
  std::uint8_t* point_label = scratch.point_label.data();
  constexpr float kNone = std::numeric_limits<float>::infinity();
  const std::uint32_t width = box.width, rows = box.rows;
  const std::uint32_t radial_min = box.radial_min, azimuth_min = box.azimuth_min;
  const std::uint32_t azimuth_max = azimuth_min + width - 1;
  const std::size_t size = box.size();
  if (scratch.cell_limit.size() < size)
    scratch.cell_low_top.resize(2 * size), scratch.cell_limit.resize(size);
  // Per cell, all floats (a byte store may alias anything and keeps the loops below scalar), as
  // pairs side by side: its lowest z (empty: +infinity), and minus its highest z, minus +infinity
  // when its area's plane labelled any of its points ground (empty: +infinity), so that one
  // 8-byte minimum updates both (lower_pair()); then the highest z of a point made ground by
  // following (none: -infinity; filled only once a cell is followed).
  float* __restrict low_top = scratch.cell_low_top.data();
  float* __restrict limit = scratch.cell_limit.data();
  std::fill(low_top, low_top + 2 * size, kNone);
  auto low_of = [&](std::size_t cell) { return low_top[2 * cell]; };
  auto top_of = [&](std::size_t cell) { return -low_top[2 * cell + 1]; };
  const std::uint32_t* local = scratch.point_cell.data();
  const float* z = area.z;
  // Each point's contribution first, as a vector loop (selects the compiler would otherwise turn
  // into branches in the scatter), as pairs like the cells': its z for its cell's lowest
  // (+infinity when not classified; every point is classified when classify_out_of_range is on,
  // the default) and minus its z for the highest (-infinity when labelled ground, +infinity when
  // not classified).
  if (scratch.slope_point_z.size() < 2 * static_cast<std::size_t>(n))
    scratch.slope_point_z.resize(2 * static_cast<std::size_t>(n));
  float* __restrict point_pair = scratch.slope_point_z.data();
  // As bit operations: a select on the label became a branch, mispredicted half the time. Minus
  // the highest (the sign bit flipped: negation is exact), as the cells hold it.
  std::uint32_t none_bits, below_bits;
  std::memcpy(&none_bits, &kNone, sizeof none_bits);
  const float below = -kNone;
  std::memcpy(&below_bits, &below, sizeof below_bits);
  constexpr std::uint32_t kSign = 0x80000000u;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t ground = 0u - static_cast<std::uint32_t>(point_label[k] & 1);  // all ones
    const std::uint32_t classified = 0u - static_cast<std::uint32_t>(heights[k] == heights[k]);
    std::uint32_t bits;
    std::memcpy(&bits, z + k, sizeof bits);
    const std::uint32_t low_bits = (bits & classified) | (none_bits & ~classified);
    bits = (((bits & ~ground) | (none_bits & ground)) & classified) | (below_bits & ~classified);
    bits ^= kSign;
    std::memcpy(point_pair + 2 * static_cast<std::size_t>(k), &low_bits, sizeof low_bits);
    std::memcpy(point_pair + 2 * static_cast<std::size_t>(k) + 1, &bits, sizeof bits);
  }
  auto add_point = [&](std::uint32_t k) {
    lower_pair(low_top + 2 * static_cast<std::size_t>(local[k]),
               point_pair + 2 * static_cast<std::size_t>(k));
  };
  // Neighbouring points often share a cell: the area's quarters in turn, so that an update does
  // not wait on the store of the one before (as in label_area()).
  const std::uint32_t quarter = n / 4;
  for (std::uint32_t k = 0; k < quarter; ++k)
    add_point(k), add_point(quarter + k), add_point(2 * quarter + k), add_point(3 * quarter + k);
  for (std::uint32_t k = 4 * quarter; k < n; ++k) add_point(k);
  const float threshold = prm.distance_threshold_m;
  const std::size_t bytes = size / 8 + 1;
  if (scratch.cell_bits.size() < 3 * (bytes + 8)) scratch.cell_bits.assign(3 * (bytes + 8), 0);
  std::uint8_t* filled_bits = scratch.cell_bits.data();
  std::uint8_t* followable_bits = filled_bits + bytes + 8;
  std::uint8_t* ground_bits = followable_bits + bytes + 8;
  cell_bits(low_top, size, threshold, filled_bits, followable_bits, ground_bits);
  const float rise_per_metre = ctx.rise_per_metre;
  constexpr std::uint32_t kLookAhead = 5;  // cells
  // The column check's window on a sparse scan (0 on a dense one), and a bin's width.
  const std::uint32_t window = std::min(ctx.column_window_bins, width - 1);
  const float bin_width_rad = 360.f / static_cast<float>(columns.azimuth_bins) * kDegToRad;
  bool followed_any = false;
  auto range_of = [&](std::uint32_t row) {
    return (static_cast<float>(radial_min + row) + 0.5f) * columns.radial_m;
  };
  // Cells that could be followed: holding returns, none labelled ground, spanning no more than
  // the threshold. Any other cell with returns sets the front: a ground cell starts one, a cell
  // spanning more ends it. So a bin without a followable cell leaves the front its last cell with
  // returns sets, and one with followable cells is walked only from the first to the last, entered
  // with the front the last cell with returns before them leaves. Most bins hold none (two thirds
  // on KITTI 00). The rows come from the bits, 64 at a time: a branch per row, or per bin, was
  // mostly mispredicted, and cost more than the rest of the following.
  auto highest_bit = [](std::uint64_t bits) {
    return static_cast<std::int32_t>(63 - __builtin_clzll(bits));
  };
  // The highest row below `end_row` of a column (from cell `first_cell`) set in `bits`, or -1.
  auto highest_row = [&](const std::uint8_t* bits, std::size_t first_cell, std::uint32_t end_row) {
    for (std::uint32_t end = end_row; end > 0;) {
      const std::uint32_t count = std::min<std::uint32_t>(64, end);
      const std::uint64_t word = bits_at(bits, first_cell + end - count, count);
      if (word != 0) return static_cast<std::int32_t>(end - count) + highest_bit(word);
      end -= count;
    }
    return std::int32_t{-1};
  };
  // The lowest row in [from_row, end_row) of a column set in `bits`, or -1.
  auto lowest_row = [&](const std::uint8_t* bits, std::size_t first_cell, std::uint32_t from_row,
                        std::uint32_t end_row) {
    for (std::uint32_t row = from_row; row < end_row;) {
      const std::uint32_t count = std::min<std::uint32_t>(64, end_row - row);
      const std::uint64_t word = bits_at(bits, first_cell + row, count);
      if (word != 0) return static_cast<std::int32_t>(row) + __builtin_ctzll(word);
      row += count;
    }
    return std::int32_t{-1};
  };
  // The front a cell with returns leaves (none: `front` passes on).
  auto front_left_by = [&](std::size_t first_cell, std::int32_t row, SlopeFront& front) {
    if (row < 0) return;
    const std::size_t cell = first_cell + static_cast<std::uint32_t>(row);
    const float range = range_of(static_cast<std::uint32_t>(row));
    front =
        top_of(cell) == kNone ? SlopeFront{range, low_of(cell), range, low_of(cell)} : SlopeFront{};
  };
  // The owned bins' fronts as if nothing were followed; the walks below redo theirs, and use
  // the last row with returns found here.
  const std::uint32_t owned_first = std::max(owned.first, azimuth_min);
  const std::uint32_t owned_end = std::min(owned.second, azimuth_max + 1);
  if (scratch.bin_last_filled.size() < width) scratch.bin_last_filled.resize(width);
  std::int32_t* last_filled_of = scratch.bin_last_filled.data();
  for (std::uint32_t bin = owned_first; bin < owned_end; ++bin) {
    const std::size_t first_cell = static_cast<std::size_t>(bin - azimuth_min) * rows;
    SlopeFront front = front_in[bin];
    const std::int32_t last_filled = highest_row(filled_bits, first_cell, rows);
    last_filled_of[bin - azimuth_min] = last_filled;
    front_left_by(first_cell, last_filled, front);
    front_out[bin] = front;
  }
  auto owned_here = [&](std::uint32_t bin) { return bin >= owned_first && bin < owned_end; };
  // The bins holding followable cells, from the followable bits a word at a time.
  for (std::size_t cell = 0; cell < size;) {
    const auto count = static_cast<std::uint32_t>(std::min<std::size_t>(64, size - cell));
    const std::uint64_t word = bits_at(followable_bits, cell, count);
    if (word == 0) {
      cell += count;
      continue;
    }
    const std::size_t first = cell + static_cast<std::size_t>(__builtin_ctzll(word));
    const auto column = static_cast<std::uint32_t>(first / rows);
    const std::uint32_t bin = azimuth_min + column;
    const std::size_t first_cell = static_cast<std::size_t>(column) * rows;
    cell = first_cell + rows;  // the next bin
    auto column_low = [&](std::uint32_t row) { return low_of(first_cell + row); };
    auto column_top = [&](std::uint32_t row) { return top_of(first_cell + row); };
    float* column_limit = limit + first_cell;
    const auto first_followable = static_cast<std::uint32_t>(first - first_cell);
    const auto last_followable =
        static_cast<std::uint32_t>(highest_row(followable_bits, first_cell, rows));
    SlopeFront front = front_in[bin];
    front_left_by(first_cell, highest_row(filled_bits, first_cell, first_followable), front);
    // Without a front, nothing is followed before the next labelled ground cell: the walk starts
    // there, and without one (behind an obstacle, say) the bin keeps the front its last cell with
    // returns leaves, as set above.
    std::uint32_t start = first_followable;
    if (!front.valid()) {
      const std::int32_t ground_row =
          lowest_row(ground_bits, first_cell, first_followable, last_followable + 1);
      if (ground_row < 0) continue;
      start = static_cast<std::uint32_t>(ground_row);
    }
    // The rows with returns, from the bits a word at a time: no branch per empty cell. `row`
    // runs over them, `ahead` is the next (the look-ahead below needs it too).
    SetRows filled_rows(filled_bits, first_cell, start + 1, rows);
    for (std::uint32_t row = start, ahead; row <= last_followable; row = ahead) {
      ahead = filled_rows.next();
      const float cell_z = column_low(row);
      const float range = range_of(row);
      if (column_top(row) == kNone) {  // labelled ground
        front = {range, cell_z, range, cell_z};
        continue;
      }
      if (!front.valid()) continue;
      // From the last cell followed: one step climbs at most what the next beam up could see at
      // the range. From the last labelled ground cell: no faster than the steepest slope, so that
      // steps within the threshold cannot add up to a car's flank.
      const float run = std::max(range - front.range_m, 0.f);
      const float step = std::min(rise_per_metre * run, gap_per_metre * range) + threshold;
      const float anchor_run = std::max(range - front.anchor_range_m, 0.f);
      const float climb = rise_per_metre * anchor_run + threshold;
      const bool continues =
          std::fabs(cell_z - front.z_m) <= step && std::fabs(cell_z - front.anchor_z_m) <= climb;
      // Returns spread over more than the threshold in height: a surface rising from the cell (a
      // wall, a car side) or one over it (a car body); either way not a slope to follow.
      bool stacked = column_top(row) - cell_z > threshold;
      // On a sparse scan an object's returns spread over the column check's window of bins, a
      // return or two per cell: the cell is stacked, too, where a cell beside it in the window,
      // at the same range, spans more height with it than the steepest slope across the bins
      // between them allows (a labelled ground cell by its lowest return alone).
      for (std::uint32_t side = 1; side <= window && !stacked; ++side) {
        const float across =
            rise_per_metre * static_cast<float>(side) * range * bin_width_rad + threshold;
        for (const std::int64_t other :
             {std::int64_t{column} - side, std::int64_t{column} + side}) {
          if (other < 0 || other >= static_cast<std::int64_t>(width)) continue;
          const std::size_t cell = static_cast<std::size_t>(other) * rows + row;
          const float low = low_of(cell);
          if (low == kNone) continue;  // no returns
          const float top = top_of(cell) == kNone ? low : top_of(cell);
          stacked |= std::max(column_top(row), top) - std::min(cell_z, low) > across;
        }
      }
      // The foot of a surface rising steeply from the cell (a car's sill, a wall's plinth) is not
      // ground either: the next cell out along the bin would climb too fast.
      const bool climbs =
          ahead <= row + kLookAhead && ahead < rows &&
          column_low(ahead) - cell_z >
              rise_per_metre * static_cast<float>(ahead - row) * columns.radial_m + threshold;
      // Nor is the top of a surface that falls back to the ground within the look-ahead (a car's
      // bonnet or roof seen over the shadow of its front): a steady slope does not drop away
      // faster than the steepest slope right after it climbed.
      bool drops = false;
      const std::uint32_t look_end = std::min(row + kLookAhead, rows - 1);
      for (std::uint32_t next = row + 1; next <= look_end; ++next)
        drops |= cell_z - column_low(next) >
                 rise_per_metre * static_cast<float>(next - row) * columns.radial_m + threshold;
      if (continues && !stacked && !climbs && !drops) {
        if (!followed_any) std::fill(limit, limit + size, -kNone), followed_any = true;
        column_limit[row] = cell_z + threshold;
        front.range_m = range, front.z_m = cell_z;
      } else {
        front = SlopeFront{};
      }
    }
    const std::int32_t last_filled =
        owned_here(bin) ? last_filled_of[column] : highest_row(filled_bits, first_cell, rows);
    if (last_filled > static_cast<std::int32_t>(last_followable))
      front_left_by(first_cell, last_filled, front);
    if (bin >= owned.first && bin < owned.second) front_out[bin] = front;
  }
  // Owned bins the area's points do not reach pass the nearer ring's front on.
  for (std::uint32_t bin = owned.first; bin < std::min(owned.second, azimuth_min); ++bin)
    front_out[bin] = front_in[bin];
  for (std::uint32_t bin = std::max(owned.first, azimuth_max + 1); bin < owned.second; ++bin)
    front_out[bin] = front_in[bin];
  if (!followed_any) return;
  // In two loops, as in label_area(): each point's cell limit (loads only), then its label (a
  // vector loop); in one they ran a point at a time.
  float* __restrict point_limit = point_pair;  // the pairs are spent
  for (std::uint32_t k = 0; k < n; ++k) point_limit[k] = limit[local[k]];
  for (std::uint32_t k = 0; k < n; ++k) {
    const bool classified = heights[k] == heights[k];
    point_label[k] |= static_cast<std::uint8_t>(classified & (z[k] <= point_limit[k]));
  }
}

}  // namespace plane_ground::detail
