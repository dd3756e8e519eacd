#include <plane_ground/plane.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace plane_ground {

const char* to_string(AreaStatus status) {
  switch (status) {
    case AreaStatus::kEmpty: return "empty";
    case AreaStatus::kFitted: return "fitted";
    case AreaStatus::kBorrowed: return "borrowed";
    case AreaStatus::kRejectedNormal: return "rejected_normal";
    case AreaStatus::kRejectedHeight: return "rejected_height";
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

float normal_angle(const Plane& plane, const Eigen::Vector3f& reference_normal) {
  const float cosine = std::clamp(plane.normal.dot(reference_normal), -1.f, 1.f);
  return std::acos(cosine);
}

}  // namespace plane_ground
