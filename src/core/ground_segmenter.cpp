#include <plane_ground/ground_segmenter.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Eigen/Geometry>
#include <string>
#include <type_traits>

#include <omp.h>

#include "buffers_impl.h"
#include "compress_table.h"
#include "core_support.h"
#include "fast_math.h"
#include "mount.h"
#include "parallel.h"
#include "workspace.h"

#if PLANE_GROUND_HAVE_AVX2_PATHS
#include <immintrin.h>
#endif

namespace plane_ground {

namespace detail {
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
}  // namespace detail

namespace {

constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);

using detail::AreaGroups;
using detail::AreaScratch;
using detail::CoordinateColumns;
using detail::EntryMap;
using detail::SlopeFront;
using detail::WorkspaceData;

// steady_clock for the step times: a few tens of nanoseconds per reading, seven per call.
using Clock = std::chrono::steady_clock;
double since(Clock::time_point& start) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - start).count();
  start = now;
  return ms;
}

// Everything one area's fit needs to know, read-only.
struct AreaContext {
  const PlaneFitParams& params;
  const Eigen::Vector3f& reference_normal;
  float min_range_m;
  float max_range_m;
  float ground_height_m;  // the sensor's height above the ground in use: the prior or the estimate
  float rise_per_metre;   // slope following's steepest rise: tan(max_slope_deg), once per scan
};

// Column of a point for the vertical-structure check (step 5): a thin polar cell (azimuth x range),
// so that the points of one vertical surface seen by successive beams share it. A cell is kept as
// its range bin and azimuth bin packed in 16 bits each; the check runs area by area (label_area())
// on the bins the area's points span. Ranges beyond 65534 range bins (6.5 km at the default 0.2 m)
// share the last one.
struct ColumnGrid {
  std::uint32_t azimuth_bins, radial_bins;
  float radial_m;
  static ColumnGrid make(const PlaneFitParams& prm, float max_range_m) {
    // validate() keeps column_azimuth_deg >= 0.01: at most 36000 azimuth bins.
    const auto azimuth_bins = static_cast<std::uint32_t>(std::ceil(360.f / prm.column_azimuth_deg));
    const auto radial_bins = static_cast<std::uint32_t>(
        std::min(std::ceil(max_range_m / prm.column_radial_m) + 1.f, 65535.f));
    return {azimuth_bins, radial_bins, prm.column_radial_m};
  }
  /// The packed cell (range bin << 16 | azimuth bin) of a range (m, >= 0, finite or +infinity) and
  /// an azimuth in [0, 1) turns. Branch-free, so a loop over points vectorises. The range is
  /// clamped as a float: for a huge or infinite range the cast would be undefined.
  std::uint32_t cell(float range, float azimuth_turns) const {
    const auto radial =
        static_cast<std::int32_t>(std::min(range / radial_m, static_cast<float>(radial_bins - 1)));
    const auto azimuth =
        std::min(static_cast<std::int32_t>(azimuth_turns * static_cast<float>(azimuth_bins)),
                 static_cast<std::int32_t>(azimuth_bins - 1));
    return static_cast<std::uint32_t>(radial) << 16 | static_cast<std::uint32_t>(azimuth);
  }
};

// Step 1, block by block: the block's coordinates gathered into columns (whatever the cloud's point
// stride or index list), then each entry's area id (kNoArea for non-finite coordinates: never
// ground) and its column, from one polar conversion per point, as a vector loop over the block;
// the table lookups of the area follow from the block's ranges and azimuths. Only the ids are
// stored: the counting sort reads the cloud once more, which costs less memory traffic than a
// copy of every coordinate.
constexpr std::int64_t kBlock = 256;

// The elevation histogram the beam spacing is read from (estimate_beam_spacing()): 0.1-degree bins
// over -45 .. +45 degrees, filled from every `stride`-th entry (entry number a multiple of it).
// About kSamples entries are plenty, and the stride is odd: scans are often stored firing by
// firing, beams interleaved in groups of a power of two, and an even stride would see only every
// other beam (and double the spacing).
struct ElevationBins {
  static constexpr float kBinDeg = 0.1f, kLowestDeg = -45.f;
  static constexpr int kBins = 900;
  static constexpr std::size_t kSamples = 16384;
  static std::size_t stride(std::size_t entry_count) {
    return std::max<std::size_t>(1, entry_count / kSamples) | 1u;
  }
};

// The area lookup of a layout of at most kMaxRings rings, for the AVX2 kernel below: a range's
// ring is the number of inner rings' outer radii at or under it (what AreaGrid::ring_of() finds
// through its slot table), and a ring's first area and sector count are looked up in registers.
// The ring count is found in two steps over the (ascending) boundaries b[0..14]: the group g of
// four it lies in, from the 3 boundaries b[3], b[7], b[11], then 4g plus how many of the group's
// b[4g], b[4g+1], b[4g+2] lie at or under it, picked by g in registers: 6 comparisons instead of
// one per boundary. Missing boundaries are NaN, which no range reaches (an ordered comparison with
// NaN is false), so the count is the same as one comparison per boundary.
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

void lookup_areas_scalar(const AreaGrid& grid, const float* range, const float* turns,
                         const std::uint8_t* finite, std::size_t first, std::size_t n,
                         std::uint32_t* area_ids) {
  for (std::size_t i = first; i < n; ++i) {
    const std::uint32_t area = grid.area_of_polar(range[i], turns[i]);
    area_ids[i] = finite[i] ? area : AreaGrid::kNoArea;
  }
}

#if PLANE_GROUND_HAVE_AVX2_PATHS
// `count` plus one in the lanes where r >= boundary (a true comparison is all ones: -1).
__attribute__((target("avx2"))) inline __m256i count_if_at_or_over(__m256i count, __m256 r,
                                                                   __m256 boundary) {
  return _mm256_sub_epi32(count, _mm256_castps_si256(_mm256_cmp_ps(r, boundary, _CMP_GE_OQ)));
}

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
  lookup_areas_scalar(grid, range, turns, finite, i, n, area_ids);
}
#endif

void lookup_areas(const AreaGrid& grid, const RingTable& table, const float* range,
                  const float* turns, const std::uint8_t* finite, std::size_t n,
                  std::uint32_t* area_ids) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (table.usable && detail::avx2_kernels_enabled())
    return lookup_areas_avx2(grid, table, range, turns, finite, n, area_ids);
#endif
  lookup_areas_scalar(grid, range, turns, finite, 0, n, area_ids);
}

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

// One block of step 1 (at most kBlock entries from `first`): coordinates gathered into columns,
// then a vector loop for the polar conversion and columns, then the areas' table lookups. With a
// `histogram`, the block's entries at multiples of `stride` are added to it (ElevationBins), from
// the coordinates and ranges already at hand: when the cloud is in the sensor frame, the beam
// spacing's histogram costs next to nothing here.
PLANE_GROUND_VECTOR_CLONES
void polar_block(const PointView& points, const EntryMap& map, std::size_t first, std::size_t n,
                 const AreaGrid& grid, const RingTable& rings, const ColumnGrid& columns,
                 std::uint32_t* area_ids, std::uint32_t* column_of, std::size_t stride,
                 std::uint32_t* histogram) {
  float x[kBlock], y[kBlock], z[kBlock];
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = points.xyz(map.point(first + i));
    x[i] = p[0], y[i] = p[1], z[i] = p[2];
  }
  float range[kBlock], turns[kBlock];
  std::uint8_t finite[kBlock];
  for (std::size_t i = 0; i < n; ++i) {
    const float px = x[i], py = y[i], pz = z[i];
    // |v| <= max finds NaN and infinity in one comparison per coordinate.
    constexpr float kMax = std::numeric_limits<float>::max();
    const bool ok = (std::fabs(px) <= kMax) & (std::fabs(py) <= kMax) & (std::fabs(pz) <= kMax);
    // Non-finite entries take the origin's area and column (valid ones), then are marked
    // kNoArea below; so no lane converts a NaN to an integer.
    const float r = ok ? std::sqrt(px * px + py * py) : 0.f;
    const float t = ok ? detail::azimuth_turns(px, py) : 0.f;
    range[i] = r, turns[i] = t, finite[i] = ok;
    column_of[i] = columns.cell(r, t);
  }
  lookup_areas(grid, rings, range, turns, finite, n, area_ids);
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

// Step 1 over every entry; with `with_histogram`, the beam spacing's elevation histogram into
// ws.elevation_histogram too (one row per thread, summed in thread order: integers, exact).
void assign_areas(const PointView& points, const EntryMap& map, const AreaGrid& grid,
                  const ColumnGrid& columns, bool with_histogram, int threads, WorkspaceData& ws) {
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
                stride, histogram);
  });
  for (std::size_t row = 1; with_histogram && row < rows; ++row)
    for (std::size_t bin = 0; bin < kBins; ++bin)
      ws.elevation_histogram[bin] += ws.elevation_histogram[row * kBins + bin];
}

// The sensor frame of a cloud: p_sensor = to_sensor (p_cloud - origin).
struct SensorFrame {
  bool identity;
  Eigen::Matrix3f to_sensor;
  Eigen::Vector3f origin;
};

float estimate_beam_spacing(const std::uint32_t* histogram);  // below

// The points the mount estimate fits (ws.mount_points), in the sensor frame (about the sensor,
// whatever frame the cloud is in): about kMountPoints entries evenly spread through the entry list,
// those between min_range_m and max_range_m of the sensor. Returns their number.
std::size_t sample_mount_points(const PointView& points, const EntryMap& map,
                                const SensorFrame& sensor, float min_range_m, float max_range_m,
                                WorkspaceData& ws) {
  constexpr std::size_t kMountPoints = 512;
  // Every `every`-th entry of the beam spacing's sample (ElevationBins): its stride is odd, so the
  // points do not all come from every other beam of a cloud stored firing by firing.
  const std::size_t sample_stride = ElevationBins::stride(map.entry_count);
  const std::size_t sampled = (map.entry_count + sample_stride - 1) / sample_stride;
  const std::size_t stride = sample_stride * std::max<std::size_t>(1, sampled / kMountPoints);
  ws.mount_points.resize(map.entry_count / stride + 1);
  float *mx = ws.mount_points.x.data(), *my = ws.mount_points.y.data(),
        *mz = ws.mount_points.z.data();
  const float min_r2 = min_range_m * min_range_m, max_r2 = max_range_m * max_range_m;
  std::size_t kept = 0;
  for (std::size_t e = 0; e < map.entry_count; e += stride) {
    const float* raw = points.xyz(map.point(e));
    float x = raw[0], y = raw[1], z = raw[2];
    if (!sensor.identity) {
      const Eigen::Vector3f q = sensor.to_sensor * (Eigen::Vector3f(x, y, z) - sensor.origin);
      x = q.x(), y = q.y(), z = q.z();
    }
    const float r2 = x * x + y * y + z * z;  // false for NaN and infinity below
    if (r2 >= min_r2 && r2 <= max_r2) mx[kept] = x, my[kept] = y, mz[kept++] = z;
  }
  return kept;
}

// The beam spacing's sample of the scan, every ElevationBins::stride()-th entry in the sensor
// frame, into ws.elevation_sample (non-finite points left out), and with `with_histogram` its
// elevation histogram into ws.elevation_histogram: for a cloud not in the sensor frame, or to take
// the elevations about other origins and axes too (clearest_beam_spacing()).
void sample_elevations(const PointView& points, const EntryMap& map, const SensorFrame& sensor,
                       bool with_histogram, WorkspaceData& ws) {
  const std::size_t stride = ElevationBins::stride(map.entry_count);
  const std::size_t sampled = (map.entry_count + stride - 1) / stride;
  ws.elevation_sample.resize(sampled);
  float *ex = ws.elevation_sample.x.data(), *ey = ws.elevation_sample.y.data(),
        *ez = ws.elevation_sample.z.data();
  std::size_t finite = 0;
  for (std::size_t s = 0; s < sampled; ++s) {
    const float* raw = points.xyz(map.point(s * stride));
    float x = raw[0], y = raw[1], z = raw[2];
    constexpr float kMax = std::numeric_limits<float>::max();
    if (!((std::fabs(x) <= kMax) & (std::fabs(y) <= kMax) & (std::fabs(z) <= kMax))) continue;
    if (!sensor.identity) {
      const Eigen::Vector3f q = sensor.to_sensor * (Eigen::Vector3f(x, y, z) - sensor.origin);
      x = q.x(), y = q.y(), z = q.z();
    }
    ex[finite] = x, ey[finite] = y, ez[finite++] = z;
  }
  ws.elevation_sample_size = finite;
  if (!with_histogram) return;
  ws.elevation_histogram.assign(ElevationBins::kBins, 0);
  add_elevations(ex, ey, ez, finite, ws.elevation_histogram.data());
}

// How little beam structure an elevation histogram shows (lower: clearer): its entropy (nats)
// less that of the same histogram smoothed over a degree, i.e. minus the information it holds at
// scales finer than a degree. Beams stand out as narrow peaks, which the smoothing levels; a
// smeared histogram is smooth already. The plain entropy would not do: seen from an origin nearer
// the ground than the sensor, the ground's returns crowd towards 0 degrees, which lowers it without
// any beam showing (KITTI told a height 1 m low chose such an origin).
double histogram_blur(const std::uint32_t* histogram) {
  constexpr int kBins = ElevationBins::kBins, kHalfWindow = 5;  // 11 bins of 0.1 degrees
  double total = 0;
  for (int b = 0; b < kBins; ++b) total += histogram[b];
  if (total <= 0) return 0;
  double raw = 0, smooth = 0, window = 0;
  for (int b = 0; b < kHalfWindow && b < kBins; ++b) window += histogram[b];
  for (int b = 0; b < kBins; ++b) {
    if (b + kHalfWindow < kBins) window += histogram[b + kHalfWindow];
    if (b - kHalfWindow - 1 >= 0) window -= histogram[b - kHalfWindow - 1];
    if (histogram[b] > 0) {
      const double p = histogram[b] / total;
      raw -= p * std::log(p);
    }
    // The smoothed histogram, normalised: each bin the mean of its window.
    const double q = window / (2 * kHalfWindow + 1) / total;
    if (q > 0) smooth -= q * std::log(q);
  }
  return raw - smooth;
}

// The beam spacing (degrees) of the clearest of the elevation histograms taken about `candidates`
// origins with `candidates` axes (the sample points p seen as rotation (p - origin)): the one with
// the least blur (histogram_blur()), the first on a tie. Candidate 0 is the sensor frame itself,
// whose histogram is ws.elevation_histogram already; without `sensor_frame` it does not count (its
// origin lies on the ground). The sensor's beams lie on cones about its own axis and origin; a
// cloud rotated away from the sensor's axes, or whose origin is not the sensor, smears them
// (nuScenes frames in a vehicle frame: 0.67 degrees instead of 1.30; rotated 20 degrees about x:
// 0.48).
float clearest_beam_spacing(const Eigen::Matrix3f* rotations, const Eigen::Vector3f* origins,
                            const bool* refine_axes, std::size_t candidates, bool sensor_frame,
                            WorkspaceData& ws) {
  float best = 0.f;
  double best_blur = std::numeric_limits<double>::infinity();
  if (sensor_frame) {
    best = estimate_beam_spacing(ws.elevation_histogram.data());
    if (candidates <= 1) return best;
    best_blur = histogram_blur(ws.elevation_histogram.data());
  }
  const float *x = ws.elevation_sample.x.data(), *y = ws.elevation_sample.y.data(),
              *z = ws.elevation_sample.z.data();
  std::uint32_t histogram[ElevationBins::kBins];
  // The histogram of every `step`-th sample point seen with `rotation` about `origin`, a block of
  // points at a time.
  auto fill = [&](const Eigen::Matrix3f& rotation, const Eigen::Vector3f& origin,
                  std::size_t step) {
    std::fill(histogram, histogram + ElevationBins::kBins, 0u);
    float qx[kBlock], qy[kBlock], qz[kBlock];
    std::size_t m = 0;
    for (std::size_t k = 0; k < ws.elevation_sample_size; k += step) {
      const Eigen::Vector3f q = rotation * (Eigen::Vector3f(x[k], y[k], z[k]) - origin);
      qx[m] = q.x(), qy[m] = q.y(), qz[m++] = q.z();
      if (m == kBlock) add_elevations(qx, qy, qz, m, histogram), m = 0;
    }
    add_elevations(qx, qy, qz, m, histogram);
  };
  for (std::size_t c = 1; c < candidates; ++c) {
    Eigen::Matrix3f rotation = rotations[c];
    if (refine_axes[c]) {
      // Levelled axes are the ground's, which may lie a degree or two off the sensor's own: find
      // the sensor's by descending the blur in tilt, on a quarter of the sample, in steps of 1,
      // 0.5 and 0.25 degrees about the two horizontal axes.
      constexpr std::size_t kSearchStep = 4;
      fill(rotation, origins[c], kSearchStep);
      double here = histogram_blur(histogram);
      for (const float step_deg : {1.f, 0.5f, 0.25f}) {
        for (int moves = 0; moves < 4; ++moves) {
          bool moved = false;
          for (const Eigen::Vector3f& axis :
               {Eigen::Vector3f::UnitX().eval(), Eigen::Vector3f::UnitY().eval()}) {
            for (const float sign : {1.f, -1.f}) {
              const Eigen::Matrix3f tried =
                  Eigen::AngleAxisf(sign * step_deg * kDegToRad, axis).toRotationMatrix() *
                  rotation;
              fill(tried, origins[c], kSearchStep);
              const double blur = histogram_blur(histogram);
              if (blur < here) here = blur, rotation = tried, moved = true;
            }
          }
          if (!moved) break;
        }
      }
    }
    fill(rotation, origins[c], 1);
    const double blur = histogram_blur(histogram);
    if (blur < best_blur) best = estimate_beam_spacing(histogram), best_blur = blur;
  }
  return best;
}

// Every entry's point in the working frame (p_working = rotation p + shift), packed 3 floats per
// entry into `out`.
void transform_entries(const PointView& points, const EntryMap& map,
                       const Eigen::Matrix3f& rotation, const Eigen::Vector3f& shift, int threads,
                       std::vector<float>& out) {
  if (out.size() < 3 * map.entry_count) out.resize(3 * map.entry_count);
  float* o = out.data();
  const float r00 = rotation(0, 0), r01 = rotation(0, 1), r02 = rotation(0, 2);
  const float r10 = rotation(1, 0), r11 = rotation(1, 1), r12 = rotation(1, 2);
  const float r20 = rotation(2, 0), r21 = rotation(2, 1), r22 = rotation(2, 2);
  const float sx = shift.x(), sy = shift.y(), sz = shift.z();
  const auto blocks = static_cast<std::int64_t>((map.entry_count + kBlock - 1) / kBlock);
  detail::parallel_for(blocks, threads, [&](std::int64_t block) {
    const std::size_t first = static_cast<std::size_t>(block * kBlock);
    const std::size_t end = std::min<std::size_t>(first + kBlock, map.entry_count);
    for (std::size_t e = first; e < end; ++e) {
      const float* p = points.xyz(map.point(e));
      const float x = p[0], y = p[1], z = p[2];
      o[3 * e] = r00 * x + r01 * y + r02 * z + sx;
      o[3 * e + 1] = r10 * x + r11 * y + r12 * z + sy;
      o[3 * e + 2] = r20 * x + r21 * y + r22 * z + sz;
    }
  });
}

// The entries grouped by area (a stable counting sort: ascending within an area, so the order is
// deterministic), with their columns moved into the same area order. With several threads each
// takes a contiguous slice of the entries (AreaGroups::count() / place_slice()): the same order as
// one thread's.
//
// The coordinates are moved too (into ws.area_points) only with `copy_points`: on one thread,
// where the sort reads the cloud in order and the copy is the cheaper way to put an area's points
// side by side. On several, each area's fit gathers its own from the cloud into its thread's
// scratch (gather_area()) instead: the copy's 12 bytes per point of writes do not get faster on a
// second core of these machines, and its lines would have to move from one core's cache to the
// other's (docs/ARCHITECTURE.md, "Measured choices").
void sort_into_areas(const PointView& points, const EntryMap& map, std::uint32_t area_count,
                     bool copy_points, int threads, WorkspaceData& ws) {
  AreaGroups& groups = ws.groups;
  const std::uint32_t* area_ids = ws.area_ids.data();
  const auto n = static_cast<std::uint32_t>(ws.area_ids.size());
  const auto slices = static_cast<std::uint32_t>(std::max(1, threads));
  groups.count(area_ids, n, area_count, slices, threads);
  const std::uint32_t total = groups.offsets[area_count];
  if (ws.area_column.size() < total) ws.area_column.resize(total);
  std::uint32_t* entries = groups.entries.data();
  std::uint32_t* sorted_column = ws.area_column.data();
  const std::uint32_t* column_of = ws.column_of.data();
  if (copy_points) ws.area_points.resize(total);
  float *sx = ws.area_points.x.data(), *sy = ws.area_points.y.data(), *sz = ws.area_points.z.data();
  // `copy` is a compile-time flag, so the placement loop carries no test of it.
  auto place_all = [&](auto copy) {
    detail::parallel_for(slices, threads, [&](std::int64_t slice) {
      groups.place_slice(area_ids, n, area_count, static_cast<std::uint32_t>(slice), slices,
                         [&](std::uint32_t e, std::uint32_t position) {
                           entries[position] = e;
                           sorted_column[position] = column_of[e];
                           if constexpr (decltype(copy)::value) {
                             const float* p = points.xyz(map.point(e));
                             sx[position] = p[0], sy[position] = p[1], sz[position] = p[2];
                           }
                         });
    });
  };
  if (copy_points)
    place_all(std::true_type{});
  else
    place_all(std::false_type{});
}

// The points of area positions [begin, end) gathered from the cloud into `out` (x, y, z columns).
// An area's entries ascend, so the reads run through the cloud in order.
void gather_area(const PointView& points, const EntryMap& map, const std::uint32_t* entries,
                 std::uint32_t begin, std::uint32_t end, std::uint32_t stride,
                 CoordinateColumns& out, std::size_t at) {
  float *x = out.x.data() + at, *y = out.y.data() + at, *z = out.z.data() + at;
  // The runs of an area's entries jump through the cloud, beyond what the hardware prefetcher
  // follows: ask for the point kAhead entries on.
  constexpr std::uint32_t kAhead = 16;
  for (std::uint32_t k = begin; k < end; k += stride, ++x, ++y, ++z) {
    if (k + kAhead * stride < end)
      __builtin_prefetch(points.xyz(map.point(entries[k + kAhead * stride])));
    const float* p = points.xyz(map.point(entries[k]));
    *x = p[0], *y = p[1], *z = p[2];
  }
}

// The plane an area inherits when it cannot (or may not) use its own fit.
Plane borrowed(const Plane& prior, AreaStatus status, std::uint32_t area_points) {
  Plane plane = prior;
  plane.status = status;
  plane.area_point_count = area_points;
  plane.fit_point_count = 0;
  return plane;
}

// The `n` lowest of values[0..size) into `lowest`, ascending (n <= size), by insertion: cheap for
// the few dozen values it is given here.
void insert_lowest(const float* values, std::size_t size, std::size_t n, float* lowest) {
  std::size_t held = 0;
  for (std::size_t k = 0; k < size; ++k) {
    const float v = values[k];
    if (held == n && !(v < lowest[n - 1])) continue;
    std::size_t i = held < n ? held++ : n - 1;  // a full buffer drops its highest
    for (; i > 0 && lowest[i - 1] > v; --i) lowest[i] = lowest[i - 1];
    lowest[i] = v;
  }
}

// The values of values[0..size) at or under `bound` copied contiguously into `out` (room for
// size + 8: the AVX2 copy stores 8 lanes past the last kept value); returns their number.
std::size_t keep_at_most_scalar(const float* values, std::size_t first, std::size_t size,
                                float bound, std::size_t kept, float* out) {
  for (std::size_t i = first; i < size; ++i) {
    out[kept] = values[i];
    kept += values[i] <= bound;
  }
  return kept;
}

#if PLANE_GROUND_HAVE_AVX2_PATHS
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
  return keep_at_most_scalar(values, i, size, bound, kept, out);
}
#endif

std::size_t keep_at_most(const float* values, std::size_t size, float bound, float* out) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (detail::avx2_kernels_enabled()) return keep_at_most_avx2(values, size, bound, out);
#endif
  return keep_at_most_scalar(values, 0, size, bound, 0, out);
}

// Mean of the `count` lowest of `size` heights (above the prior): the area's lowest-point
// representative, summed lowest first. The count is small next to an area's points, so rather than
// partially sorting all of them: deal the heights out to `groups` groups (height i to group
// i % groups) and take each group's minimum; the count-th lowest of those minima bounds the
// count-th lowest height from above (count groups each hold a height at or under it). Only heights
// at or under the bound (usually not many more than the count) are copied out and selected from.
// The group minima are a vector loop (a row of `groups` heights at a time), the copy a branch-free
// compaction. `spare` has room for size + 8 values. Whatever the grouping, the result is the same:
// the count lowest heights, summed in ascending order.
PLANE_GROUND_VECTOR_CLONES
float lowest_point_height(const float* heights, std::size_t size, std::uint32_t count,
                          float* spare) {
  const std::size_t n = std::min<std::size_t>(count, size);
  // Four groups per wanted height (a multiple of 8, for the vector loop): a tight bound.
  constexpr std::size_t kGroupsPerHeight = 4, kMaxGroups = 256;
  // The insertion selection is for small counts; a large one sorts its candidates instead.
  constexpr std::size_t kMaxInserted = 32;
  const std::size_t groups = std::min((kGroupsPerHeight * n + 7) / 8 * 8, kMaxGroups);
  float bound = std::numeric_limits<float>::infinity();
  if (size >= groups && groups > n) {  // else every height is a candidate
    float minima[kMaxGroups];
    std::copy(heights, heights + groups, minima);
    // A select and an unconditional store (std::min on the element would be a conditional store,
    // which does not vectorise).
    auto take_row = [&](const float* row, std::size_t length) {
      for (std::size_t g = 0; g < length; ++g) {
        const float h = row[g], m = minima[g];
        minima[g] = h < m ? h : m;
      }
    };
    std::size_t i = groups;
    for (; i + groups <= size; i += groups) take_row(heights + i, groups);
    take_row(heights + i, size - i);
    if (n <= kMaxInserted) {
      float lowest_minima[kMaxInserted];
      insert_lowest(minima, groups, n, lowest_minima);
      bound = lowest_minima[n - 1];
    } else {
      std::nth_element(minima, minima + (n - 1), minima + groups);
      bound = minima[n - 1];
    }
  }
  const std::size_t kept = keep_at_most(heights, size, bound, spare);
  float sum = 0.f;
  if (n <= kMaxInserted) {
    float lowest[kMaxInserted];
    insert_lowest(spare, kept, n, lowest);
    for (std::size_t i = 0; i < n; ++i) sum += lowest[i];
  } else {
    std::nth_element(spare, spare + (n - 1), spare + kept);
    std::sort(spare, spare + n);
    for (std::size_t i = 0; i < n; ++i) sum += spare[i];
  }
  return sum / static_cast<float>(n);
}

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

// The candidates, with their heights, copied contiguously into scratch.x/y/z/height (room for
// area.size + kScreenOverhang); returns their number. Written unconditionally, kept or not: a
// branch-free compaction.
std::size_t screen_candidates_scalar(const Screen& screen, const PointColumns& area,
                                     std::size_t first, std::size_t kept, AreaScratch& scratch) {
  for (std::size_t k = first; k < area.size; ++k) {
    const float x = area.x[k], y = area.y[k], z = area.z[k];
    const float r2 = x * x + y * y;
    const float height = screen.height(x, y, z);
    scratch.x[kept] = x, scratch.y[kept] = y, scratch.z[kept] = z, scratch.height[kept] = height;
    kept += screen.keeps(r2, height);
  }
  return kept;
}

#if PLANE_GROUND_HAVE_AVX2_PATHS
// The same, 8 points at a time: the lanes' kept mask picks a permutation (detail::kCompress) that
// moves the kept lanes to the front, and the 8 lanes are stored at the next free slot. Every lane's
// height is computed as the scalar code computes it (products and sums in the same order, no
// fused multiply-add), so both give the same candidates, bit for bit. Without this, the scalar
// compaction is a chain through its store index, one point at a time.
__attribute__((target("avx2,popcnt"))) std::size_t screen_candidates_avx2(const Screen& screen,
                                                                          const PointColumns& area,
                                                                          AreaScratch& scratch) {
  const __m256 nx = _mm256_set1_ps(screen.nx), ny = _mm256_set1_ps(screen.ny),
               nz = _mm256_set1_ps(screen.nz), nd = _mm256_set1_ps(screen.nd),
               inverse_nz = _mm256_set1_ps(screen.inverse_nz);
  const __m256 min_r2 = _mm256_set1_ps(screen.min_r2), max_r2 = _mm256_set1_ps(screen.max_r2),
               lowest = _mm256_set1_ps(screen.lowest), highest = _mm256_set1_ps(screen.highest);
  float *out_x = scratch.x.data(), *out_y = scratch.y.data(), *out_z = scratch.z.data(),
        *out_height = scratch.height.data();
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
  return screen_candidates_scalar(screen, area, k, kept, scratch);
}

#endif

std::size_t screen_candidates(const Screen& screen, const PointColumns& area,
                              AreaScratch& scratch) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (detail::avx2_kernels_enabled()) return screen_candidates_avx2(screen, area, scratch);
#endif
  return screen_candidates_scalar(screen, area, 0, 0, scratch);
}

// Steps 2-4 for one area: screen the fitting points, fit iteratively, screen the normal and the
// step. `prior` is the ground already found: the nearer neighbour's plane (or the scan's ground
// prior for the first ring). Pure: returns the area's plane, touches only `scratch`.
PLANE_GROUND_VECTOR_CLONES
Plane fit_area(const AreaContext& ctx, const PointColumns& area, const Plane& prior,
               AreaScratch& scratch) {
  const auto entry_count = static_cast<std::uint32_t>(area.size);
  const PlaneFitParams& prm = ctx.params;
  const bool screen = prm.enable_fitting_point_screening;
  const float prediction_margin =
      screen ? prm.prediction_margin_m : std::numeric_limits<float>::infinity();

  // Candidates: points inside the fitting range and, when screening, neither deep below the
  // predicted ground (reflections, docs/ARCHITECTURE.md step 2) nor far above it (cue 2: the ground
  // already found, so a car roof cannot seed the plane). Gathered once, contiguously, with their
  // height above the prior, so the iterations below stream through them. Height above the prior =
  // signed distance / n.z (n.z > 0: the prior passed normal screening).
  const float nx = prior.normal.x(), ny = prior.normal.y(), nz = prior.normal.z(), nd = prior.d;
  const float inverse_nz = 1.f / std::max(nz, 1e-3f);
  const float min_r2 = ctx.min_range_m * ctx.min_range_m,
              max_r2 = ctx.max_range_m * ctx.max_range_m;
  const float lowest_height =
      screen ? -prm.reflection_depth_m : -std::numeric_limits<float>::infinity();
  scratch.reserve_points(entry_count + kScreenOverhang);
  const Screen screening{
      nx, ny, nz, nd, inverse_nz, min_r2, max_r2, lowest_height, prediction_margin};
  const std::size_t kept = screen_candidates(screening, area, scratch);
  if (kept < prm.min_fit_points) return borrowed(prior, AreaStatus::kBorrowed, entry_count);
  const PointColumns candidates{scratch.x.data(), scratch.y.data(), scratch.z.data(), kept};

  // Cue 1: the average height of the lowest points.
  float seed_ceiling = std::numeric_limits<float>::infinity();
  if (screen) {
    seed_ceiling = lowest_point_height(scratch.height.data(), kept, prm.lowest_point_count,
                                       scratch.lowest.data()) +
                   prm.seed_height_margin_m;
  }

  // Points on one scan line (a far ring, a narrow strip) fix a plane's tilt only along the line:
  // across it the fit is free to tip. Such a fit keeps the prior's normal and takes only its
  // height from the points. A strip up a wall is thin too, but its fit stands steep: that one is
  // left to the normal screening.
  const float min_spread2 = prm.min_fit_spread_m * prm.min_fit_spread_m;
  const float steepest_line_fit = prm.max_normal_angle_deg * kDegToRad;
  auto fit = [&](const CovarianceAccumulator& points) {
    Plane plane = fit_plane(points);
    if (plane.fit_point_count >= 3 && plane.eigenvalues[1] < min_spread2 &&
        normal_angle(plane, prior.normal) < steepest_line_fit) {
      plane.normal = prior.normal;
      plane.d = -plane.normal.dot(plane.centroid);
    }
    return plane;
  };
  auto fit_from_seeds = [&](float ceiling) {
    Plane plane = fit(accumulate_below(candidates, scratch.height.data(), ceiling));
    // Step 3: refit to the points within the distance threshold of the current plane (Fig. 11).
    for (std::uint32_t it = 1;
         it < prm.fit_iterations && plane.fit_point_count >= prm.min_fit_points; ++it) {
      const CovarianceAccumulator inliers =
          accumulate_near_plane(candidates, plane, prm.distance_threshold_m);
      if (inliers.count() < prm.min_fit_points) break;
      // As many inliers with the same mean as the plane was fitted to: the same set again, in
      // all likelihood, so the fit has converged and refitting would repeat it.
      if (inliers.count() == plane.fit_point_count &&
          inliers.mean().cast<float>() == plane.centroid)
        break;
      plane = fit(inliers);
    }
    return plane;
  };

  Plane plane = fit_from_seeds(seed_ceiling);
  if (plane.fit_point_count < prm.min_fit_points)
    return borrowed(prior, AreaStatus::kBorrowed, entry_count);

  if (prm.enable_normal_screening) {
    const float max_angle = prm.max_normal_angle_deg * kDegToRad;
    if (normal_angle(plane, ctx.reference_normal) > max_angle && screen) {
      // Step 4, tightened screening: a tilted fit usually means wall or object points got in; refit
      // on the lowest points only before giving up on the area.
      plane = fit_from_seeds(seed_ceiling - 0.5f * prm.seed_height_margin_m);
    }
    if (plane.fit_point_count < prm.min_fit_points ||
        normal_angle(plane, ctx.reference_normal) > max_angle)
      return borrowed(prior, AreaStatus::kRejectedNormal, entry_count);
    // A plane much higher or lower than the neighbour predicts here is other ground (a roof, a
    // platform) or a bad fit, not the continuation of the ground already found.
    // Lower ground (an embankment, a ditch) cannot be a roof or a platform: only the reflection
    // depth bounds a step down.
    const float step = plane.centroid.z() - prior.height_at(plane.centroid.x(), plane.centroid.y());
    if (step > prm.max_height_step_m || step < -prm.reflection_depth_m)
      return borrowed(prior, AreaStatus::kRejectedHeight, entry_count);
  }
  plane.status = AreaStatus::kFitted;
  plane.area_point_count = entry_count;
  return plane;
}

// The scan's ground prior for the first ring: a plane fitted to the lowest points all around the
// sensor in the first ring, so that a tilted mount or a sensor height a little off still starts the
// ring-to-ring chain on the real ground. Falls back to z = -ground height. The sectors' local fits
// run on up to `threads` threads, each summing its inliers; the sums are merged in sector order, so
// the plane is the same on any number of threads.
Plane estimate_ground_prior(const AreaContext& ctx, const AreaGrid& grid, const PointView& cloud,
                            const EntryMap& map, WorkspaceData& ws, int threads) {
  const PlaneFitParams& prm = ctx.params;
  const Plane horizontal = horizontal_plane(ctx.ground_height_m);
  if (!prm.enable_fitting_point_screening) return horizontal;
  // Every kStride-th point of an area is plenty for one plane across the whole first ring, and the
  // first ring holds a third of a scan's points.
  constexpr std::uint32_t kStride = 4;
  const Ring& ring = grid.rings().front();
  const AreaGroups& groups = ws.groups;
  ws.prior_inliers.resize(ring.sectors);
  detail::parallel_for_dynamic(ring.sectors, threads, [&](std::int64_t sector) {
    const std::uint32_t a = ring.first_area + static_cast<std::uint32_t>(sector);
    const std::uint32_t begin = groups.begin(a), end = groups.end(a);
    const std::uint32_t sample_size = (end - begin + kStride - 1) / kStride;
    // The sample goes into the thread's scratch, where the fit reads it from cache.
    AreaScratch& scratch = ws.scratch[threads > 1 ? omp_get_thread_num() : 0];
    scratch.area.resize(sample_size);
    gather_area(cloud, map, groups.entries.data(), begin, end, kStride, scratch.area, 0);
    const PointColumns sample = scratch.area.view(0, sample_size);
    const Plane local = fit_area(ctx, sample, horizontal, scratch);
    // The sector's inliers: its sample points in the fitting range near its local plane.
    ws.prior_inliers[sector] = local.status == AreaStatus::kFitted
                                   ? accumulate_near_plane(sample, local, prm.distance_threshold_m,
                                                           ctx.min_range_m, ctx.max_range_m)
                                   : CovarianceAccumulator{};
  });
  CovarianceAccumulator acc;
  for (std::uint32_t s = 0; s < ring.sectors; ++s) acc.merge(ws.prior_inliers[s]);
  Plane prior = fit_plane(acc);
  if (prior.fit_point_count < prm.min_fit_points ||
      normal_angle(prior, Eigen::Vector3f::UnitZ()) > prm.max_normal_angle_deg * kDegToRad ||
      std::fabs(prior.height_at(0.f, 0.f) + ctx.ground_height_m) > prm.prediction_margin_m)
    return horizontal;
  prior.status = AreaStatus::kFitted;
  return prior;
}

// The sensor's vertical beam spacing (degrees), read off the scan's elevation histogram
// (ElevationBins, filled by the polar pass): the elevation angles of the returns pile up at the
// beams' elevations, so the histogram's peaks are the beams and their median spacing is the beam
// spacing. A few thousand returns beyond 5 m suffice (nearer ones are skewed by the lasers' offsets
// from the sensor origin). 0 when the scan shows no beam structure (fewer than half of the
// neighbouring peaks separated by a valley under half their height).
float estimate_beam_spacing(const std::uint32_t* histogram) {
  using B = ElevationBins;
  constexpr float kBinDeg = B::kBinDeg;
  constexpr int kBins = B::kBins;
  // Smooth with [1 2 1] so that a beam whose returns straddle two bins makes one peak.
  float smooth[kBins];
  float occupied_sum = 0.f;
  int occupied = 0;
  for (int i = 0; i < kBins; ++i) {
    const float previous = i > 0 ? static_cast<float>(histogram[i - 1]) : 0.f;
    const float next = i + 1 < kBins ? static_cast<float>(histogram[i + 1]) : 0.f;
    smooth[i] = previous + 2.f * static_cast<float>(histogram[i]) + next;
    if (smooth[i] > 0.f) occupied_sum += smooth[i], ++occupied;
  }
  if (occupied == 0) return 0.f;
  const float floor = 0.5f * occupied_sum / static_cast<float>(occupied);
  constexpr int kHalfWindow = 2;
  float spacing[kBins];
  int peaks = 0, last_peak = -1, separated = 0;
  for (int i = kHalfWindow; i < kBins - kHalfWindow; ++i) {
    const float h = smooth[i];
    if (h < floor || !(h > smooth[i - 1])) continue;
    bool is_max = true;
    for (int k = -kHalfWindow; k <= kHalfWindow && is_max; ++k) is_max = smooth[i + k] <= h;
    if (!is_max) continue;
    if (last_peak >= 0) {
      spacing[peaks++] = static_cast<float>(i - last_peak) * kBinDeg;
      // Beams leave a valley between them; the ripples of a cloud without beams do not.
      float valley = h;
      for (int k = last_peak + 1; k < i; ++k) valley = std::min(valley, smooth[k]);
      separated += valley < 0.9f * std::min(h, smooth[last_peak]);
    }
    last_peak = i;
  }
  if (peaks < 3 || 2 * separated < peaks) return 0.f;
  std::nth_element(spacing, spacing + peaks / 2, spacing + peaks);
  return spacing[peaks / 2];
}

// An area's labels written to its entries: labels[entries[k]] = point_label[k]. Scans come beam
// by beam, so an area's entries run in consecutive numbers (KITTI: 20 on average, many longer);
// where 8 of them do, their labels go in one 8-byte store rather than 8 byte stores.
void scatter_labels(const std::uint32_t* entries, const std::uint8_t* point_label, std::uint32_t n,
                    std::uint8_t* labels) {
  std::uint32_t k = 0;
  for (; k + 8 <= n; k += 8) {
    if (entries[k + 7] - entries[k] == 7) {  // ascending and distinct, so consecutive
      std::memcpy(labels + entries[k], point_label + k, 8);
    } else {
      for (std::uint32_t j = k; j < k + 8; ++j) labels[entries[j]] = point_label[j];
    }
  }
  for (; k < n; ++k) labels[entries[k]] = point_label[k];
}

// Step 5's first part, for one area right after its fit (while its points are in cache), as a
// vector loop: each point's height above the area's plane, NaN when it is not classified (out of
// the fitting range with classify_out_of_range off), into the thread's scratch: a buffer that stays
// in cache, where a scan-long array would cost its write-back. Returns how many heights count for
// the column check (at or above the distance threshold, under the cap).
PLANE_GROUND_VECTOR_CLONES
std::uint32_t area_heights(const AreaContext& ctx, const Plane& plane, const PointColumns& area,
                           AreaScratch& scratch) {
  const float *x = area.x, *y = area.y, *z = area.z;
  const auto n = static_cast<std::uint32_t>(area.size);
  if (scratch.plane_height.size() < n) scratch.plane_height.resize(n);
  float* heights = scratch.plane_height.data();
  const float min_r2 = ctx.min_range_m * ctx.min_range_m;
  const float max_r2 = ctx.max_range_m * ctx.max_range_m;
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  const bool everywhere = ctx.params.classify_out_of_range;
  const float threshold = ctx.params.distance_threshold_m, cap = ctx.params.column_cap_m;
  constexpr float kNoHeight = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t above = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const float r2 = x[k] * x[k] + y[k] * y[k];
    const bool in_range = everywhere | ((r2 >= min_r2) & (r2 < max_r2));
    const float height = nx * x[k] + ny * y[k] + nz * z[k] + d;
    heights[k] = in_range ? height : kNoHeight;
    above += in_range & (height >= threshold) & (height < cap);
  }
  return above;
}

// The column grid's cells an area's points span (its box of range bins x azimuth bins; areas never
// wrap around azimuth 0) and each point's cell in it, into scratch.point_cell: the column check and
// slope following both work on this box, a few thousand cells in the thread's cache. Cells are
// numbered azimuth bin by azimuth bin (column * rows + row), so that slope following walks each
// bin's cells in order through memory.
struct CellBox {
  std::uint32_t radial_min = 0, azimuth_min = 0, width = 0, rows = 0;
  std::size_t size() const { return static_cast<std::size_t>(rows) * width; }
};

PLANE_GROUND_VECTOR_CLONES
CellBox area_cells(const std::uint32_t* cells, std::uint32_t n, AreaScratch& scratch) {
  // Branch-free minima and maxima.
  std::uint32_t radial_min = 0xFFFF, radial_max = 0, azimuth_min = 0xFFFF, azimuth_max = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t radial = cells[k] >> 16, azimuth = cells[k] & 0xFFFF;
    radial_min = std::min(radial_min, radial), radial_max = std::max(radial_max, radial);
    azimuth_min = std::min(azimuth_min, azimuth), azimuth_max = std::max(azimuth_max, azimuth);
  }
  const CellBox box{radial_min, azimuth_min, azimuth_max - azimuth_min + 1,
                    radial_max - radial_min + 1};
  // Each point's cell in the box, once, as a vector loop: the loops that use it are a load or a
  // store at a time.
  if (scratch.point_cell.size() < n) scratch.point_cell.resize(n);
  std::uint32_t* local = scratch.point_cell.data();
  for (std::uint32_t k = 0; k < n; ++k)
    local[k] = ((cells[k] & 0xFFFF) - azimuth_min) * box.rows + ((cells[k] >> 16) - radial_min);
  return box;
}

// Step 5 for one area, right after its fit and heights: a point is ground when it lies within the
// distance threshold above the area's plane, not deeper below it than max_depth_below_m, and
// (column check) not at the foot of a vertical structure: a wall's or a tyre's lowest returns lie
// within the threshold of the ground too, but in their column the next return above the threshold
// follows closely. A vertical structure's returns share their projection, and so their area: the
// columns are gathered per area, on a grid covering the bins the area's points span (a few thousand
// cells, in the thread's cache), never across areas. Writes the labels of the area's entries.
PLANE_GROUND_VECTOR_CLONES
void label_area(const AreaContext& ctx, const PointColumns& area, const CellBox& box,
                bool check_columns, float gap_per_metre, AreaScratch& scratch) {
  const PlaneFitParams& prm = ctx.params;
  // Indexed from the area's first position.
  const auto n = static_cast<std::uint32_t>(area.size);
  const float* heights = scratch.plane_height.data();
  const float threshold = prm.distance_threshold_m, depth = -prm.max_depth_below_m;
  if (scratch.point_label.size() < n) scratch.point_label.resize(n);
  std::uint8_t* point_label = scratch.point_label.data();
  // Without a height in any column, every column's floor is infinite: the check passes.
  if (!check_columns) {
    for (std::uint32_t k = 0; k < n; ++k)
      point_label[k] = (heights[k] < threshold) & (heights[k] > depth);
    return;
  }
  const std::size_t size = box.size();
  if (scratch.column_floor.size() < size) scratch.column_floor.resize(size);
  float* floor = scratch.column_floor.data();
  constexpr float kNone = std::numeric_limits<float>::infinity();
  std::fill(floor, floor + size, kNone);
  const std::uint32_t* local = scratch.point_cell.data();
  // The lowest height above the threshold (and under the cap) in each column. Neighbouring
  // entries often share a column, so one pass in order would wait on each update's store before
  // the next load; the area's four quarters are taken in turn instead (a minimum in any order is
  // the same; docs/ARCHITECTURE.md, "Measured choices").
  const float cap = prm.column_cap_m;
  auto lower_floor = [&](std::uint32_t k) {
    const float height = heights[k];
    const bool counts = (height >= threshold) & (height < cap);  // false for NaN
    float& lowest = floor[local[k]];
    lowest = std::min(lowest, counts ? height : kNone);
  };
  const std::uint32_t quarter = n / 4;
  for (std::uint32_t k = 0; k < quarter; ++k)
    lower_floor(k), lower_floor(quarter + k), lower_floor(2 * quarter + k),
        lower_floor(3 * quarter + k);
  for (std::uint32_t k = 4 * quarter; k < n; ++k) lower_floor(k);
  // The lowest non-ground return of the column right above the candidate: a surface rising from
  // it (a wall, a tyre), not an overhang with a gap beneath (a car body, a canopy). The gap a
  // rising surface leaves grows with range: successive beams hit it range x beam spacing apart.
  // Only here: an area without a column grid needs no gaps.
  // In three loops: each point's column floor (loads only), its label (a vector loop), the labels
  // written to the area's entries; one loop doing all three ran a point at a time.
  const float *x = area.x, *y = area.y;
  const float min_gap = prm.column_gap_m;
  if (scratch.point_floor.size() < n) scratch.point_floor.resize(n);
  float* column_floor = scratch.point_floor.data();
  for (std::uint32_t k = 0; k < n; ++k) column_floor[k] = floor[local[k]];
  for (std::uint32_t k = 0; k < n; ++k) {
    const float height = heights[k];
    const float gap = std::max(min_gap, gap_per_metre * std::sqrt(x[k] * x[k] + y[k] * y[k]));
    point_label[k] = (height < threshold) & (height > depth) & (column_floor[k] - height >= gap);
  }
}

// The azimuth bins of the column grid whose centres lie in sector `sector` of a ring of `sectors`:
// [first, end). Every bin has exactly one owner per ring, whatever the layout.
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

// Slope following's cells as bits (bit c of byte c / 8, from the lowest): which hold returns
// (lowest z finite) and which of those could be followed (highest z within `threshold` of the
// lowest; a cell labelled ground has +infinity). From cell `first` (a multiple of 8) on; the bytes
// are written whole. As bits, a bin's rows are found with a few word operations rather than a
// branch per row, most of them mispredicted; and the AVX2 kernel takes 8 cells per comparison.
void cell_bits_scalar(const float* low, const float* top, std::size_t first, std::size_t size,
                      float threshold, std::uint8_t* filled, std::uint8_t* followable,
                      std::uint8_t* ground) {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  for (std::size_t byte = first / 8; byte * 8 < size; ++byte) {
    unsigned has_returns = 0, could_follow = 0, labelled = 0;
    for (std::size_t c = byte * 8; c < std::min(size, byte * 8 + 8); ++c) {
      const bool returns = low[c] != kNone;
      has_returns |= static_cast<unsigned>(returns) << (c % 8);
      could_follow |= static_cast<unsigned>(returns & (top[c] - low[c] <= threshold)) << (c % 8);
      labelled |= static_cast<unsigned>(top[c] == kNone) << (c % 8);
    }
    filled[byte] = static_cast<std::uint8_t>(has_returns);
    followable[byte] = static_cast<std::uint8_t>(could_follow);
    ground[byte] = static_cast<std::uint8_t>(labelled);
  }
}

#if PLANE_GROUND_HAVE_AVX2_PATHS
__attribute__((target("avx2"))) void cell_bits_avx2(const float* low, const float* top,
                                                    std::size_t size, float threshold,
                                                    std::uint8_t* filled, std::uint8_t* followable,
                                                    std::uint8_t* ground) {
  const __m256 none = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 limit = _mm256_set1_ps(threshold);
  std::size_t c = 0;
  for (; c + 8 <= size; c += 8) {
    const __m256 lowest = _mm256_loadu_ps(low + c), highest = _mm256_loadu_ps(top + c);
    const __m256 returns = _mm256_cmp_ps(lowest, none, _CMP_NEQ_OQ);
    const __m256 flat = _mm256_cmp_ps(_mm256_sub_ps(highest, lowest), limit, _CMP_LE_OQ);
    filled[c / 8] = static_cast<std::uint8_t>(_mm256_movemask_ps(returns));
    followable[c / 8] = static_cast<std::uint8_t>(_mm256_movemask_ps(_mm256_and_ps(returns, flat)));
    ground[c / 8] =
        static_cast<std::uint8_t>(_mm256_movemask_ps(_mm256_cmp_ps(highest, none, _CMP_EQ_OQ)));
  }
  cell_bits_scalar(low, top, c, size, threshold, filled, followable, ground);
}
#endif

void cell_bits(const float* low, const float* top, std::size_t size, float threshold,
               std::uint8_t* filled, std::uint8_t* followable, std::uint8_t* ground) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (detail::avx2_kernels_enabled())
    return cell_bits_avx2(low, top, size, threshold, filled, followable, ground);
#endif
  cell_bits_scalar(low, top, 0, size, threshold, filled, followable, ground);
}

// `count` (1-64) bits of `bits` from bit `offset` on, the first the lowest. Reads up to 9 bytes
// from byte offset / 8: the arrays carry that much padding.
std::uint64_t bits_at(const std::uint8_t* bits, std::size_t offset, std::uint32_t count) {
  std::uint64_t word;
  std::memcpy(&word, bits + offset / 8, sizeof word);
  const auto shift = static_cast<std::uint32_t>(offset % 8);
  word >>= shift;
  if (count + shift > 64) word |= static_cast<std::uint64_t>(bits[offset / 8 + 8]) << (64 - shift);
  return count == 64 ? word : word & ((std::uint64_t{1} << count) - 1);
}

// Slope following (step 5, after the column check; docs/ARCHITECTURE.md): ground that rises or
// falls steadily away from the plane of its area (an embankment, a ditch, a hillside beside the
// road) is followed along each azimuth bin of the column grid, outwards from the cells the plane
// labelled ground. A cell continues the ground when its lowest return lies within max_slope_deg of
// the last ground cell seen along the bin (see the walk below for the exact rule), its returns
// span no more than the distance threshold in height (a wall's, a car side's or a car body's over
// it do), and the next cell out does not climb steeply; its returns within the distance threshold
// of its lowest are ground. Any other cell ends the ground along the bin until the next labelled
// ground cell. The last ground cell of each bin is handed to the next ring through `front_out`
// (one per bin), read from `front_in` by the ring after.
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
  if (scratch.cell_low.size() < size)
    scratch.cell_low.resize(size), scratch.cell_top.resize(size), scratch.cell_limit.resize(size);
  // Per cell, all floats (a byte store may alias anything and keeps the loops below scalar): its
  // lowest z (empty: +infinity); its highest z, +infinity when its area's plane labelled any of
  // its points ground (empty: -infinity); the highest z of a point made ground by following
  // (none: -infinity; filled only once a cell is followed).
  float* __restrict low = scratch.cell_low.data();
  float* __restrict top = scratch.cell_top.data();
  float* __restrict limit = scratch.cell_limit.data();
  std::fill(low, low + size, kNone);
  std::fill(top, top + size, -kNone);
  const std::uint32_t* local = scratch.point_cell.data();
  const float* z = area.z;
  // Each point's contribution first, as vector loops (selects the compiler would otherwise turn
  // into branches in the scatter): its z for its cell's lowest and highest (+-infinity when not
  // classified; +infinity for the highest when labelled ground). Every point is classified when
  // classify_out_of_range is on (the default): then the lowest takes z itself.
  if (scratch.slope_point_z.size() < 2 * static_cast<std::size_t>(n))
    scratch.slope_point_z.resize(2 * static_cast<std::size_t>(n));
  float* __restrict low_z = scratch.slope_point_z.data();
  float* __restrict top_z = low_z + n;
  const float* lowest_z = z;
  if (!prm.classify_out_of_range) {
    for (std::uint32_t k = 0; k < n; ++k) low_z[k] = heights[k] == heights[k] ? z[k] : kNone;
    lowest_z = low_z;
  }
  // As bit operations: a select on the label became a branch, mispredicted half the time.
  std::uint32_t none_bits, below_bits;
  std::memcpy(&none_bits, &kNone, sizeof none_bits);
  const float below = -kNone;
  std::memcpy(&below_bits, &below, sizeof below_bits);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t ground = 0u - static_cast<std::uint32_t>(point_label[k] & 1);  // all ones
    const std::uint32_t classified = 0u - static_cast<std::uint32_t>(heights[k] == heights[k]);
    std::uint32_t bits;
    std::memcpy(&bits, z + k, sizeof bits);
    bits = (((bits & ~ground) | (none_bits & ground)) & classified) | (below_bits & ~classified);
    std::memcpy(top_z + k, &bits, sizeof bits);
  }
  auto add_point = [&](std::uint32_t k) {
    const std::uint32_t cell = local[k];
    low[cell] = std::min(low[cell], lowest_z[k]);
    top[cell] = std::max(top[cell], top_z[k]);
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
  cell_bits(low, top, size, threshold, filled_bits, followable_bits, ground_bits);
  const float rise_per_metre = ctx.rise_per_metre;
  constexpr std::uint32_t kLookAhead = 5;  // cells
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
    front = top[cell] == kNone ? SlopeFront{range, low[cell], range, low[cell]} : SlopeFront{};
  };
  // The owned bins' fronts as if nothing were followed; the walks below redo theirs.
  const std::uint32_t owned_first = std::max(owned.first, azimuth_min);
  const std::uint32_t owned_end = std::min(owned.second, azimuth_max + 1);
  for (std::uint32_t bin = owned_first; bin < owned_end; ++bin) {
    const std::size_t first_cell = static_cast<std::size_t>(bin - azimuth_min) * rows;
    SlopeFront front = front_in[bin];
    front_left_by(first_cell, highest_row(filled_bits, first_cell, rows), front);
    front_out[bin] = front;
  }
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
    const float* column_low = low + first_cell;
    const float* column_top = top + first_cell;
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
    // The rows with returns, through the bits (lowest_row()): no branch per empty cell.
    auto next_filled = [&](std::uint32_t row) {  // the first at or after `row`, or `rows`
      const std::int32_t found = lowest_row(filled_bits, first_cell, row, rows);
      return found < 0 ? rows : static_cast<std::uint32_t>(found);
    };
    for (std::uint32_t row = start; row <= last_followable; row = next_filled(row + 1)) {
      const float cell_z = column_low[row];
      const float range = range_of(row);
      if (column_top[row] == kNone) {  // labelled ground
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
      const bool stacked = column_top[row] - cell_z > threshold;
      // The foot of a surface rising steeply from the cell (a car's sill, a wall's plinth) is not
      // ground either: the next cell out along the bin would climb too fast.
      const std::uint32_t ahead = next_filled(row + 1);
      const bool climbs =
          ahead <= row + kLookAhead && ahead < rows &&
          column_low[ahead] - cell_z >
              rise_per_metre * static_cast<float>(ahead - row) * columns.radial_m + threshold;
      if (continues && !stacked && !climbs) {
        if (!followed_any) std::fill(limit, limit + size, -kNone), followed_any = true;
        column_limit[row] = cell_z + threshold;
        front.range_m = range, front.z_m = cell_z;
      } else {
        front = SlopeFront{};
      }
    }
    const std::int32_t last_filled = highest_row(filled_bits, first_cell, rows);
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
  for (std::uint32_t k = 0; k < n; ++k) {
    const bool classified = heights[k] == heights[k];
    point_label[k] |= static_cast<std::uint8_t>(classified & (z[k] <= limit[local[k]]));
  }
}

void ensure_grid(const PlaneFitParams& params, WorkspaceData& ws) {
  // Compared with the wanted layout without building it: copying the zones would allocate on every
  // call, and the steady state allocates nothing (docs/ARCHITECTURE.md).
  const bool divided = params.enable_area_division;
  const Zone single{params.layout.max_range_m(), 1, 1};  // effective_layout() without division
  const std::size_t zone_count = divided ? params.layout.zones.size() : 1;
  bool same = ws.grid_valid && ws.grid_layout.min_range_m == params.layout.min_range_m &&
              ws.grid_layout.zones.size() == zone_count;
  for (std::size_t z = 0; same && z < zone_count; ++z) {
    const Zone &a = ws.grid_layout.zones[z], &b = divided ? params.layout.zones[z] : single;
    same = a.outer_radius_m == b.outer_radius_m && a.rings == b.rings && a.sectors == b.sectors;
  }
  if (same) return;
  const AreaLayout layout = params.effective_layout();
  ws.grid = AreaGrid(layout);
  ws.grid_layout = layout;
  ws.grid_valid = true;
  // Each area's neighbour in the nearer ring: the area holding its centre azimuth.
  const AreaGrid& grid = ws.grid;
  ws.nearer_neighbour.assign(grid.area_count(), AreaGrid::kNoArea);
  for (std::uint32_t area = grid.rings().front().sectors; area < grid.area_count(); ++area)
    ws.nearer_neighbour[area] = grid.area_at(grid.ring_of_area(area) - 1, grid.area_azimuth(area));
}

// Whether `threads` equal wedges of azimuth can be fitted independently: every ring's sectors
// split evenly into the wedges, and every area's nearer neighbour lies in its own wedge (true for
// the default layout and 2 threads: every zone has an even number of sectors).
bool wedges_are_independent(const AreaGrid& grid, const std::vector<std::uint32_t>& neighbour,
                            int threads) {
  const auto t = static_cast<std::uint32_t>(threads);
  for (const Ring& ring : grid.rings())
    if (ring.sectors % t != 0) return false;
  auto wedge = [&](std::uint32_t area) {
    const Ring& ring = grid.rings()[grid.ring_of_area(area)];
    return (area - ring.first_area) / (ring.sectors / t);
  };
  for (std::uint32_t area = grid.rings().front().sectors; area < grid.area_count(); ++area)
    if (wedge(area) != wedge(neighbour[area])) return false;
  return true;
}

// Steps 1-5 on the cloud in the working frame (sensor at the origin, the ground roughly level
// ground_height_m below it). `beam_spacing()` gives the beam spacing once the polar pass is done
// (which fills the elevation histogram when `histogram_in_polar_pass`).
template <typename BeamSpacing>
void segment_in_working_frame(const PointView& points, const EntryMap& map,
                              const PlaneFitParams& params, float ground_height_m,
                              bool histogram_in_polar_pass, BeamSpacing&& beam_spacing, int threads,
                              WorkspaceData& ws, SegmentationResult& result) {
  const AreaGrid& grid = ws.grid;
  // Step 1: area division, then a counting sort by area.
  const ColumnGrid columns = ColumnGrid::make(params, grid.max_range_m());
  Clock::time_point mark = Clock::now();
  SegmentationResult::StepTimes& step_ms = result.step_ms;
  assign_areas(points, map, grid, columns, histogram_in_polar_pass, threads, ws);
  step_ms.areas_ms = since(mark);
  const bool copy_points = threads <= 1;
  sort_into_areas(points, map, grid.area_count(), copy_points, threads, ws);
  step_ms.sort_ms = since(mark);
  result.non_finite_count = static_cast<std::uint32_t>(map.entry_count - ws.groups.entries.size());
  // The column check's gap (step 5) needs the beam spacing before the first area is labelled, and
  // the fits need the ground prior.
  result.beam_spacing_deg = beam_spacing();
  step_ms.beam_ms = since(mark);
  Eigen::Vector3f reference = Eigen::Vector3f::UnitZ();
  AreaContext ctx{params,
                  reference,
                  grid.min_range_m(),
                  grid.max_range_m(),
                  ground_height_m,
                  std::tan(params.max_slope_deg * kDegToRad)};
  const Plane prior = estimate_ground_prior(ctx, grid, points, map, ws, threads);
  step_ms.prior_ms = since(mark);
  const float gap_per_metre = params.column_gap_beams * result.beam_spacing_deg * kDegToRad;

  // Steps 2-5, area by area from the sensor outwards: each area is screened against the plane of
  // its nearer neighbour, fitted, and its points labelled.
  if (params.estimate_reference_normal && prior.status == AreaStatus::kFitted)
    reference = prior.normal;
  result.reference_normal = reference;

  result.planes.assign(grid.area_count(), Plane{});
  result.ground.assign(map.entry_count, 0);  // non-finite entries are in no area: never ground
  std::uint8_t* labels = result.ground.data();
  // Slope following's fronts: per ring, per azimuth bin of the column grid, (range, z).
  const bool follow = params.enable_slope_following;
  if (follow) ws.slope_fronts.resize(grid.rings().size() * columns.azimuth_bins);
  auto front = [&](std::uint32_t ring) {
    return ws.slope_fronts.data() + static_cast<std::size_t>(ring) * columns.azimuth_bins;
  };
  auto pass_fronts_on = [&](std::uint32_t ring, std::uint32_t area) {
    const Ring& r = grid.rings()[ring];
    const auto owned = owned_azimuth_bins(area - r.first_area, r.sectors, columns.azimuth_bins);
    for (std::uint32_t bin = owned.first; bin < owned.second; ++bin)
      front(ring)[bin] = ring == 0 ? SlopeFront{} : front(ring - 1)[bin];
  };
  auto fit_one = [&](std::uint32_t ring, std::uint32_t area, AreaScratch& scratch) {
    const std::uint32_t begin = ws.groups.begin(area), end = ws.groups.end(area);
    // An empty area still passes its neighbour's plane on outwards (as kEmpty), so the chain of
    // ground already found is never cut by a gap in the scan.
    const Plane& neighbour = ring == 0 ? prior : result.planes[ws.nearer_neighbour[area]];
    if (begin == end) {
      result.planes[area] = borrowed(neighbour, AreaStatus::kEmpty, 0);
      if (follow) pass_fronts_on(ring, area);
      return;
    }
    PointColumns points_of_area;
    if (copy_points) {
      points_of_area = ws.area_points.view(begin, end - begin);
    } else {
      scratch.area.resize(end - begin);
      gather_area(points, map, ws.groups.entries.data(), begin, end, 1, scratch.area, 0);
      points_of_area = scratch.area.view(0, end - begin);
    }
    result.planes[area] = fit_area(ctx, points_of_area, neighbour, scratch);
    const std::uint32_t heights_above =
        area_heights(ctx, result.planes[area], points_of_area, scratch);
    const bool check_columns = params.enable_column_check && heights_above > 0;
    CellBox box;
    // Not in the first ring: its planes start from the scan's ground prior, and where vehicles
    // crowd the sensor they may lie on them (follow_slopes()).
    const bool follow_here = follow && ring > 0;
    if (check_columns || follow_here)
      box = area_cells(ws.area_column.data() + begin, end - begin, scratch);
    label_area(ctx, points_of_area, box, check_columns, gap_per_metre, scratch);
    if (follow && !follow_here) pass_fronts_on(ring, area);
    if (follow_here) {
      const Ring& r = grid.rings()[ring];
      follow_slopes(ctx, points_of_area, box, columns,
                    owned_azimuth_bins(area - r.first_area, r.sectors, columns.azimuth_bins),
                    gap_per_metre, front(ring - 1), front(ring), scratch);
    }
    scatter_labels(ws.groups.entries.data() + begin, scratch.point_label.data(), end - begin,
                   labels);
  };
  const auto ring_count = static_cast<std::uint32_t>(grid.rings().size());
  // Wedges hand slope fronts on along azimuth bins: a bin may not straddle two wedges.
  if (threads > 1 && wedges_are_independent(grid, ws.nearer_neighbour, threads) &&
      (!follow || columns.azimuth_bins % static_cast<std::uint32_t>(threads) == 0)) {
    // One wedge of azimuth per thread, each from the sensor outwards without waiting for the
    // others: an area's neighbour lies in its own wedge.
    detail::parallel_for(threads, threads, [&](std::int64_t wedge) {
      AreaScratch& scratch = ws.scratch[omp_get_thread_num()];
      for (std::uint32_t r = 0; r < ring_count; ++r) {
        const Ring& ring = grid.rings()[r];
        const std::uint32_t per_wedge = ring.sectors / static_cast<std::uint32_t>(threads);
        const std::uint32_t first = ring.first_area + static_cast<std::uint32_t>(wedge) * per_wedge;
        for (std::uint32_t area = first; area < first + per_wedge; ++area)
          fit_one(r, area, scratch);
      }
    });
  } else {
    // Ring by ring: the sectors of a ring in parallel, the rings in order.
    for (std::uint32_t r = 0; r < ring_count; ++r) {
      const Ring& ring = grid.rings()[r];
      detail::parallel_for_dynamic(ring.sectors, threads, [&](std::int64_t s) {
        fit_one(r, ring.first_area + static_cast<std::uint32_t>(s),
                ws.scratch[threads > 1 ? omp_get_thread_num() : 0]);
      });
    }
  }

  step_ms.fits_ms = since(mark);
}

// The diagnosis's counts and warnings, once the labels are known.
void diagnose(const PlaneFitParams& params, const SegmentationResult& result, ScanDiagnosis& d) {
  for (const Plane& plane : result.planes) {
    switch (plane.status) {
      case AreaStatus::kEmpty:
        ++d.empty_areas;
        break;
      case AreaStatus::kFitted:
        ++d.fitted_areas;
        break;
      case AreaStatus::kBorrowed:
        ++d.borrowed_areas;
        break;
      case AreaStatus::kRejectedNormal:
      case AreaStatus::kRejectedHeight:
        ++d.rejected_areas;
        break;
    }
  }
  const auto entries = static_cast<std::uint32_t>(result.ground.size());
  d.finite_count = entries - result.non_finite_count;
  d.ground_count =
      static_cast<std::uint32_t>(detail::count_nonzero(result.ground.data(), result.ground.size()));
  d.ground_fraction = d.finite_count > 0
                          ? static_cast<float>(d.ground_count) / static_cast<float>(d.finite_count)
                          : 0.f;
  d.beam_spacing_deg = result.beam_spacing_deg;
  // A handful of points is no scan to warn about.
  constexpr std::uint32_t kMinPoints = 100;
  auto raise = [&](ScanWarning w) { d.warnings |= static_cast<std::uint32_t>(w); };
  if (d.finite_count < kMinPoints) return;
  if (d.ground_count == 0) raise(ScanWarning::kNoGround);
  if (!d.estimate_found) raise(ScanWarning::kNoGroundPlaneFound);
  if (d.estimate_found &&
      std::fabs(d.estimated_height_m - d.configured_height_m) > params.mount_height_tolerance_m)
    raise(ScanWarning::kHeightFarFromConfigured);
  if (d.estimate_found && d.estimated_tilt_deg > params.max_normal_angle_deg)
    raise(ScanWarning::kTiltBeyondScreening);
  const std::uint32_t with_points = d.fitted_areas + d.borrowed_areas + d.rejected_areas;
  if (with_points >= 4 && 4 * d.fitted_areas < with_points) raise(ScanWarning::kMostAreasBorrowed);
}

}  // namespace

void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    Workspace& ws, SegmentationResult& result) {
  segment_ground(points, indices, params, params.sensor_pose, ws, result);
}

void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    const SensorPose& pose, Workspace& workspace, SegmentationResult& result) {
  params.validate();
  WorkspaceData& ws = workspace.data();
  const EntryMap map = detail::checked_entries("segment_ground", points, indices);
  if (map.entry_count > 0xFFFFFFF0u)
    throw std::invalid_argument("segment_ground: more than 4294967280 entries");
  ensure_grid(params, ws);
  const AreaGrid& grid = ws.grid;
  const int threads = detail::resolve_thread_count(params.num_threads);
  if (ws.scratch.size() < static_cast<std::size_t>(threads)) ws.scratch.resize(threads);
  Clock::time_point mark = Clock::now();

  // The mount: the sensor frame from the pose, then the ground's height and tilt from a sample of
  // the scan in it, against what the parameters say.
  const Eigen::Matrix3f pose_rotation = pose.rotation();
  const SensorFrame sensor{pose.is_identity(), pose_rotation.transpose(), pose.translation()};
  const std::size_t mount_count =
      sample_mount_points(points, map, sensor, grid.min_range_m(), grid.max_range_m(), ws);
  // The up axis the configuration implies, in the sensor frame: the cloud frame's z.
  const Eigen::Vector3f configured_up = sensor.to_sensor.col(2);
  const detail::MountEstimate estimate = detail::estimate_mount(
      ws.mount_points.view(0, mount_count), configured_up, params.sensor_height_m, threads);
  ScanDiagnosis& d = result.diagnosis;
  d = ScanDiagnosis{};
  d.configured_height_m = params.sensor_height_m;
  d.estimate_found = estimate.found;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  d.estimated_height_m = estimate.found ? estimate.height_m : kNaN;
  d.estimated_up = estimate.found ? estimate.up : configured_up;
  d.estimated_tilt_deg =
      estimate.found ? std::acos(std::clamp(estimate.up.dot(configured_up), -1.f, 1.f)) / kDegToRad
                     : kNaN;
  d.upside_down = estimate.found && estimate.up.dot(configured_up) < 0.f;
  const bool estimating = params.mount_estimation == MountEstimation::kEstimate && estimate.found;
  d.height_overridden = estimating && std::fabs(estimate.height_m - params.sensor_height_m) >
                                          params.mount_height_tolerance_m;
  d.used_height_m = d.height_overridden ? estimate.height_m : params.sensor_height_m;
  d.levelled = estimating && d.estimated_tilt_deg > params.mount_level_tilt_deg;

  // The working frame: the sensor at the origin, the cloud's axes, or (levelled) the axes turned by
  // the least rotation that takes the ground's normal to +z.
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  if (d.levelled) {
    const Eigen::Vector3f up_in_cloud = pose_rotation * estimate.up;
    rotation = Eigen::Quaternionf::FromTwoVectors(up_in_cloud, Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  }
  const Eigen::Vector3f shift = -(rotation * pose.translation());
  result.working_rotation = rotation;
  result.working_translation = shift;
  const bool transformed = d.levelled || !shift.isZero(0.f);
  if (transformed) transform_entries(points, map, rotation, shift, threads, ws.frame_points);
  result.step_ms.mount_ms = since(mark);

  // The beam spacing, from the elevations about the sensor. In the sensor frame the polar pass
  // fills their histogram; otherwise the sample is taken here. Where the scan contradicts the
  // configuration, the elevations are also taken as the other reading of it would have them: a
  // height overridden may be a frame whose origin is not the sensor (a base_link cloud: the sensor
  // sits the prior's height above the ground found), a tilt may be a cloud turned away from the
  // sensor's axes (then the levelled axes are the sensor's). The clearest beam structure wins.
  const bool estimate_beam = !(params.beam_spacing_deg > 0.f);
  const bool histogram_in_polar_pass = estimate_beam && sensor.identity && !transformed;
  const bool compare_readings = d.height_overridden || d.levelled;
  if (estimate_beam && (!histogram_in_polar_pass || compare_readings))
    sample_elevations(points, map, sensor, !histogram_in_polar_pass, ws);
  result.step_ms.sample_ms = since(mark);
  auto beam_spacing = [&]() -> float {
    if (!estimate_beam) return params.beam_spacing_deg;
    if (!compare_readings) return estimate_beam_spacing(ws.elevation_histogram.data());
    // An origin on the ground is no sensor's (a base_link frame), and seen from it the ground's
    // returns all pile up near 0 degrees, which no beam structure is.
    constexpr float kLowestSensor = 0.3f;  // m
    const bool origin_may_be_sensor =
        !(d.height_overridden && std::fabs(estimate.height_m) < kLowestSensor);
    // Candidate 0 is the sensor frame as configured; the others, (axes, origin, whether to
    // search the axes near them), in a fixed order.
    constexpr std::size_t kMaxCandidates = 4;
    Eigen::Matrix3f rotations[kMaxCandidates];
    Eigen::Vector3f origins[kMaxCandidates];
    bool refine_axes[kMaxCandidates];
    std::size_t candidates = 0;
    auto add = [&](const Eigen::Matrix3f& axes, const Eigen::Vector3f& origin, bool refine) {
      rotations[candidates] = axes, origins[candidates] = origin;
      refine_axes[candidates++] = refine;
    };
    const Eigen::Matrix3f sensor_axes = Eigen::Matrix3f::Identity();
    // A sample point q (sensor frame) in the levelled axes: p_working - shift = rotation R q.
    const Eigen::Matrix3f levelled_axes = rotation * pose_rotation;
    const Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    const Eigen::Vector3f prior_sensor = (params.sensor_height_m - estimate.height_m) * estimate.up;
    add(sensor_axes, origin, false);
    if (d.height_overridden) add(sensor_axes, prior_sensor, false);
    if (d.levelled && origin_may_be_sensor) add(levelled_axes, origin, true);
    if (d.levelled && d.height_overridden) add(levelled_axes, prior_sensor, true);
    return clearest_beam_spacing(rotations, origins, refine_axes, candidates, origin_may_be_sensor,
                                 ws);
  };

  if (transformed) {
    const PointView working = PointView::packed(ws.frame_points.data(), map.entry_count);
    segment_in_working_frame(working, EntryMap{IndexSpan{}, map.entry_count}, params,
                             d.used_height_m, histogram_in_polar_pass, beam_spacing, threads, ws,
                             result);
  } else {
    segment_in_working_frame(points, map, params, d.used_height_m, histogram_in_polar_pass,
                             beam_spacing, threads, ws, result);
  }
  diagnose(params, result, d);
}

template class detail::Buffers<WorkspaceData>;

const AreaGrid& Workspace::grid() const {
  static const AreaGrid kNone;
  return buffers_.get() ? buffers_.get()->grid : kNone;
}

SegmentationResult segment_ground(const PointView& points, const PlaneFitParams& params) {
  return segment_ground(points, IndexSpan{}, params);
}

GroundSegmenter::GroundSegmenter(const PlaneFitParams& params) {
  setParams(params);
}

void GroundSegmenter::setParams(const PlaneFitParams& params) {
  params.validate();
  params_ = params;
}

const SegmentationResult& GroundSegmenter::segment(const PointView& points, IndexSpan indices) {
  segment_ground(points, indices, params_, workspace_, result_);
  return result_;
}

const SegmentationResult& GroundSegmenter::segment(const PointView& points, IndexSpan indices,
                                                   const SensorPose& pose) {
  segment_ground(points, indices, params_, pose, workspace_, result_);
  return result_;
}

SegmentationResult segment_ground(const PointView& points, IndexSpan indices,
                                  const PlaneFitParams& params) {
  Workspace workspace;
  SegmentationResult result;
  segment_ground(points, indices, params, workspace, result);
  return result;
}

}  // namespace plane_ground
