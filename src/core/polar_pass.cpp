#include "polar_pass.h"

#include <limits>

#include <omp.h>

#include "fast_math.h"
#include "kernels/cpu.h"
#include "kernels/kernels.h"
#include "parallel.h"

namespace plane_ground::detail {

namespace {
constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);
}  // namespace

// The elevations (degrees, as seen from the origin) of points [0, n) of columns into the beam
// spacing's histogram (ElevationBins), as a vector loop for the bins, then the increments. Only
// beyond 5 m (nearer returns are skewed by the lasers' offsets from the sensor origin) and finite
// (NaN takes no bin); the ratio is taken on 1 elsewhere, so no lane divides by zero or overflows
// the cast.
PLANE_GROUND_VECTOR_CLONES
void add_elevations(const float* x, const float* y, const float* z, std::size_t n,
                    std::uint32_t* histogram) {
  using B = ElevationBins;
  constexpr std::size_t kChunk = 256;
  int bins[kChunk];
  for (std::size_t first = 0; first < n; first += kChunk) {
    const std::size_t m = std::min(kChunk, n - first);
    for (std::size_t k = 0; k < m; ++k) {
      const float px = x[first + k], py = y[first + k], pz = z[first + k];
      const float r = std::sqrt(px * px + py * py);
      const bool use = (r > 5.f) & (r <= std::numeric_limits<float>::max());
      const float elevation_deg = detail::atan_fast(use ? pz / r : 0.f) * (1.f / kDegToRad);
      const float bin = (elevation_deg - B::kLowestDeg) / B::kBinDeg;
      bins[k] = use ? static_cast<int>(bin) : -1;
    }
    for (std::size_t k = 0; k < m; ++k)
      if (bins[k] >= 0 && bins[k] < B::kBins) ++histogram[bins[k]];
  }
}

namespace {

// One block of step 1 (at most kBlock entries from `first`): coordinates gathered into columns,
// then a vector loop for the polar conversion and columns, then the areas' table lookups. With a
// `histogram`, the block's entries at multiples of `stride` are added to it (ElevationBins), from
// the coordinates and ranges already at hand: when the cloud is in the sensor frame, the beam
// spacing's histogram costs next to nothing here.
PLANE_GROUND_VECTOR_CLONES
void polar_block(const PointView& points, const EntryMap& map, std::size_t first, std::size_t n,
                 const AreaGrid& grid, const RingTable& rings, const ColumnGrid& columns,
                 std::uint32_t* area_ids, std::uint32_t* column_of, std::size_t stride,
                 std::uint32_t* histogram, std::uint32_t* count_tables) {
  float x[kBlock], y[kBlock], z[kBlock];
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = points.xyz(map.point(first + i));
    x[i] = p[0], y[i] = p[1], z[i] = p[2];
  }
  float range[kBlock], turns[kBlock];
  std::uint8_t finite[kBlock];
  for (std::size_t i = 0; i < n; ++i) {
    const float px = x[i], py = y[i], pz = z[i];
    const bool ok = is_return(px, py, pz);
    // Non-finite entries take the origin's area and column (valid ones), then are marked
    // kNoArea below; so no lane converts a NaN to an integer.
    const float r = ok ? std::sqrt(px * px + py * py) : 0.f;
    const float t = ok ? detail::azimuth_turns(px, py) : 0.f;
    range[i] = r, turns[i] = t, finite[i] = ok;
    column_of[i] = columns.cell(r, t);
  }
  lookup_areas(grid, rings, range, turns, finite, n, area_ids);
  if (count_tables != nullptr)
    AreaGroups::add_to_count(area_ids, static_cast<std::uint32_t>(n), grid.area_count(),
                             count_tables);
  if (histogram == nullptr) return;
  // The sampled entries (non-finite ones as NaN, which no bin takes), then their elevations.
  float sampled_x[kBlock], sampled_y[kBlock], sampled_z[kBlock];
  std::size_t m = 0;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = (stride - first % stride) % stride; i < n; i += stride, ++m) {
    sampled_x[m] = finite[i] ? x[i] : kNaN, sampled_y[m] = y[i], sampled_z[m] = z[i];
  }
  add_elevations(sampled_x, sampled_y, sampled_z, m, histogram);
}

}  // namespace

bool assign_areas(const PointView& points, const EntryMap& map, const AreaGrid& grid,
                  const ColumnGrid& columns, bool with_histogram, int threads, WorkspaceData& ws) {
  // On one thread the blocks count their areas too, while the ids are in cache (the sort's
  // counting pass, AreaGroups::count(), then only sums the tables). On several, the blocks are
  // not the sort's slices.
  std::uint32_t* count_tables =
      threads <= 1 ? ws.groups.start_count(grid.area_count(), 1) : nullptr;
  ws.area_ids.resize(map.entry_count);
  ws.column_of.resize(map.entry_count);
  const auto blocks = static_cast<std::int64_t>((map.entry_count + kBlock - 1) / kBlock);
  std::uint32_t* area_ids = ws.area_ids.data();
  std::uint32_t* column_of = ws.column_of.data();
  const auto rows = static_cast<std::size_t>(std::max(1, threads));
  constexpr auto kBins = static_cast<std::size_t>(ElevationBins::kBins);
  if (with_histogram) ws.elevation_histogram.assign(rows * kBins, 0);
  const std::size_t stride = ElevationBins::stride(map.entry_count);
  const RingTable rings = RingTable::make(grid);
  detail::parallel_for(blocks, threads, [&](std::int64_t block) {
    const std::size_t first = static_cast<std::size_t>(block * kBlock);
    const std::size_t n = std::min<std::size_t>(kBlock, map.entry_count - first);
    // On one thread the loop is serial: omp_get_thread_num() would be the caller's own.
    const auto row = static_cast<std::size_t>(threads > 1 ? omp_get_thread_num() : 0);
    std::uint32_t* histogram =
        with_histogram ? ws.elevation_histogram.data() + row * kBins : nullptr;
    polar_block(points, map, first, n, grid, rings, columns, area_ids + first, column_of + first,
                stride, histogram, count_tables);
  });
  for (std::size_t row = 1; with_histogram && row < rows; ++row)
    for (std::size_t bin = 0; bin < kBins; ++bin)
      ws.elevation_histogram[bin] += ws.elevation_histogram[row * kBins + bin];
  return count_tables != nullptr;
}

}  // namespace plane_ground::detail
