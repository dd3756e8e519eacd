/// @file plane.h
/// @brief Plane values and the one plane-fitting kernel every method shares.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace plane_ground {

/// Why an area got the plane it has (docs/ARCHITECTURE.md, "The method", steps 2-4).
enum class AreaStatus : std::uint8_t {
  kEmpty = 0,       ///< no points in the area: nothing to fit or classify
  kFitted,          ///< plane fitted to the area's own screened points and accepted (with
                    ///< fewer than min_fit_points, the neighbour's normal through their mean:
                    ///< fit_point_count says how many, eigenvalues are zero)
  kBorrowed,        ///< too few (screened) points: the nearer neighbour's plane is used instead
  kRejectedNormal,  ///< normal too far from the reference normal (a wall, Fig. 6): neighbour's
                    ///< plane used
  kRejectedHeight,  ///< plane steps too far from the neighbour's prediction: neighbour's plane used
};

/// Human-readable name of an AreaStatus ("fitted", "borrowed", ...).
const char* to_string(AreaStatus status);

/// A ground plane n . p + d = 0 with its fitting statistics. The normal is unit length and points
/// up (n.z >= 0), so signed_distance() is the height of a point above the plane.
struct Plane {
  Eigen::Vector3f normal{0.f, 0.f, 1.f};    ///< unit normal, oriented up
  float d = 0.f;                            ///< offset (metres): n . p + d = 0 on the plane
  Eigen::Vector3f centroid{0.f, 0.f, 0.f};  ///< mean of the fitting points (metres)
  Eigen::Vector3f eigenvalues{0.f, 0.f,
                              0.f};        ///< covariance eigenvalues, ascending (square metres)
  std::uint32_t fit_point_count = 0;       ///< points the plane was fitted to
  std::uint32_t area_point_count = 0;      ///< points in the area
  AreaStatus status = AreaStatus::kEmpty;  ///< what happened to the area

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

/// One-pass accumulator of a point set's mean and 3x3 covariance. Plain scalar sums in double,
/// shifted by the first point, so far-away areas (large coordinates, small spread) lose no
/// precision and the per-point cost stays a dozen multiply-adds.
class CovarianceAccumulator {
 public:
  void add(float x, float y, float z) {
    if (count_ == 0) {
      shift_x_ = x;
      shift_y_ = y;
      shift_z_ = z;
    }
    const double dx = static_cast<double>(x) - shift_x_;
    const double dy = static_cast<double>(y) - shift_y_;
    const double dz = static_cast<double>(z) - shift_z_;
    sx_ += dx, sy_ += dy, sz_ += dz;
    sxx_ += dx * dx, sxy_ += dx * dy, sxz_ += dx * dz;
    syy_ += dy * dy, syz_ += dy * dz, szz_ += dz * dz;
    ++count_;
  }
  /// Adds `count` points at once from their sums relative to a shift point: sum of (p - shift)
  /// (sx, sy, sz) and of the products (sxx ... szz). Lets batch kernels accumulate in their own
  /// order. Only valid on an empty accumulator.
  static CovarianceAccumulator from_shifted_sums(std::uint32_t count, const double shift[3],
                                                 const double sums[9]) {
    CovarianceAccumulator acc;
    acc.count_ = count;
    acc.shift_x_ = shift[0], acc.shift_y_ = shift[1], acc.shift_z_ = shift[2];
    acc.sx_ = sums[0], acc.sy_ = sums[1], acc.sz_ = sums[2];
    acc.sxx_ = sums[3], acc.sxy_ = sums[4], acc.sxz_ = sums[5];
    acc.syy_ = sums[6], acc.syz_ = sums[7], acc.szz_ = sums[8];
    return acc;
  }
  /// Adds the points another accumulator holds, as if each had been added here (up to rounding):
  /// its sums are moved to this accumulator's shift point in double. Lets independent parts of a
  /// point set be accumulated apart (in parallel) and combined in a fixed order.
  void merge(const CovarianceAccumulator& other) {
    if (other.count_ == 0) return;
    if (count_ == 0) {
      *this = other;
      return;
    }
    // p - shift = (p - other.shift) + c, with c = other.shift - shift.
    const double cx = other.shift_x_ - shift_x_, cy = other.shift_y_ - shift_y_,
                 cz = other.shift_z_ - shift_z_;
    const double n = static_cast<double>(other.count_);
    sxx_ += other.sxx_ + 2 * cx * other.sx_ + n * cx * cx;
    sxy_ += other.sxy_ + cx * other.sy_ + cy * other.sx_ + n * cx * cy;
    sxz_ += other.sxz_ + cx * other.sz_ + cz * other.sx_ + n * cx * cz;
    syy_ += other.syy_ + 2 * cy * other.sy_ + n * cy * cy;
    syz_ += other.syz_ + cy * other.sz_ + cz * other.sy_ + n * cy * cz;
    szz_ += other.szz_ + 2 * cz * other.sz_ + n * cz * cz;
    sx_ += other.sx_ + n * cx, sy_ += other.sy_ + n * cy, sz_ += other.sz_ + n * cz;
    count_ += other.count_;
  }
  std::uint32_t count() const { return count_; }
  /// Mean of the points added (metres); requires count() > 0.
  Eigen::Vector3d mean() const {
    const double n = static_cast<double>(count_);
    return {shift_x_ + sx_ / n, shift_y_ + sy_ / n, shift_z_ + sz_ / n};
  }
  /// Population covariance (square metres); requires count() > 0.
  Eigen::Matrix3d covariance() const {
    const double n = static_cast<double>(count_);
    const double mx = sx_ / n, my = sy_ / n, mz = sz_ / n;
    Eigen::Matrix3d c;
    c(0, 0) = sxx_ / n - mx * mx;
    c(0, 1) = c(1, 0) = sxy_ / n - mx * my;
    c(0, 2) = c(2, 0) = sxz_ / n - mx * mz;
    c(1, 1) = syy_ / n - my * my;
    c(1, 2) = c(2, 1) = syz_ / n - my * mz;
    c(2, 2) = szz_ / n - mz * mz;
    return c;
  }

 private:
  double shift_x_ = 0, shift_y_ = 0, shift_z_ = 0;
  double sx_ = 0, sy_ = 0, sz_ = 0;
  double sxx_ = 0, sxy_ = 0, sxz_ = 0, syy_ = 0, syz_ = 0, szz_ = 0;
  std::uint32_t count_ = 0;
};

/// Points as separate coordinate arrays (metres), the layout the batch kernels below stream
/// through.
struct PointColumns {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  std::size_t size = 0;
};

/// The covariance of the points whose `key[i]` is below `ceiling` (seed selection: key = height).
/// Branch-free over fixed lanes, so the compiler vectorises it; the summation order is fixed, so
/// the result does not depend on threads or vector width.
CovarianceAccumulator accumulate_below(const PointColumns& points, const float* key, float ceiling);

/// The covariance of the points within `max_distance_m` of `plane` (|signed distance| below it):
/// the refit step of an iterative plane fit. Same properties as accumulate_below().
CovarianceAccumulator accumulate_near_plane(const PointColumns& points, const Plane& plane,
                                            float max_distance_m);

/// The same, restricted to the points whose horizontal range sqrt(x^2 + y^2) lies in
/// [min_range_m, max_range_m) (metres).
CovarianceAccumulator accumulate_near_plane(const PointColumns& points, const Plane& plane,
                                            float max_distance_m, float min_range_m,
                                            float max_range_m);

/// Fits a plane to the accumulated points: the normal is the eigenvector of the covariance's
/// smallest eigenvalue (Eigen's closed-form SelfAdjointEigenSolver::computeDirect), oriented up,
/// and d = -n . centroid (docs/ARCHITECTURE.md step 3). Needs at least 3 points; with fewer,
/// returns a plane whose fit_point_count says so and whose normal is +z through the mean (or the
/// origin).
Plane fit_plane(const CovarianceAccumulator& points);

/// Angle (radians) between a plane's normal and a unit reference normal.
float normal_angle(const Plane& plane, const Eigen::Vector3f& reference_normal);

}  // namespace plane_ground
