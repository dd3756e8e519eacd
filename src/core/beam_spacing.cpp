#include "beam_spacing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "polar_pass.h"

namespace plane_ground::detail {

namespace {
constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);
}  // namespace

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

namespace {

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

}  // namespace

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

}  // namespace plane_ground::detail
