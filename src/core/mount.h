// Internal: the mount estimate of segment_ground() (src/core/mount.cpp). Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include <plane_ground/plane.h>

namespace plane_ground::detail {

/// The ground plane found in a sample of a scan, in the sensor frame.
struct MountEstimate {
  bool found = false;
  Eigen::Vector3f up{0.f, 0.f, 1.f};  ///< the ground's unit normal, pointing to where obstacles are
  float height_m = 0.f;               ///< the sensor origin's height above the plane along `up` (m)
  std::uint32_t inliers = 0;          ///< sample points within the band of the plane
  /// The best hypothesis' score (sample points in its band less twice those beyond it), before
  /// the lower terrain's test and the configured ground's preference; 0 for a sample too small.
  std::int64_t best_score = 0;
  /// The configured ground lost to the best plane, scoring at least half the share it needed: a
  /// sample too small to tell them apart (its counts vary by their square roots).
  bool configured_close = false;
  /// The plane is one of the lowest points' (tried only when no other plane scored enough).
  bool from_lowest_points = false;
};

/// The ground plane of `points` (sensor frame, metres; a few hundred of the scan's), within
/// kMaxTiltDeg of the configured up axis or of its opposite. Hypotheses: level planes at the peaks
/// of the points' heights along that axis, and planes through three random points (a fixed seed).
/// Each is scored on either side as the points within a thin band of it less twice the points
/// beyond it on the other side (things stand on the ground; little lies under it), among the sides
/// that leave the cloud's origin where the prior says (above the ground for a prior >= 0, within
/// noise of it for a base_link frame, clearly above it for an upside-down sensor; below it for a
/// negative prior). When the best plane's inliers lie on one side of the sensor only (lower
/// terrain beside the ground: a ditch's floor), a plane nearer the origin whose inliers surround
/// it is taken instead if it scores better with the best plane's inliers not counted beyond it.
/// The plane taken is refitted to its inliers by least squares in narrowing bands.
/// Deterministic and allocation-free.
/// @param configured_up the cloud frame's z axis in the sensor frame
/// @param prior_height_m sensor_height_m, for which side of the ground the origin may be on
/// @param min_inliers fewest sample points a plane is trusted on (kMountMinInliers per
///        kMountSample points of the sample: a plane through noise gathers more of more)
/// @param threads the hypotheses' scoring runs on this many threads (same result on any number)
/// @param earlier a plane found in a smaller sample of the same scan (or null): scored with the
///        other hypotheses (after them, so it wins only by scoring more), and, if it wins, taken
///        as what it was (one of the lowest points' or not)
MountEstimate estimate_mount(const PointColumns& points, const Eigen::Vector3f& configured_up,
                             float prior_height_m, std::uint32_t min_inliers, int threads,
                             const MountEstimate* earlier = nullptr);

/// The mount estimate's sample size (points, sample_mount_points()'s target) and the fewest of
/// them a plane is trusted on.
constexpr std::size_t kMountSample = 512;
constexpr std::uint32_t kMountMinInliers = 20;

/// Largest tilt of a ground plane from the sensor's z axis (or from -z) the estimate considers.
constexpr float kMaxTiltDeg = 40.f;

}  // namespace plane_ground::detail
