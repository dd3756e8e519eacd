#include <plane_ground/ransac_segmenter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "buffers_impl.h"
#include "core_support.h"
#include "workspace.h"

namespace plane_ground {

namespace {

// A plane n . p + d = 0 as RANSAC handles it: n of unit length for a sampled plane, either sign.
struct PlaneCoefficients {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float d = 0.f;
};

// PCL's confidence for the adaptive trial count (SampleConsensus::probability_) and its limit on
// draws for one usable sample (SampleConsensusModel::max_sample_checks_).
constexpr double kConfidence = 0.99;
constexpr int kMaxSampleChecks = 1000;

// Within max_angle of the up axis, as SampleConsensusModelPerpendicularPlane::isModelValid
// measures it: the angle between the normalised normal and +z, folded to [0, pi/2].
bool within_angle(const Eigen::Vector3f& normal, double max_angle_rad) {
  const Eigen::Vector3f unit = normal.normalized();
  const double cosine = std::clamp(static_cast<double>(unit.z()), -1.0, 1.0);
  const double angle = std::acos(cosine);
  return std::min(angle, M_PI - angle) <= max_angle_rad;
}

// |n . p + d|, summed as PCL's vectorised plane model sums it: (a x + b y) + (c z + d).
inline float distance_to(const PlaneCoefficients& plane, float x, float y, float z) {
  return std::fabs((plane.normal.x() * x + plane.normal.y() * y) +
                   (plane.normal.z() * z + plane.d));
}

std::size_t count_within(const PointColumns& points, const PlaneCoefficients& plane,
                         float threshold, int threads) {
  const auto n = static_cast<std::int64_t>(points.size);
  std::size_t count = 0;
  // An integer sum: the same count for any number of threads.
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : count) if (n > 65536)
  for (std::int64_t i = 0; i < n; ++i)
    count += distance_to(plane, points.x[i], points.y[i], points.z[i]) < threshold ? 1u : 0u;
  return count;
}

// The sums of the candidates within `threshold` of `plane` (their covariance for the refit and
// their mean for the plane's centroid).
CovarianceAccumulator inliers_of(const PointColumns& points, const PlaneCoefficients& plane,
                                 float threshold) {
  CovarianceAccumulator inliers;
  for (std::size_t i = 0; i < points.size; ++i)
    if (distance_to(plane, points.x[i], points.y[i], points.z[i]) < threshold)
      inliers.add(points.x[i], points.y[i], points.z[i]);
  return inliers;
}

// Three candidate positions at a time, as PCL's SampleConsensusModel draws them with its fixed
// seed: a Mersenne Twister seeded with 12345, mapped onto [0, 2^31) (boost::uniform_int over the
// 32-bit engine halves each output), the first three places of a permutation shuffled in turn.
class TripleSampler {
 public:
  TripleSampler(std::vector<std::uint32_t>& shuffled, std::size_t count)
      : shuffled_(shuffled), engine_(12345u) {
    shuffled_.resize(count);
    for (std::size_t i = 0; i < count; ++i) shuffled_[i] = static_cast<std::uint32_t>(i);
  }
  const std::uint32_t* draw() {
    const std::size_t n = shuffled_.size();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto draw = static_cast<std::size_t>(engine_() >> 1);
      std::swap(shuffled_[i], shuffled_[i + draw % (n - i)]);
    }
    return shuffled_.data();
  }

 private:
  std::vector<std::uint32_t>& shuffled_;
  std::mt19937 engine_;
};

// The plane through three candidates, or false when they are (nearly) collinear: the cross
// product's norm below float's dummy precision, PCL's test.
bool plane_through(const PointColumns& points, const std::uint32_t* sample,
                   PlaneCoefficients& plane) {
  const auto at = [&](std::uint32_t i) {
    return Eigen::Vector3f(points.x[i], points.y[i], points.z[i]);
  };
  const Eigen::Vector3f p0 = at(sample[0]);
  const Eigen::Vector3f cross = (at(sample[1]) - p0).cross(at(sample[2]) - p0);
  const float norm = cross.stableNorm();
  if (!(norm >= Eigen::NumTraits<float>::dummy_precision())) return false;
  plane.normal = cross / norm;
  plane.d = -1.0f * plane.normal.dot(p0);
  return true;
}

// RANSAC over the candidates (see segment_ground_ransac()); false when no plane had an inlier.
bool search(const PointColumns& points, std::vector<std::uint32_t>& shuffled,
            const RansacParams& prm, double max_angle_rad, int threads, PlaneCoefficients& best) {
  TripleSampler sampler(shuffled, points.size);
  const double log_confidence = std::log(1.0 - kConfidence);
  const double one_over_count = 1.0 / static_cast<double>(points.size);
  std::size_t best_count = 0;
  double trials_needed = std::numeric_limits<double>::max();
  for (int trial = 1;; ++trial) {
    PlaneCoefficients plane;
    bool drawn = false;
    for (int check = 0; check < kMaxSampleChecks && !drawn; ++check)
      drawn = plane_through(points, sampler.draw(), plane);
    if (!drawn) break;  // every draw collinear: no more samples to be had
    const std::size_t count = within_angle(plane.normal, max_angle_rad)
                                  ? count_within(points, plane, prm.distance_threshold_m, threads)
                                  : 0;
    if (count > best_count) {
      best_count = count;
      best = plane;
      // Trials for kConfidence that one sample held inliers only: log(1 - p) / log(1 - w^3).
      const double share = static_cast<double>(count) * one_over_count;
      const double contaminated =
          std::clamp(1.0 - std::pow(share, 3.0), std::numeric_limits<double>::epsilon(),
                     1.0 - std::numeric_limits<double>::epsilon());
      trials_needed = log_confidence / std::log(contaminated);
    }
    if (trial > trials_needed || trial > prm.max_iterations) break;
  }
  return best_count > 0;
}

// The least-squares plane of the inliers, kept when it still satisfies the angle (PCL's
// optimizeModelCoefficients: the sampled plane otherwise, and with three inliers or fewer).
PlaneCoefficients refit(const CovarianceAccumulator& inliers, const PlaneCoefficients& sampled,
                        double max_angle_rad) {
  if (inliers.count() <= 3) return sampled;
  const Plane fitted = fit_plane(inliers);
  PlaneCoefficients refined{fitted.normal, fitted.d};
  return within_angle(refined.normal, max_angle_rad) ? refined : sampled;
}

}  // namespace

void segment_ground_ransac(const PointView& points, IndexSpan indices, const RansacParams& params,
                           RansacWorkspace& workspace, SegmentationResult& result) {
  detail::RansacWorkspaceData& ws = workspace.data();
  params.validate();
  const detail::EntryMap map = detail::checked_entries("segment_ground_ransac", points, indices);
  const int threads = detail::resolve_thread_count(params.num_threads);

  // Candidates: finite points in a band around the expected ground (RansacParams), so that the
  // one plane is the road, not a facade or the roofs of a row of parked cars.
  const float band_low = -RansacParams::kReflectionFactor * params.sensor_height_m;
  const float band_high = -params.sensor_height_m + RansacParams::kCandidateBandM;
  ws.candidates.resize(map.entry_count);
  std::size_t candidate_count = 0;
  for (std::size_t e = 0; e < map.entry_count; ++e) {
    const float* p = points.xyz(map.point(e));
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && p[2] >= band_low && p[2] <= band_high))
      continue;
    ws.candidates.x[candidate_count] = p[0];
    ws.candidates.y[candidate_count] = p[1];
    ws.candidates.z[candidate_count] = p[2];
    ++candidate_count;
  }
  const PointColumns candidates = ws.candidates.view(0, candidate_count);

  Plane plane;
  plane.area_point_count = static_cast<std::uint32_t>(candidate_count);
  const double max_angle_rad = static_cast<double>(params.max_angle_deg) * M_PI / 180.0;
  PlaneCoefficients sampled;
  if (candidate_count >= 3 &&
      search(candidates, ws.shuffled, params, max_angle_rad, threads, sampled)) {
    const PlaneCoefficients refined =
        refit(inliers_of(candidates, sampled, params.distance_threshold_m), sampled, max_angle_rad);
    const CovarianceAccumulator inliers =
        inliers_of(candidates, refined, params.distance_threshold_m);
    const float norm = refined.normal.norm();
    if (inliers.count() >= 3 && std::isfinite(norm) && norm > 0.f) {
      const float up = refined.normal.z() < 0.f ? -norm : norm;  // unit normal, oriented up
      plane.normal = refined.normal / up;
      plane.d = refined.d / up;
      plane.centroid = inliers.mean().cast<float>();
      plane.fit_point_count = inliers.count();
      plane.status = std::fabs(plane.height_at(0.f, 0.f) + params.sensor_height_m) <=
                             RansacParams::kMaxHeightErrorM
                         ? AreaStatus::kFitted
                         : AreaStatus::kRejectedHeight;
    }
  }

  // Ground: within the threshold of the plane, on either side (deeper below it is not ground).
  const bool accepted = plane.status == AreaStatus::kFitted;
  result.ground.resize(map.entry_count);
  std::uint32_t non_finite = 0;
  const auto count = static_cast<std::int64_t>(map.entry_count);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : non_finite)
  for (std::int64_t e = 0; e < count; ++e) {
    const float* p = points.xyz(map.point(static_cast<std::size_t>(e)));
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    non_finite += finite ? 0u : 1u;
    result.ground[e] =
        finite && accepted &&
        std::fabs(plane.signed_distance(p[0], p[1], p[2])) < params.distance_threshold_m;
  }
  result.planes.assign(1, plane);
  result.reference_normal = Eigen::Vector3f::UnitZ();
  result.non_finite_count = non_finite;
}

SegmentationResult segment_ground_ransac(const PointView& points, IndexSpan indices,
                                         const RansacParams& params) {
  RansacWorkspace workspace;
  SegmentationResult result;
  segment_ground_ransac(points, indices, params, workspace, result);
  return result;
}

SegmentationResult segment_ground_ransac(const PointView& points, const RansacParams& params) {
  return segment_ground_ransac(points, IndexSpan{}, params);
}

template class detail::Buffers<detail::RansacWorkspaceData>;

}  // namespace plane_ground
