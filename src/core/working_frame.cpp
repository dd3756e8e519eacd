#include "working_frame.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "fast_math.h"

#include "parallel.h"
#include "polar_pass.h"

namespace plane_ground::detail {

void sample_mount_points(const PointView& points, const EntryMap& map, const SensorFrame& sensor,
                         float min_range_m, float max_range_m, std::size_t target,
                         WorkspaceData& ws) {
  // Every `every`-th entry of the beam spacing's sample (ElevationBins): its stride is odd, so the
  // points do not all come from every other beam of a cloud stored firing by firing.
  const std::size_t sample_stride = ElevationBins::stride(map.entry_count);
  const std::size_t sampled = (map.entry_count + sample_stride - 1) / sample_stride;
  const std::size_t stride =
      sample_stride * std::max<std::size_t>(1, sampled / std::max<std::size_t>(1, target));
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
  ws.mount_sample_size = kept, ws.mount_sample_stride = stride;
}

MountEstimate sample_and_estimate_mount(const PointView& points, const EntryMap& map,
                                        const SensorFrame& sensor, float min_range_m,
                                        float max_range_m, const Eigen::Vector3f& configured_up,
                                        float prior_height_m, int threads, WorkspaceData& ws) {
  auto estimate_from_sample = [&](std::size_t scale, const MountEstimate* earlier) {
    sample_mount_points(points, map, sensor, min_range_m, max_range_m, scale * kMountSample, ws);
    return estimate_mount(ws.mount_points.view(0, ws.mount_sample_size), configured_up,
                          prior_height_m, static_cast<std::uint32_t>(scale) * kMountMinInliers,
                          threads, earlier);
  };
  // 512 points fix the ground of a spinning sensor's scan (the dev scans' best planes score 147
  // or more of them). Where the best scores an eighth of the sample or less (a Mid-360's ground,
  // from 14 m out, behind cars) or nothing scores enough, a plane of a few dozen points is as
  // likely the layer of car roofs or a valley beside the ground; where the configured ground lost
  // to the best plane by a share the sample's counts cannot tell (configured_close), either may be
  // right. Then the estimate is redone on four times the points. Other scans pay nothing for it.
  constexpr std::int64_t kWeakGroundShare = 8;
  const MountEstimate estimate = estimate_from_sample(1, nullptr);
  const bool weak =
      kWeakGroundShare * estimate.best_score < static_cast<std::int64_t>(ws.mount_sample_size);
  // The larger sample scores the smaller one's plane too (estimate_mount()'s `earlier`) when it is
  // one of the lowest points': those are tried only when no other plane scores enough, so the
  // larger sample, whose own hypotheses may score enough, can miss it. Its own level planes and
  // triples cover the smaller one's others (a ditch's floor seen with part of the road, 2.24 m
  // under the sensor for 1.70, tilted 2.5 degrees: carried, it outscored the floor whose
  // lower-terrain test finds the road; the Mid-360's 1 s ditch, seed 21, F1 99.50 to 87.48).
  const MountEstimate* earlier = estimate.from_lowest_points ? &estimate : nullptr;
  // The same sample again if the scan has no more points.
  return weak || estimate.configured_close ? estimate_from_sample(4, earlier) : estimate;
}

float azimuth_return_spacing_deg(const PointColumns& sample, std::size_t sample_stride,
                                 float beam_spacing_deg) {
  const std::size_t n = sample.size;
  constexpr std::size_t kFewest = 50;  // fewer fix no span worth trusting
  if (n < kFewest) return 0.f;
  // The azimuths the returns reach, in 5-degree bins, and the 2nd and 98th percentiles of their
  // elevations (a stray return far above or below does not widen the span), from a histogram of
  // their slopes z / r (in the elevations' order) over +-4 (76 degrees; beyond, the last bins),
  // in steps of 1/64 (0.9 degrees at the horizon). The bins first, as a vector loop per chunk.
  constexpr int kAzimuthBins = 72, kSlopeBins = 512;
  constexpr float kAzimuthBinDeg = 5.f, kSlopeLimit = 4.f,
                  kSlopeStep = 2.f * kSlopeLimit / kSlopeBins;
  bool azimuth_seen[kAzimuthBins] = {};
  std::uint32_t slopes[kSlopeBins] = {};
  constexpr std::size_t kChunk = 256;
  int azimuth_bin[kChunk], slope_bin[kChunk];
  for (std::size_t first = 0; first < n; first += kChunk) {
    const std::size_t m = std::min(kChunk, n - first);
    for (std::size_t k = 0; k < m; ++k) {
      const float x = sample.x[first + k], y = sample.y[first + k], z = sample.z[first + k];
      const float r = std::sqrt(x * x + y * y);
      // Clamped before the cast: straight up or down the slope is infinite.
      const float slope = std::clamp(z / std::max(r, 1e-6f), -kSlopeLimit, kSlopeLimit);
      slope_bin[k] = std::min(static_cast<int>((slope + kSlopeLimit) / kSlopeStep), kSlopeBins - 1);
      azimuth_bin[k] =
          std::min(static_cast<int>(azimuth_turns(x, y) * kAzimuthBins), kAzimuthBins - 1);
    }
    for (std::size_t k = 0; k < m; ++k) azimuth_seen[azimuth_bin[k]] = true, ++slopes[slope_bin[k]];
  }
  const std::size_t trim = n / 50;
  int low = 0, high = kSlopeBins - 1;
  for (std::size_t below = slopes[0]; below <= trim; below += slopes[++low]) {
  }
  for (std::size_t above = slopes[high]; above <= trim; above += slopes[--high]) {
  }
  auto slope_at = [&](int bin, float within) {
    return -kSlopeLimit + (static_cast<float>(bin) + within) * kSlopeStep;
  };
  const double elevation_span_deg = (std::atan(static_cast<double>(slope_at(high, 1.f))) -
                                     std::atan(static_cast<double>(slope_at(low, 0.f)))) *
                                    180.0 / M_PI;
  const double azimuth_span_deg =
      kAzimuthBinDeg *
      static_cast<double>(std::count(azimuth_seen, azimuth_seen + kAzimuthBins, true));
  const double returns = static_cast<double>(n) * static_cast<double>(sample_stride);
  const double square_degrees_per_return = azimuth_span_deg * elevation_span_deg / returns;
  // A beam's row is its spacing high; without beams, the pattern's mean spacing is the row.
  const double row_deg = beam_spacing_deg > 0.f ? static_cast<double>(beam_spacing_deg)
                                                : std::sqrt(square_degrees_per_return);
  return row_deg > 0.0 ? static_cast<float>(square_degrees_per_return / row_deg) : 0.f;
}

std::size_t transform_entries(const PointView& points, const EntryMap& map,
                              const Eigen::Matrix3f& rotation, const Eigen::Vector3f& shift,
                              int threads, std::vector<float>& out) {
  if (out.size() < 3 * map.entry_count) out.resize(3 * map.entry_count);
  float* o = out.data();
  const float r00 = rotation(0, 0), r01 = rotation(0, 1), r02 = rotation(0, 2);
  const float r10 = rotation(1, 0), r11 = rotation(1, 1), r12 = rotation(1, 2);
  const float r20 = rotation(2, 0), r21 = rotation(2, 1), r22 = rotation(2, 2);
  const float sx = shift.x(), sy = shift.y(), sz = shift.z();
  const auto blocks = static_cast<std::int64_t>((map.entry_count + kBlock - 1) / kBlock);
  // An integer sum, in any order the same on any number of threads; one addition per block.
  std::atomic<std::size_t> non_finite{0};
  detail::parallel_for(blocks, threads, [&](std::int64_t block) {
    const std::size_t first = static_cast<std::size_t>(block * kBlock);
    const std::size_t end = std::min<std::size_t>(first + kBlock, map.entry_count);
    std::uint32_t count = 0;
    for (std::size_t e = first; e < end; ++e) {
      const float* p = points.xyz(map.point(e));
      const float x = p[0], y = p[1], z = p[2];
      // What is no return (non-finite, or the origin's padding) is carried on as NaN: the
      // polar pass then leaves it out, as it would have in the cloud's frame.
      constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
      const bool keep = is_return(x, y, z);
      count += !keep;
      o[3 * e] = keep ? r00 * x + r01 * y + r02 * z + sx : kNaN;
      o[3 * e + 1] = r10 * x + r11 * y + r12 * z + sy;
      o[3 * e + 2] = r20 * x + r21 * y + r22 * z + sz;
    }
    non_finite.fetch_add(count, std::memory_order_relaxed);
  });
  return non_finite.load();
}

}  // namespace plane_ground::detail
