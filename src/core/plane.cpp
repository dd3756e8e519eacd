#include <plane_ground/plane.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "kernels/cpu.h"

namespace plane_ground {

const char* to_string(AreaStatus status) {
  switch (status) {
    case AreaStatus::kEmpty:
      return "empty";
    case AreaStatus::kFitted:
      return "fitted";
    case AreaStatus::kBorrowed:
      return "borrowed";
    case AreaStatus::kRejectedNormal:
      return "rejected_normal";
    case AreaStatus::kRejectedHeight:
      return "rejected_height";
  }
  return "unknown";
}

Plane fit_plane(const CovarianceAccumulator& points) {
  Plane plane;
  plane.fit_point_count = points.count();
  if (points.count() == 0) return plane;
  const Eigen::Vector3f centroid = points.mean().cast<float>();
  plane.centroid = centroid;
  if (points.count() < 3) {
    plane.d = -centroid.z();
    return plane;
  }
  // computeDirect (closed form for 3x3) is several times faster than the iterative solver; on the
  // mean-shifted covariance it is accurate to well below a millimetre of plane offset.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
  solver.computeDirect(points.covariance().cast<float>());
  plane.eigenvalues = solver.eigenvalues();  // ascending
  Eigen::Vector3f normal = solver.eigenvectors().col(0);
  if (!normal.allFinite() || normal.squaredNorm() < 0.5f) normal = Eigen::Vector3f::UnitZ();
  if (normal.z() < 0.f) normal = -normal;
  plane.normal = normal.normalized();
  plane.d = -plane.normal.dot(centroid);
  return plane;
}

namespace {

// Sums of the selected points relative to the first point, over kLanes interleaved partial sums
// in float (each lane sees a strided slice of the area, so the sums stay small), reduced in
// double at the end. `select(i)` returns 1 or 0. Always inlined: a template called from a
// target_clones function is otherwise compiled once, for the default target (SSE2, 4 lanes), and
// the callers' AVX2 clones would call that.
template <typename Select>
__attribute__((always_inline)) inline CovarianceAccumulator accumulate_selected(
    const PointColumns& pts, Select&& select) {
  if (pts.size == 0) return {};
  constexpr std::size_t kLanes = 8;
  const float ox = pts.x[0], oy = pts.y[0], oz = pts.z[0];
  float n[kLanes] = {}, sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {}, sxx[kLanes] = {},
        sxy[kLanes] = {}, sxz[kLanes] = {}, syy[kLanes] = {}, syz[kLanes] = {}, szz[kLanes] = {};
  auto lane_add = [&](std::size_t lane, std::size_t i) {
    const float w = select(i);
    const float dx = pts.x[i] - ox, dy = pts.y[i] - oy, dz = pts.z[i] - oz;
    const float wx = w * dx, wy = w * dy, wz = w * dz;
    n[lane] += w;
    sx[lane] += wx, sy[lane] += wy, sz[lane] += wz;
    sxx[lane] += wx * dx, sxy[lane] += wx * dy, sxz[lane] += wx * dz;
    syy[lane] += wy * dy, syz[lane] += wy * dz, szz[lane] += wz * dz;
  };
  std::size_t i = 0;
  for (; i + kLanes <= pts.size; i += kLanes)
    for (std::size_t lane = 0; lane < kLanes; ++lane) lane_add(lane, i + lane);
  for (std::size_t lane = 0; i < pts.size; ++i, ++lane) lane_add(lane, i);

  double count = 0, sums[9] = {};
  for (std::size_t lane = 0; lane < kLanes; ++lane) {
    count += n[lane];
    sums[0] += sx[lane], sums[1] += sy[lane], sums[2] += sz[lane];
    sums[3] += sxx[lane], sums[4] += sxy[lane], sums[5] += sxz[lane];
    sums[6] += syy[lane], sums[7] += syz[lane], sums[8] += szz[lane];
  }
  const double shift[3] = {ox, oy, oz};
  return CovarianceAccumulator::from_shifted_sums(static_cast<std::uint32_t>(count), shift, sums);
}

}  // namespace

PLANE_GROUND_VECTOR_CLONES
CovarianceAccumulator accumulate_below(const PointColumns& points, const float* key,
                                       float ceiling) {
  return accumulate_selected(points, [&](std::size_t i) { return key[i] < ceiling ? 1.f : 0.f; });
}

PLANE_GROUND_VECTOR_CLONES
CovarianceAccumulator accumulate_near_plane(const PointColumns& points, const Plane& plane,
                                            float max_distance_m) {
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  return accumulate_selected(points, [&](std::size_t i) {
    const float distance = nx * points.x[i] + ny * points.y[i] + nz * points.z[i] + d;
    return std::fabs(distance) < max_distance_m ? 1.f : 0.f;
  });
}

PLANE_GROUND_VECTOR_CLONES
CovarianceAccumulator accumulate_near_plane(const PointColumns& points, const Plane& plane,
                                            float max_distance_m, float min_range_m,
                                            float max_range_m) {
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  const float min_r2 = min_range_m * min_range_m, max_r2 = max_range_m * max_range_m;
  return accumulate_selected(points, [&](std::size_t i) {
    const float x = points.x[i], y = points.y[i], z = points.z[i];
    const float r2 = x * x + y * y;
    const float distance = nx * x + ny * y + nz * z + d;
    return ((std::fabs(distance) < max_distance_m) & (r2 >= min_r2) & (r2 < max_r2)) ? 1.f : 0.f;
  });
}

float normal_angle(const Plane& plane, const Eigen::Vector3f& reference_normal) {
  const float cosine = std::clamp(plane.normal.dot(reference_normal), -1.f, 1.f);
  return std::acos(cosine);
}

}  // namespace plane_ground
