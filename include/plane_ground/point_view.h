/// @file point_view.h
/// @brief A non-owning, strided view of x, y, z floats: how the PCL-free core sees a point cloud.
///
/// Thread safety: a PointView only reads; any number of threads may read one view at once.
#pragma once

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace plane_ground {

/// Points as x, y, z floats (metres, sensor frame, z up) at a fixed byte stride. PCL's point types
/// store x, y, z as three consecutive floats, so `PointView(&cloud[0].x, cloud.size(),
/// sizeof(PointT))` views any of them without a copy.
class PointView {
 public:
  PointView() = default;
  /// @param first_x      address of the first point's x (y and z follow it)
  /// @param count        number of points
  /// @param stride_bytes distance in bytes from one point's x to the next point's x (>= 12)
  PointView(const float* first_x, std::size_t count, std::size_t stride_bytes)
      : base_(reinterpret_cast<const std::uint8_t*>(first_x)),
        count_(count),
        stride_(stride_bytes) {}

  /// A view of a packed array of 3 floats per point.
  static PointView packed(const float* xyz, std::size_t count) {
    return PointView(xyz, count, 3 * sizeof(float));
  }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  /// Pointer to point i's x; y and z are at [1] and [2]. No bounds check.
  const float* xyz(std::size_t i) const {
    return reinterpret_cast<const float*>(base_ + i * stride_);
  }
  float x(std::size_t i) const { return xyz(i)[0]; }
  float y(std::size_t i) const { return xyz(i)[1]; }
  float z(std::size_t i) const { return xyz(i)[2]; }
  Eigen::Vector3f point(std::size_t i) const {
    const float* p = xyz(i);
    return {p[0], p[1], p[2]};
  }

 private:
  const std::uint8_t* base_ = nullptr;
  std::size_t count_ = 0;
  std::size_t stride_ = 3 * sizeof(float);
};

/// A non-owning list of point indices (into a PointView). PCL's `pcl::Indices` is a vector of
/// `std::int32_t` by default, so the filters pass theirs without a copy.
struct IndexSpan {
  const std::int32_t* data = nullptr;  ///< first index, or nullptr for "every point of the view"
  std::size_t size = 0;                ///< number of indices
};

}  // namespace plane_ground
