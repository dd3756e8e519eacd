// The mount of a scan: the sensor's pose in the cloud's frame (a parameter), and the ground's
// height under the sensor and its tilt (estimated from the scan), with the diagnosis that turns
// what a scan's segmentation found into named warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_params.h>

#include "fast_math.h"
#include "kernels/cpu.h"
#include "mount.h"
#include "parallel.h"

namespace plane_ground {

namespace {
constexpr float kDegToRad = static_cast<float>(M_PI / 180.0);
}  // namespace

bool SensorPose::is_identity() const {
  return x_m == 0.f && y_m == 0.f && z_m == 0.f && roll_deg == 0.f && pitch_deg == 0.f &&
         yaw_deg == 0.f;
}

Eigen::Matrix3f SensorPose::rotation() const {
  // In double, so that a pose read back from a rotation gives the same matrix to float precision.
  constexpr double kDeg = M_PI / 180.0;
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .cast<float>();
}

SensorPose SensorPose::from(const Eigen::Matrix3f& rotation, const Eigen::Vector3f& translation) {
  const Eigen::Matrix3d r = rotation.cast<double>();
  // R = Rz(yaw) Ry(pitch) Rx(roll): r(2,0) = -sin(pitch).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::fabs(r(2, 0)) < 1.0 - 1e-9) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {  // gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in yaw
    roll = 0.0;
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  constexpr double kRad = 180.0 / M_PI;
  SensorPose pose;
  pose.x_m = translation.x(), pose.y_m = translation.y(), pose.z_m = translation.z();
  pose.roll_deg = static_cast<float>(roll * kRad);
  pose.pitch_deg = static_cast<float>(pitch * kRad);
  pose.yaw_deg = static_cast<float>(yaw * kRad);
  // A rotation within float rounding of the identity is the identity (a PCL cloud's default
  // orientation read back through a quaternion).
  auto snap = [](float& v, float tiny) {
    if (std::fabs(v) < tiny) v = 0.f;
  };
  snap(pose.roll_deg, 1e-4f), snap(pose.pitch_deg, 1e-4f), snap(pose.yaw_deg, 1e-4f);
  return pose;
}

const char* to_string(MountEstimation mode) {
  switch (mode) {
    case MountEstimation::kEstimate:
      return "estimate";
    case MountEstimation::kFixed:
      return "fixed";
  }
  return "?";
}

MountEstimation parse_mount_estimation(const std::string& text) {
  if (text == "estimate") return MountEstimation::kEstimate;
  if (text == "fixed") return MountEstimation::kFixed;
  throw std::invalid_argument("mount estimation must be 'estimate' or 'fixed', got '" + text + "'");
}

const char* to_string(ScanWarning warning) {
  switch (warning) {
    case ScanWarning::kNoGround:
      return "no_ground";
    case ScanWarning::kHeightFarFromConfigured:
      return "height_far_from_configured";
    case ScanWarning::kMostAreasBorrowed:
      return "most_areas_borrowed";
    case ScanWarning::kTiltBeyondScreening:
      return "tilt_beyond_screening";
    case ScanWarning::kNoGroundPlaneFound:
      return "no_ground_plane_found";
  }
  return "?";
}

const std::vector<ScanWarning>& all_scan_warnings() {
  static_assert(kScanWarningKinds == 5, "all_scan_warnings() lists every kind");
  static const std::vector<ScanWarning> all{
      ScanWarning::kNoGround, ScanWarning::kHeightFarFromConfigured,
      ScanWarning::kMostAreasBorrowed, ScanWarning::kTiltBeyondScreening,
      ScanWarning::kNoGroundPlaneFound};
  return all;
}

std::string warning_message(const ScanDiagnosis& d, ScanWarning warning) {
  char text[320];
  switch (warning) {
    case ScanWarning::kNoGround:
      std::snprintf(text, sizeof text,
                    "no ground found: 0 of %u finite points labelled ground (%u areas fitted, "
                    "%u borrowed, %u rejected)",
                    d.finite_count, d.fitted_areas, d.borrowed_areas, d.rejected_areas);
      break;
    case ScanWarning::kHeightFarFromConfigured:
      std::snprintf(
          text, sizeof text,
          "ground far from the configured height: sensor_height_m is %.2f m, the scan "
          "fits %.2f m%s",
          static_cast<double>(d.configured_height_m), static_cast<double>(d.estimated_height_m),
          d.height_overridden ? " (used instead)" : " (not used: mount_estimation fixed)");
      break;
    case ScanWarning::kMostAreasBorrowed:
      std::snprintf(text, sizeof text,
                    "most areas borrowed their plane: %u fitted, %u borrowed, %u rejected of %u "
                    "areas with points",
                    d.fitted_areas, d.borrowed_areas, d.rejected_areas,
                    d.fitted_areas + d.borrowed_areas + d.rejected_areas);
      break;
    case ScanWarning::kTiltBeyondScreening:
      std::snprintf(text, sizeof text,
                    "ground tilted %.1f degrees from the sensor's z axis, beyond the normal "
                    "screening's max_normal_angle_deg%s",
                    static_cast<double>(d.estimated_tilt_deg),
                    d.levelled ? " (levelled)" : " (not levelled: mount_estimation fixed)");
      break;
    case ScanWarning::kNoGroundPlaneFound:
      std::snprintf(text, sizeof text,
                    "no ground plane found in the scan: sensor_height_m %.2f m and the pose are "
                    "used as given",
                    static_cast<double>(d.configured_height_m));
      break;
  }
  return text;
}

}  // namespace plane_ground

namespace plane_ground::detail {

namespace {

// A fixed-seed generator (xorshift32): the same hypotheses for the same sample, on every call.
struct Xorshift {
  std::uint32_t state = 0x9E3779B9u;
  std::uint32_t below(std::uint32_t n) {
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    return static_cast<std::uint32_t>((static_cast<std::uint64_t>(state) * n) >> 32);
  }
};

// How the sample lies about the plane n . p + d = 0: points within `band` of it, and points
// more than kOffPlane above and below it. A vector loop.
constexpr float kOffPlane = 0.3f;  // m
struct Sides {
  std::uint32_t in_band = 0, above = 0, below = 0;
};
// The points `counted(k)` leaves out are still counted in the band, never above or below it.
template <typename Counted>
Sides count_sides_where(const PointColumns& p, const Eigen::Vector3f& n, float d, float band,
                        Counted counted) {
  const float nx = n.x(), ny = n.y(), nz = n.z();
  std::uint32_t in_band = 0, above = 0, below = 0;
  for (std::size_t k = 0; k < p.size; ++k) {
    const float s = nx * p.x[k] + ny * p.y[k] + nz * p.z[k] + d;
    const bool off_counted = counted(k);
    in_band += std::fabs(s) < band;
    above += off_counted & (s > kOffPlane);
    below += off_counted & (s < -kOffPlane);
  }
  return {in_band, above, below};
}

// With AVX2 where the CPU has it: the hypotheses' scoring is most of the mount estimate's time,
// and the counts are the same at any vector width (no FMA: each lane rounds as a scalar would).
PLANE_GROUND_VECTOR_CLONES
Sides count_sides(const PointColumns& p, const Eigen::Vector3f& n, float d, float band) {
  return count_sides_where(p, n, d, band, [](std::size_t) { return true; });
}

// As count_sides, with the points within `band` of a second plane (nb . p + db = 0) counted
// neither above nor below the first. A vector loop.
PLANE_GROUND_VECTOR_CLONES
Sides count_sides_beside(const PointColumns& p, const Eigen::Vector3f& n, float d,
                         const Eigen::Vector3f& nb, float db, float band) {
  const float bx = nb.x(), by = nb.y(), bz = nb.z();
  return count_sides_where(p, n, d, band, [&](std::size_t k) {
    return std::fabs(bx * p.x[k] + by * p.y[k] + bz * p.z[k] + db) >= band;
  });
}

// Point k's component at right angles to the unit vector (ux, uy, uz).
struct Across {
  float x, y, z;
};
inline Across across(const PointColumns& p, std::size_t k, float ux, float uy, float uz) {
  const float x = p.x[k], y = p.y[k], z = p.z[k];
  const float h = ux * x + uy * y + uz * z;
  return {x - h * ux, y - h * uy, z - h * uz};
}

// Directions about the sensor at right angles to `up`, summed over fixed lanes so that the
// compiler vectorises the loops (the summation order is fixed: the same sums on any machine).
// The sum of the unit directions of the points `select` takes, their number, and the number of
// those on the axis (no direction).
struct DirectionSum {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  std::uint32_t count = 0, on_axis = 0;
};
template <typename Select>
DirectionSum sum_directions(const PointColumns& p, const Eigen::Vector3f& up, Select&& select) {
  constexpr std::size_t kLanes = 8;
  const float ux = up.x(), uy = up.y(), uz = up.z();
  float sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {};
  std::uint32_t count[kLanes] = {}, on_axis[kLanes] = {};
  auto lane_add = [&](std::size_t lane, std::size_t k) {
    const auto [ax, ay, az] = across(p, k, ux, uy, uz);
    const float length2 = ax * ax + ay * ay + az * az;
    const bool taken = select(k), off_axis = length2 > 0.f;
    const float w = (taken & off_axis) ? 1.f / std::sqrt(length2) : 0.f;
    sx[lane] += w * ax, sy[lane] += w * ay, sz[lane] += w * az;
    count[lane] += taken;
    on_axis[lane] += taken & !off_axis;
  };
  std::size_t k = 0;
  for (; k + kLanes <= p.size; k += kLanes)
    for (std::size_t lane = 0; lane < kLanes; ++lane) lane_add(lane, k + lane);
  for (std::size_t lane = 0; k < p.size; ++k, ++lane) lane_add(lane, k);
  DirectionSum result;
  for (std::size_t lane = 0; lane < kLanes; ++lane) {
    result.sum += Eigen::Vector3f(sx[lane], sy[lane], sz[lane]);
    result.count += count[lane], result.on_axis += on_axis[lane];
  }
  return result;
}

// How the points within `band` of the plane n . p + d = 0 spread around the sensor: the length
// of the mean of their unit directions from it at right angles to `up` (1: all in one direction;
// 0: evenly all around; 1 for no points).
float spread_around(const PointColumns& p, const Eigen::Vector3f& n, float d, float band,
                    const Eigen::Vector3f& up) {
  const float nx = n.x(), ny = n.y(), nz = n.z();
  const DirectionSum directions = sum_directions(p, up, [&](std::size_t k) {
    return std::fabs(nx * p.x[k] + ny * p.y[k] + nz * p.z[k] + d) < band;
  });
  return directions.count > 0 ? directions.sum.norm() / static_cast<float>(directions.count) : 1.f;
}

// The least cosine between the points' directions from the sensor (at right angles to `up`) and
// their mean direction (-1 if a point has none). Above a spread s, every set of the points
// spreads less evenly than s (the mean of its directions is at least that long): all lie within
// a narrow field of view.
float least_cosine_to_mean(const PointColumns& p, const Eigen::Vector3f& up) {
  const DirectionSum all = sum_directions(p, up, [](std::size_t) { return true; });
  const float length = all.sum.norm();
  if (all.on_axis > 0 || !(length > 0.f)) return -1.f;
  const Eigen::Vector3f mean = all.sum / length;
  const float ux = up.x(), uy = up.y(), uz = up.z();
  constexpr std::size_t kLanes = 8;
  float least[kLanes];
  for (float& l : least) l = 1.f;
  auto lane_min = [&](std::size_t lane, std::size_t k) {
    const auto [ax, ay, az] = across(p, k, ux, uy, uz);
    const float cosine =
        (ax * mean.x() + ay * mean.y() + az * mean.z()) / std::sqrt(ax * ax + ay * ay + az * az);
    least[lane] = cosine < least[lane] ? cosine : least[lane];
  };
  std::size_t k = 0;
  for (; k + kLanes <= p.size; k += kLanes)
    for (std::size_t lane = 0; lane < kLanes; ++lane) lane_min(lane, k + lane);
  for (std::size_t lane = 0; k < p.size; ++k, ++lane) lane_min(lane, k);
  float result = 1.f;
  for (const float l : least) result = std::min(result, l);
  return result;
}

}  // namespace

MountEstimate estimate_mount(const PointColumns& points, const Eigen::Vector3f& configured_up,
                             float prior_height_m, std::uint32_t min_inliers, int threads,
                             const MountEstimate* earlier) {
  MountEstimate estimate;
  const std::size_t n = points.size;
  // Fewer points than this fix no plane worth trusting.
  if (n < min_inliers) return estimate;
  constexpr int kHypotheses = 256;
  constexpr float kBand = 0.2f;  // m: ground noise and a little slope, not a kerb step's worth more
  // The cloud's origin is above the ground by a positive prior (below it by a negative one). A
  // frame whose origin lies on the ground (base_link) puts it within noise of the plane; a frame
  // is never upside down, but a sensor hung upside down is, and is then clearly above the ground.
  constexpr float kOriginSlack = 0.15f;   // m
  constexpr float kMinHungHeight = 0.3f;  // m
  const float min_cos = std::cos(kMaxTiltDeg * kDegToRad);
  const auto size = static_cast<std::uint32_t>(n);
  auto origin_side_ok = [&](const Eigen::Vector3f& up, float height_of_origin) {
    const bool flipped = up.dot(configured_up) < 0.f;
    if (prior_height_m < 0.f) return !flipped && height_of_origin < kOriginSlack;
    return flipped ? height_of_origin > kMinHungHeight : height_of_origin > -kOriginSlack;
  };
  // Score of a side: the points in the band less twice the points beyond the other side of it.
  // Things stand on the ground; little lies under it (reflections). So a layer of car bonnets and
  // roofs, with the road under it, scores low facing up (the simulator's crowded street: 119 points
  // in the band of the bonnets, 68 under them, against 43 on the road and none under it); facing
  // down it would put the sensor under the ground.
  constexpr std::int64_t kUnderWeight = 2;
  // The hypotheses are listed first, scored on up to `threads` threads, then compared in list
  // order: the same choice on any number of threads.
  constexpr int kHeightBins = 200;  // 0.1 m bins over +-10 m
  // Level planes at the heights' peaks, planes through random triples, and planes through triples
  // of the lowest points around the sensor (below).
  constexpr int kLowHypotheses = 128;
  constexpr int kMaxHypotheses = kHeightBins + kHypotheses + 1 + kLowHypotheses;
  Eigen::Vector3f normals[kMaxHypotheses];
  float offsets[kMaxHypotheses];
  Sides scores[kMaxHypotheses];
  int listed = 0;
  auto consider = [&](const Eigen::Vector3f& normal, float d) {
    normals[listed] = normal, offsets[listed++] = d;
  };
  std::int64_t best = 0;
  Eigen::Vector3f best_up = configured_up;
  float best_d = 0.f;
  int best_hypothesis = -1;
  auto compare = [&](int h, const Sides& sides) {
    const Eigen::Vector3f& normal = normals[h];
    const float d = offsets[h];
    const std::int64_t facing_normal = static_cast<std::int64_t>(sides.in_band) -
                                       kUnderWeight * static_cast<std::int64_t>(sides.below);
    const std::int64_t facing_away = static_cast<std::int64_t>(sides.in_band) -
                                     kUnderWeight * static_cast<std::int64_t>(sides.above);
    if (facing_normal > best && origin_side_ok(normal, d))
      best = facing_normal, best_up = normal, best_d = d, best_hypothesis = h;
    if (facing_away > best && origin_side_ok(-normal, -d))
      best = facing_away, best_up = -normal, best_d = -d, best_hypothesis = h;
  };
  // Level hypotheses first: a plane square to the configured up axis at each peak of the points'
  // heights along it. They find the ground of a level mount however little of the scan it is
  // (a crowded street: a tenth of the sample), whatever the height or the frame's origin.
  constexpr float kHeightBin = 0.1f, kLowestHeight = -10.f;
  std::uint32_t heights[kHeightBins] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const float h = configured_up.x() * points.x[k] + configured_up.y() * points.y[k] +
                    configured_up.z() * points.z[k];
    const float bin = (h - kLowestHeight) / kHeightBin;
    if (bin >= 0.f && bin < static_cast<float>(kHeightBins)) ++heights[static_cast<int>(bin)];
  }
  for (int b = 0; b < kHeightBins; ++b) {
    const std::uint32_t here = heights[b];
    const std::uint32_t left = b > 0 ? heights[b - 1] : 0,
                        right = b + 1 < kHeightBins ? heights[b + 1] : 0;
    if (here < min_inliers / 4 || here < left || here <= right) continue;
    const float h = kLowestHeight + (static_cast<float>(b) + 0.5f) * kHeightBin;
    consider(configured_up, -h);
  }
  // Then tilted ones: planes through three sample points at least ~1 m apart, within the tilt
  // cone. A third of the points on the ground gives an all-ground triple every 27 draws: 256 draws
  // miss none with a probability under 1e-4.
  Xorshift random;
  auto consider_triple = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
    const Eigen::Vector3f a(points.x[i], points.y[i], points.z[i]);
    const Eigen::Vector3f b(points.x[j], points.y[j], points.z[j]);
    const Eigen::Vector3f c(points.x[k], points.y[k], points.z[k]);
    Eigen::Vector3f normal = (b - a).cross(c - a);
    const float norm = normal.norm();
    if (!(norm > 1.f)) return;  // collinear, repeated or too close together
    normal /= norm;
    if (std::fabs(normal.dot(configured_up)) < min_cos) return;  // a wall or a steep face
    consider(normal, -normal.dot(a));
  };
  for (int h = 0; h < kHypotheses; ++h) {
    const std::uint32_t i = random.below(size), j = random.below(size), k = random.below(size);
    consider_triple(i, j, k);
  }
  // The plane a smaller sample of the scan found, last: the larger sample's triples may miss a
  // ground that is a small share of it (a Mid-360 tilted 5 degrees, 1 s frames, seeds 31 and 41:
  // the 512 points' plane of the lowest points, 1.61 m under the sensor for 1.70, lost to a plane
  // 1.22 m under it through none of the 2048 points' random triples on the ground, so no ground
  // was found).
  const int earlier_hypothesis = earlier != nullptr && earlier->found ? listed : -1;
  if (earlier_hypothesis >= 0) consider(earlier->up, earlier->height_m);
  auto score_from = [&](int first) {
    parallel_for(listed - first, threads, [&](std::int64_t h) {
      scores[first + h] = count_sides(points, normals[first + h], offsets[first + h], kBand);
    });
    for (int h = first; h < listed; ++h) compare(h, scores[h]);
  };
  score_from(0);
  // The best plane is one of the lowest points' (below, or the earlier sample's).
  bool from_lowest =
      best_hypothesis >= 0 && best_hypothesis == earlier_hypothesis && earlier->from_lowest_points;
  if (best < min_inliers) {
    // None of those fits: then triples of the lowest points of azimuth sectors about the configured
    // up axis. The ground lies under what stands on it, so they are mostly ground even where it is
    // a small share of the scan and not level (a Mid-360 tilted 5 degrees, whose ground starts 14 m
    // out: 8 % of the points, which no height peak gathers and random triples meet too rarely).
    // Only then: where a plane was found, the lowest points are as often lower terrain beside the
    // ground (a ditch's floor, the valleys of hills), and their planes outscored it there.
    constexpr int kSectors = 16, kLowestPerSector = 4;
    const Eigen::Vector3f east = configured_up.unitOrthogonal();
    const Eigen::Vector3f north = configured_up.cross(east);
    struct Low {
      std::uint32_t point;
      float height;
    };
    Low lowest[kSectors][kLowestPerSector];
    int held[kSectors] = {};
    for (std::uint32_t k = 0; k < size; ++k) {
      const Eigen::Vector3f p(points.x[k], points.y[k], points.z[k]);
      const float turns = detail::azimuth_turns(p.dot(east), p.dot(north));
      const int sector = std::min(static_cast<int>(turns * kSectors), kSectors - 1);
      const float height = p.dot(configured_up);
      // Insertion into the sector's few lowest, ascending; ties keep the earlier point.
      Low* held_low = lowest[sector];
      int at = held[sector] < kLowestPerSector ? held[sector]++ : kLowestPerSector;
      if (at == kLowestPerSector) {
        if (!(height < held_low[kLowestPerSector - 1].height)) continue;
        at = kLowestPerSector - 1;
      }
      for (; at > 0 && height < held_low[at - 1].height; --at) held_low[at] = held_low[at - 1];
      held_low[at] = {k, height};
    }
    std::uint32_t low[kSectors * kLowestPerSector];
    std::uint32_t low_count = 0;
    for (int sector = 0; sector < kSectors; ++sector)
      for (int r = 0; r < held[sector]; ++r) low[low_count++] = lowest[sector][r].point;
    const int first_low = listed;
    if (low_count >= 3) {
      for (int h = 0; h < kLowHypotheses; ++h) {
        const std::uint32_t i = random.below(low_count), j = random.below(low_count),
                            k = random.below(low_count);
        consider_triple(low[i], low[j], low[k]);
      }
    }
    const std::int64_t best_before = best;
    score_from(first_low);
    from_lowest = from_lowest || best > best_before;
  }
  estimate.best_score = best;
  if (best < min_inliers) return estimate;
  // The ground under the sensor surrounds it. A best plane seen on one side of the sensor only
  // may be lower terrain beside that ground, beyond a drop (the floor of a ditch beside the road,
  // a field below an embankment): its points lie under the ground's plane there and count against
  // it (the simulator's ditch seen by a VLP-32C: the floor, 1.5 m under the road beyond 16 m on
  // the left, has 86 points in its band; 88 lie under the road's plane, 170 in its band). Then a
  // plane nearer the origin, seen all around it, that scores better once the best plane's points
  // are set aside is the ground under the sensor. A layer of bonnets and roofs over a street is not
  // taken for it: the street shows under the layer all around (the simulator's crowded street,
  // 360-degree sensors, seeds 1 to 8: the spread of the road's points at most 0.53; a ditch's
  // floor, at least 0.74). One side: the points' mean direction longer than that of points spread
  // evenly over half the circle, 2 / pi.
  constexpr float kOneSided = static_cast<float>(2.0 / M_PI);
  // (A scan whose points all lie within a narrow field, a forward-looking sensor's, has no plane
  // seen all around: not counted again.) Nor is a plane of the lowest points: they were tried
  // because no plane, ground or terrain, scored enough, so one that outscores them only with
  // their points set aside stands on them, and the ground under a tilted sensor is seen on one
  // side (the simulator's Mid-360 tilted 5 degrees, 1 s frames, seed 7: the lowest points' plane
  // 1.59 m under the sensor for 1.70 was replaced by one the fit below took to 1.21 m, too far from
  // the configured height to be trusted, and no ground was found).
  if (!from_lowest && spread_around(points, best_up, best_d, kBand, configured_up) > kOneSided &&
      !(least_cosine_to_mean(points, configured_up) > kOneSided)) {
    const Eigen::Vector3f lower_up = best_up;
    const float lower_d = best_d;
    // A plane scores at most the points in its band, as counted above: only those with more than
    // the best plane's score are counted again.
    int again[kMaxHypotheses];
    Sides beside[kMaxHypotheses];
    int candidates = 0;
    for (int h = 0; h < listed; ++h)
      if (static_cast<std::int64_t>(scores[h].in_band) > best) again[candidates++] = h;
    parallel_for(candidates, threads, [&](std::int64_t c) {
      const int h = again[c];
      beside[c] = count_sides_beside(points, normals[h], offsets[h], lower_up, lower_d, kBand);
    });
    for (int c = 0; c < candidates; ++c) {
      const int h = again[c];
      float spread = -1.f;  // read only for a plane that would win (a pass with a root a point)
      // Facing the normal and facing away, as compare(); only planes the origin is nearer to.
      for (const float sign : {1.f, -1.f}) {
        const Eigen::Vector3f up = sign * normals[h];
        const float d = sign * offsets[h];
        const std::uint32_t under = sign > 0.f ? beside[c].below : beside[c].above;
        const std::int64_t score = static_cast<std::int64_t>(beside[c].in_band) -
                                   kUnderWeight * static_cast<std::int64_t>(under);
        if (!(score > best && d < lower_d && origin_side_ok(up, d))) continue;
        if (spread < 0.f)
          spread = spread_around(points, normals[h], offsets[h], kBand, configured_up);
        if (spread <= kOneSided) best = score, best_up = up, best_d = d;
      }
    }
  }
  // The configured ground, where the scan shows it, wins over a better-scoring plane. Things
  // stand on the ground, so the plane of a crowd of them (the bonnets and roofs of the cars around
  // the sensor) can outscore the street under them, most of which they hide from a sensor that
  // looks forward only. A configured height that is wrong leaves its plane next to empty (the
  // mount cases told a height 0.5 m or more off, or in another frame). The share is measured: on
  // the simulator's crowded street and far_sparse scenario the Avia's road scores 25-30% of the
  // car layer; no other simulated, test or dev scan changes with it.
  // Half that share is enough where the best plane lies at least a bonnet's height (kLayerHeight)
  // above the configured one and nothing lies under the configured one: a layer of vehicles over
  // the ground shown, not the ground over lower terrain or reflections, which lie under it. A
  // Mid-360 among parked cars (the simulator's far_sparse, ground only from 14 m out) shows the
  // road to a tenth of its returns: the bonnets and roofs, 1.0 m over it, scored 607 against the
  // road's 92 (15 %), and were taken for the ground (F1 3.74; 98.74 with this).
  constexpr float kConfiguredShare = 0.2f;
  constexpr float kLayerHeight = 0.8f;  // m: a car's bonnet
  const Sides configured = count_sides(points, configured_up, prior_height_m, kBand);
  const std::int64_t configured_score = static_cast<std::int64_t>(configured.in_band) -
                                        kUnderWeight * static_cast<std::int64_t>(configured.below);
  const bool configured_shown =
      configured_score >= min_inliers && origin_side_ok(configured_up, prior_height_m);
  const bool layer_over_configured =
      configured.below == 0 && best_d < prior_height_m - kLayerHeight;
  const float share = layer_over_configured ? 0.5f * kConfiguredShare : kConfiguredShare;
  if (configured_shown && static_cast<float>(configured_score) >= share * static_cast<float>(best))
    best_up = configured_up, best_d = prior_height_m;
  else if (configured_shown && static_cast<float>(configured_score) >=
                                   0.5f * kConfiguredShare * static_cast<float>(best))
    estimate.configured_close = true;
  // Least squares on the inliers, in a narrowing band: the last fit sees little of the grass and
  // kerbs that lie within the first.
  Plane plane;
  plane.normal = best_up;
  plane.d = best_d;
  for (const float band : {kBand, 0.12f, 0.08f}) {
    const CovarianceAccumulator inliers = accumulate_near_plane(points, plane, band);
    if (inliers.count() < min_inliers) break;
    Plane fitted = fit_plane(inliers);  // oriented +z: back to the chosen side
    if (fitted.normal.dot(best_up) < 0.f) fitted.normal = -fitted.normal, fitted.d = -fitted.d;
    if (std::fabs(fitted.normal.dot(configured_up)) < min_cos) break;
    plane = fitted;
  }
  // A plane of the lowest points gives the tilt where it passes at the configured height; one
  // further from it is no ground found (the valleys of hills seen from a Mid-360, which used the
  // configured mount before and keep it).
  constexpr float kLowestPlaneSlack = 0.3f;  // m: the mount's default height tolerance
  if (from_lowest && std::fabs(plane.d - prior_height_m) > kLowestPlaneSlack) return estimate;
  estimate.found = true;
  estimate.from_lowest_points = from_lowest;
  estimate.up = plane.normal.normalized();
  estimate.height_m = plane.d;
  estimate.inliers = count_sides(points, estimate.up, plane.d, kBand).in_band;
  return estimate;
}

}  // namespace plane_ground::detail
