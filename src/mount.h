// Internal: the mount estimate of segment_ground() (src/mount.cpp). Not installed.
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
};

/// The dominant ground-like plane of `points` (sensor frame, metres): the plane within
/// kMaxTiltDeg of the sensor's z axis or of its opposite that holds the most points within a thin
/// band, found by a fixed-seed RANSAC over at most a few hundred points and refitted to its
/// inliers by least squares. Its side is the one the off-plane points lie on (obstacles stand on
/// the ground, reflections below it are few); when neither side holds clearly more, the side
/// where the sensor is (for a prior height above 0), else the one facing +z. Deterministic, and
/// allocation-free: `points` is scratch it may reorder.
/// @param prior_height_m sensor_height_m, for the side when the points do not tell
MountEstimate estimate_mount(const PointColumns& points, const Eigen::Vector3f& configured_up,
                             float prior_height_m);

/// Largest tilt of a ground plane from the sensor's z axis (or from -z) the estimate considers.
constexpr float kMaxTiltDeg = 40.f;

}  // namespace plane_ground::detail
