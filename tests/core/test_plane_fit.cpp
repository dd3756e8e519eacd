// CovarianceAccumulator + fit_plane (step 3) against a reference: Eigen's JacobiSVD in double on
// the same points; degenerate inputs; normal_angle.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <plane_ground/plane.h>

#include "test_helpers.h"

namespace plane_ground {
namespace {

struct ReferencePlane {
  Eigen::Vector3d normal;  // unit, n.z >= 0
  double d;
};

// Least-squares plane through points by SVD of the centred point matrix, all in double.
ReferencePlane reference_fit(const std::vector<Eigen::Vector3f>& points) {
  Eigen::MatrixXd m(points.size(), 3);
  for (std::size_t i = 0; i < points.size(); ++i) m.row(i) = points[i].cast<double>().transpose();
  const Eigen::RowVector3d centroid = m.colwise().mean();
  m.rowwise() -= centroid;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinV);
  Eigen::Vector3d normal = svd.matrixV().col(2).normalized();
  if (normal.z() < 0) normal = -normal;
  return {normal, -normal.dot(centroid.transpose())};
}

CovarianceAccumulator accumulate(const std::vector<Eigen::Vector3f>& points) {
  CovarianceAccumulator acc;
  for (const auto& p : points) acc.add(p.x(), p.y(), p.z());
  return acc;
}

// Points on a noisy planar patch: centre c, normal tilted `tilt_deg` from +z towards azimuth
// `azimuth_deg`, half extent `half_m` along the plane, Gaussian noise `noise_m` along the normal.
std::vector<Eigen::Vector3f> noisy_patch(std::uint64_t seed, const Eigen::Vector3d& c,
                                         double tilt_deg, double azimuth_deg, double half_m,
                                         double noise_m, int count = 400) {
  test::Rng rng(seed);
  const double t = tilt_deg * M_PI / 180, a = azimuth_deg * M_PI / 180;
  const Eigen::Vector3d n(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d p = c + rng.uniform(-half_m, half_m) * u +
                              rng.uniform(-half_m, half_m) * v + noise_m * rng.normal() * n;
    points.push_back(p.cast<float>());
  }
  return points;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

struct PatchCase {
  double cx, cy, cz, tilt_deg, azimuth_deg, half_m, noise_m;
};

class FitPlaneVsReference : public ::testing::TestWithParam<PatchCase> {};

TEST_P(FitPlaneVsReference, NormalAndOffsetMatchDoubleSvd) {
  const PatchCase& c = GetParam();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto points =
        noisy_patch(seed, {c.cx, c.cy, c.cz}, c.tilt_deg, c.azimuth_deg, c.half_m, c.noise_m);
    const ReferencePlane ref = reference_fit(points);
    const CovarianceAccumulator acc = accumulate(points);
    const Plane plane = fit_plane(acc);

    EXPECT_EQ(plane.fit_point_count, points.size());
    EXPECT_NEAR(plane.normal.norm(), 1.f, 1e-5f);
    EXPECT_GE(plane.normal.z(), 0.f) << "normal not oriented up";
    EXPECT_LT(angle_between(plane.normal.cast<double>(), ref.normal), 1e-3) << "seed " << seed;
    EXPECT_NEAR(plane.d, ref.d, 1e-3) << "seed " << seed;
    // The accepted points lie on the plane as the reference sees it: height error below 1 mm at
    // the centroid.
    const Eigen::Vector3d mean = acc.mean();
    EXPECT_NEAR(ref.normal.dot(mean) + ref.d, 0.0, 1e-6);
    EXPECT_NEAR(plane.signed_distance(c.cx, c.cy, c.cz),
                ref.normal.dot(Eigen::Vector3d(c.cx, c.cy, c.cz)) + ref.d, 1e-3);
    // Eigenvalues ascending; the smallest is the noise variance along the normal.
    EXPECT_LE(plane.eigenvalues[0], plane.eigenvalues[1]);
    EXPECT_LE(plane.eigenvalues[1], plane.eigenvalues[2]);
    EXPECT_NEAR(std::sqrt(std::max(0.f, plane.eigenvalues[0])), c.noise_m, 0.3 * c.noise_m + 1e-4);
    // The fitted plane is also near the truth the points were drawn from.
    const double t = c.tilt_deg * M_PI / 180, a = c.azimuth_deg * M_PI / 180;
    const Eigen::Vector3d truth(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
    EXPECT_LT(angle_between(plane.normal.cast<double>(), truth), 0.02);
  }
}

INSTANTIATE_TEST_SUITE_P(
    TiltsAndOffsets, FitPlaneVsReference,
    ::testing::Values(
        PatchCase{5, 0, -1.73, 0, 0, 1.0, 0.01},      // level ground near the sensor
        PatchCase{10, -4, -1.5, 10, 30, 2.0, 0.01},   // a 10 degree slope
        PatchCase{-20, 15, -1, 25, 200, 2.0, 0.02},   // steep, facing another way
        PatchCase{0, 0, 0, 60, 90, 1.0, 0.005},       // steeper than any ground
        PatchCase{70, 30, -1.7, 3, 0, 1.0, 0.01},     // far area: large coordinates, 1 cm noise
        PatchCase{70, 30, -1.7, 0, 0, 0.3, 0.01},     // far and small
        PatchCase{-79, -5, -2.1, 8, 135, 2.5, 0.01},  // at the edge of the default range
        PatchCase{300, -250, 12, 5, 45, 1.0, 0.01}),  // absurdly far: still accurate
    [](const auto& info) { return "case" + std::to_string(info.index); });

TEST(CovarianceAccumulator, MeanAndCovarianceMatchTwoPassReferenceFarFromOrigin) {
  // Points ~76 m out with a 1 cm spread: a naive one-pass float sum would lose the spread.
  const auto points = noisy_patch(42, {70, 30, -1.7}, 0, 0, 0.01, 0.002, 200);
  const CovarianceAccumulator acc = accumulate(points);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov += q * q.transpose();
  }
  cov /= static_cast<double>(points.size());
  EXPECT_EQ(acc.count(), points.size());
  EXPECT_LT((acc.mean() - mean).norm(), 1e-9);
  EXPECT_LT((acc.covariance() - cov).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(cov(0, 0), 1e-5);  // the spread is really there (~(2 cm)^2 / 12)

  // And the plane of such a tiny far patch is still right: normal within 1e-3 rad, d within 1 mm.
  const auto patch = noisy_patch(43, {70, 30, -1.7}, 0, 0, 0.05, 0.0005, 300);
  const ReferencePlane ref = reference_fit(patch);
  const Plane plane = fit_plane(accumulate(patch));
  EXPECT_LT(angle_between(plane.normal.cast<double>(), ref.normal), 1e-3);
  EXPECT_NEAR(plane.d, ref.d, 1e-3);
}

// Same count, means within `mean_m`, covariances within `relative` of the largest entry.
void expect_same_moments(const CovarianceAccumulator& a, const CovarianceAccumulator& b,
                         double mean_m, double relative) {
  ASSERT_EQ(a.count(), b.count());
  EXPECT_LE((a.mean() - b.mean()).norm(), mean_m);
  const double scale = b.covariance().cwiseAbs().maxCoeff();
  EXPECT_LE((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(), relative * scale);
}

TEST(CovarianceAccumulator, MergeEqualsAddingEveryPointToOne) {
  // Two parts far apart (different shift points) and a third near the origin.
  const auto near = noisy_patch(7, {5, 0, -1.7}, 2, 0, 1.0, 0.01, 150);
  const auto far = noisy_patch(8, {-70, 40, -1.2}, 5, 90, 0.5, 0.02, 250);
  const auto origin = noisy_patch(9, {0, 0, 0}, 0, 0, 0.2, 0.01, 30);
  CovarianceAccumulator all;
  for (const auto* part : {&near, &far, &origin})
    for (const auto& p : *part) all.add(p.x(), p.y(), p.z());
  CovarianceAccumulator merged = accumulate(near);
  merged.merge(accumulate(far));
  merged.merge(accumulate(origin));
  expect_same_moments(merged, all, 1e-9, 1e-13);
  EXPECT_GT(merged.covariance()(0, 0), 100.0);  // the parts' 75 m separation is in it

  // Empty on either side: the other one, unchanged.
  CovarianceAccumulator into_empty;
  into_empty.merge(accumulate(far));
  expect_same_moments(into_empty, accumulate(far), 0, 0);
  CovarianceAccumulator with_empty = accumulate(near);
  with_empty.merge(CovarianceAccumulator{});
  expect_same_moments(with_empty, accumulate(near), 0, 0);
}

TEST(AccumulateNearPlane, RangeLimitedSumsOnlyPointsInRangeAndNearThePlane) {
  // A tilted plane through the sensor's ground and points scattered around it, out to 30 m;
  // the reference adds the wanted ones one by one.
  Plane plane;
  plane.normal = Eigen::Vector3f(0.05f, -0.02f, 1.f).normalized();
  plane.d = 1.7f;
  test::Rng rng(11);
  std::vector<float> x, y, z;
  for (int i = 0; i < 1003; ++i) {  // not a multiple of the 8 lanes
    const float px = static_cast<float>(rng.uniform(-30, 30)),
                py = static_cast<float>(rng.uniform(-30, 30));
    const float on_plane =
        -(plane.normal.x() * px + plane.normal.y() * py + plane.d) / plane.normal.z();
    x.push_back(px), y.push_back(py);
    z.push_back(on_plane + static_cast<float>(rng.uniform(-0.4, 0.4)));
  }
  const float max_distance = 0.16f, min_range = 3.f, max_range = 25.f;
  CovarianceAccumulator reference;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const float r2 = x[i] * x[i] + y[i] * y[i];
    if (std::fabs(plane.signed_distance(x[i], y[i], z[i])) < max_distance &&
        r2 >= min_range * min_range && r2 < max_range * max_range)
      reference.add(x[i], y[i], z[i]);
  }
  const PointColumns points{x.data(), y.data(), z.data(), x.size()};
  const CovarianceAccumulator in_range =
      accumulate_near_plane(points, plane, max_distance, min_range, max_range);
  // The kernel sums in float lanes, the reference in double: float rounding apart.
  expect_same_moments(in_range, reference, 1e-5, 1e-6);
  // The range limit removed points the unlimited sum keeps.
  EXPECT_GT(reference.count(), 200u);
  EXPECT_LT(in_range.count(), accumulate_near_plane(points, plane, max_distance).count());
}

TEST(FitPlane, ExactPlaneThroughThreePoints) {
  CovarianceAccumulator acc;
  acc.add(0, 0, -1);
  acc.add(1, 0, -1);
  acc.add(0, 1, -1);
  const Plane plane = fit_plane(acc);
  EXPECT_EQ(plane.fit_point_count, 3u);
  EXPECT_NEAR(plane.normal.z(), 1.f, 1e-6f);
  EXPECT_NEAR(plane.d, 1.f, 1e-6f);
  EXPECT_NEAR(plane.signed_distance(5, 5, 0), 1.f, 1e-5f);
  EXPECT_NEAR(plane.height_at(3, -2), -1.f, 1e-5f);
}

TEST(FitPlane, NormalIsOrientedUpWhicheverWayThePointsGo) {
  // A plane z = 0.2 x: the fitted normal must point up (n.z > 0) for any point order / sign of the
  // eigenvector the solver returns.
  for (int order = 0; order < 2; ++order) {
    CovarianceAccumulator acc;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) {
        const float x = order ? 9.f - i : static_cast<float>(i), y = static_cast<float>(j);
        acc.add(x, y, 0.2f * x - 1.f);
      }
    const Plane plane = fit_plane(acc);
    EXPECT_GT(plane.normal.z(), 0.f);
    // Above the plane is positive.
    EXPECT_GT(plane.signed_distance(4.f, 4.f, 5.f), 0.f);
    EXPECT_LT(plane.signed_distance(4.f, 4.f, -5.f), 0.f);
    EXPECT_NEAR(plane.normal.x(), -0.2f / std::sqrt(1.04f), 1e-5f);
  }
}

TEST(FitPlane, FewerThanThreePointsGiveAHorizontalPlaneThroughTheMean) {
  const Plane none = fit_plane(CovarianceAccumulator{});
  EXPECT_EQ(none.fit_point_count, 0u);
  EXPECT_TRUE(none.normal.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE(none.normal.allFinite());
  EXPECT_TRUE(std::isfinite(none.d));

  CovarianceAccumulator one;
  one.add(3, 4, -1.5f);
  const Plane p1 = fit_plane(one);
  EXPECT_EQ(p1.fit_point_count, 1u);
  EXPECT_TRUE(p1.normal.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_NEAR(p1.d, 1.5f, 1e-6f);

  CovarianceAccumulator two;
  two.add(0, 0, -1);
  two.add(2, 2, -2);
  const Plane p2 = fit_plane(two);
  EXPECT_EQ(p2.fit_point_count, 2u);
  EXPECT_TRUE(p2.normal.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_NEAR(p2.d, 1.5f, 1e-6f);
  EXPECT_TRUE(p2.centroid.isApprox(Eigen::Vector3f(1, 1, -1.5f)));
}

TEST(FitPlane, DegenerateInputGivesFiniteOutput) {
  // Collinear points: every plane through the line fits; any finite unit normal perpendicular to
  // the line is a right answer, NaN is not.
  CovarianceAccumulator line;
  for (int i = 0; i < 50; ++i) line.add(0.1f * i, 0.05f * i, -1.7f);
  const Plane p = fit_plane(line);
  EXPECT_TRUE(p.normal.allFinite());
  EXPECT_TRUE(std::isfinite(p.d));
  EXPECT_NEAR(p.normal.norm(), 1.f, 1e-4f);
  EXPECT_GE(p.normal.z(), 0.f);
  EXPECT_NEAR(p.normal.dot(Eigen::Vector3f(0.1f, 0.05f, 0).normalized()), 0.f, 1e-3f);
  EXPECT_NEAR(p.signed_distance(2.5f, 1.25f, -1.7f), 0.f, 1e-4f);

  // All points identical.
  CovarianceAccumulator same;
  for (int i = 0; i < 20; ++i) same.add(10.f, -3.f, -1.7f);
  const Plane q = fit_plane(same);
  EXPECT_TRUE(q.normal.allFinite());
  EXPECT_TRUE(std::isfinite(q.d));
  EXPECT_NEAR(q.normal.norm(), 1.f, 1e-4f);
  EXPECT_NEAR(q.signed_distance(10.f, -3.f, -1.7f), 0.f, 1e-4f);

  // A vertical plane (a wall): normal horizontal, height_at() says it has no height.
  CovarianceAccumulator wall;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) wall.add(5.f, 0.3f * i, -1.7f + 0.3f * j);
  const Plane w = fit_plane(wall);
  EXPECT_NEAR(std::fabs(w.normal.x()), 1.f, 1e-4f);
  EXPECT_EQ(w.height_at(0, 0), -std::numeric_limits<float>::infinity());
}

TEST(NormalAngle, AngleToReferenceNormal) {
  Plane plane;
  EXPECT_NEAR(normal_angle(plane, Eigen::Vector3f::UnitZ()), 0.f, 1e-6f);
  EXPECT_NEAR(normal_angle(plane, Eigen::Vector3f::UnitX()), static_cast<float>(M_PI / 2), 1e-6f);
  EXPECT_NEAR(normal_angle(plane, -Eigen::Vector3f::UnitZ()), static_cast<float>(M_PI), 1e-6f);
  const float t = 10.f * static_cast<float>(M_PI) / 180.f;
  plane.normal = {std::sin(t), 0.f, std::cos(t)};
  EXPECT_NEAR(normal_angle(plane, Eigen::Vector3f::UnitZ()), t, 1e-5f);
  // Rounding that pushes the dot product a hair past 1 must not give NaN.
  plane.normal = Eigen::Vector3f(0.f, 0.f, 1.0000001f);
  EXPECT_EQ(normal_angle(plane, Eigen::Vector3f::UnitZ()), 0.f);
}

TEST(Plane, HorizontalPlaneAndStatusNames) {
  const Plane p = horizontal_plane(1.73f);
  EXPECT_NEAR(p.height_at(12.f, -7.f), -1.73f, 1e-6f);
  EXPECT_NEAR(p.signed_distance(0, 0, 0), 1.73f, 1e-6f);
  EXPECT_FALSE(p.usable());  // status kEmpty: not used to classify
  EXPECT_STREQ(to_string(AreaStatus::kFitted), "fitted");
  EXPECT_STREQ(to_string(AreaStatus::kBorrowed), "borrowed");
  EXPECT_STREQ(to_string(AreaStatus::kRejectedNormal), "rejected_normal");
  EXPECT_STREQ(to_string(AreaStatus::kRejectedHeight), "rejected_height");
  EXPECT_STREQ(to_string(AreaStatus::kEmpty), "empty");
}

}  // namespace
}  // namespace plane_ground
