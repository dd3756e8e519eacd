/// @file plane.h
/// @brief Plane values and the one plane-fitting kernel every method shares.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace plane_ground {

/// Why an area got the plane it has (DESIGN.md, "The method", steps 2-4).
enum class AreaStatus : std::uint8_t {
  kEmpty = 0,        ///< no points in the area: nothing to fit or classify
  kFitted,           ///< plane fitted to the area's own screened points and accepted
  kBorrowed,         ///< too few (screened) points: the nearer neighbour's plane is used instead
  kRejectedNormal,   ///< normal too far from the reference normal (a wall, Fig. 6): neighbour's plane used
  kRejectedHeight,   ///< plane steps too far from the neighbour's prediction: neighbour's plane used
};

/// Human-readable name of an AreaStatus ("fitted", "borrowed", ...).
const char* to_string(AreaStatus status);

/// A ground plane n . p + d = 0 with its fitting statistics. The normal is unit length and points up
/// (n.z >= 0), so signed_distance() is the height of a point above the plane.
struct Plane {
  Eigen::Vector3f normal{0.f, 0.f, 1.f};  ///< unit normal, oriented up
  float d = 0.f;                          ///< offset (metres): n . p + d = 0 on the plane
  Eigen::Vector3f centroid{0.f, 0.f, 0.f};     ///< mean of the fitting points (metres)
  Eigen::Vector3f eigenvalues{0.f, 0.f, 0.f};  ///< covariance eigenvalues, ascending (square metres)
  std::uint32_t fit_point_count = 0;           ///< points the plane was fitted to
  std::uint32_t area_point_count = 0;          ///< points in the area
  AreaStatus status = AreaStatus::kEmpty;      ///< what happened to the area

  /// Signed distance (metres) of (x, y, z) from the plane: positive above.
  float signed_distance(float x, float y, float z) const {
    return normal.x() * x + normal.y() * y + normal.z() * z + d;
  }
  /// Height z (metres) of the plane above (x, y); -infinity for a vertical plane.
  float height_at(float x, float y) const {
    if (normal.z() <= 1e-6f) return -std::numeric_limits<float>::infinity();
    return -(normal.x() * x + normal.y() * y + d) / normal.z();
  }
  /// True when the plane was used to classify (fitted or borrowed from a neighbour).
  bool usable() const { return status != AreaStatus::kEmpty; }
};

/// A horizontal plane at z = -sensor_height: the ground as the mount alone predicts it.
inline Plane horizontal_plane(float height_below_sensor) {
  Plane plane;
  plane.d = height_below_sensor;
  plane.centroid = {0.f, 0.f, -height_below_sensor};
  return plane;
}

/// One-pass accumulator of a point set's mean and 3x3 covariance. Sums are kept in double and
/// shifted by the first point, so far-away areas (large coordinates, small spread) lose no precision.
class CovarianceAccumulator {
 public:
  void add(float x, float y, float z) {
    if (count_ == 0) shift_ = {x, y, z};
    const Eigen::Vector3d p = Eigen::Vector3d(x, y, z) - shift_;
    sum_ += p;
    sum_outer_ += p * p.transpose();
    ++count_;
  }
  std::uint32_t count() const { return count_; }
  /// Mean of the points added (metres).
  Eigen::Vector3d mean() const { return shift_ + sum_ / static_cast<double>(count_); }
  /// Population covariance (square metres); requires count() > 0.
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d m = sum_ / static_cast<double>(count_);
    return sum_outer_ / static_cast<double>(count_) - m * m.transpose();
  }

 private:
  Eigen::Vector3d shift_{0, 0, 0};
  Eigen::Vector3d sum_{0, 0, 0};
  Eigen::Matrix3d sum_outer_ = Eigen::Matrix3d::Zero();
  std::uint32_t count_ = 0;
};

/// Fits a plane to the accumulated points: the normal is the eigenvector of the covariance's smallest
/// eigenvalue (Eigen's closed-form SelfAdjointEigenSolver::computeDirect), oriented up, and
/// d = -n . centroid (DESIGN.md step 3). Needs at least 3 points; with fewer, returns a plane whose
/// fit_point_count says so and whose normal is +z through the mean (or the origin).
Plane fit_plane(const CovarianceAccumulator& points);

/// Angle (radians) between a plane's normal and a unit reference normal.
float normal_angle(const Plane& plane, const Eigen::Vector3f& reference_normal);

}  // namespace plane_ground
