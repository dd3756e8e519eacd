// The mount perturbations (include/plane_ground/eval/perturb.h): the suite's names and order, the
// lookup by name, and apply_perturbation() on hand-made points, worked out by hand from the header.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval/perturb.h>

namespace {

using plane_ground::eval::Perturbation;

constexpr double kDeg = M_PI / 180.0;

// x, y, z, intensity of three points (stride 4): ahead on the road, left on the road, a car roof.
std::vector<float> three_points() {
  return {10.f, 0.f, -1.73f, 0.25f,  //
          0.f,  5.f, -1.73f, 0.5f,   //
          4.f,  2.f, -0.2f,  0.75f};
}

std::vector<float> perturbed(const std::string& name, std::vector<float> points,
                             std::size_t stride = 4, float nominal = 1.73f) {
  std::vector<std::uint32_t> labels;
  plane_ground::eval::apply_perturbation(plane_ground::eval::find_perturbation(name), nominal,
                                         stride, points, labels);
  return points;
}

void expect_point(const std::vector<float>& points, std::size_t i, double x, double y, double z,
                  const char* what) {
  ASSERT_GE(points.size(), 4 * i + 3) << what;
  EXPECT_NEAR(points[4 * i], x, 1e-5) << what << " point " << i << " x";
  EXPECT_NEAR(points[4 * i + 1], y, 1e-5) << what << " point " << i << " y";
  EXPECT_NEAR(points[4 * i + 2], z, 1e-5) << what << " point " << i << " z";
}

TEST(Perturb, SuiteNamesInOrderNoneFirst) {
  const std::vector<std::string> expected = {
      "none",          "height-1.0",        "height-0.5", "height+0.5", "height+0.8", "height+1.5",
      "vehicle_frame", "origin_raised_0.8", "pitch-10",   "pitch3",     "pitch6",     "pitch10",
      "pitch15",       "pitch20",           "pitch30",    "roll5",      "roll10",     "roll20",
      "yaw90",         "upside_down",       "drop50",     "drop90"};
  std::vector<std::string> names;
  for (const plane_ground::eval::Perturbation& p : plane_ground::eval::standard_perturbations())
    names.push_back(p.name);
  EXPECT_EQ(names, expected);
  // "none" changes nothing and tells the nominal height.
  const plane_ground::eval::Perturbation& none =
      plane_ground::eval::standard_perturbations().front();
  EXPECT_EQ(none.told_height(1.73f), 1.73f);
  EXPECT_EQ(none.shift_heights, 0.f);
  EXPECT_EQ(none.shift_m, 0.f);
  EXPECT_EQ(none.roll_deg, 0.f);
  EXPECT_EQ(none.pitch_deg, 0.f);
  EXPECT_EQ(none.yaw_deg, 0.f);
  EXPECT_FALSE(none.upside_down);
  EXPECT_EQ(none.drop_fraction, 0.f);
  EXPECT_EQ(perturbed("none", three_points()), three_points());
}

TEST(Perturb, FindByNameAndTheToldHeight) {
  EXPECT_EQ(plane_ground::eval::find_perturbation("pitch10").pitch_deg, 10.f);
  EXPECT_EQ(&plane_ground::eval::find_perturbation("none"),
            &plane_ground::eval::standard_perturbations()[0]);
  EXPECT_FLOAT_EQ(plane_ground::eval::find_perturbation("height+0.5").told_height(1.84f), 2.34f);
  EXPECT_FLOAT_EQ(plane_ground::eval::find_perturbation("height-1.0").told_height(1.73f), 0.73f);
  // Frame changes tell the nominal height: the method must find out for itself.
  EXPECT_EQ(plane_ground::eval::find_perturbation("vehicle_frame").told_height(1.73f), 1.73f);
  EXPECT_EQ(plane_ground::eval::find_perturbation("pitch30").told_height(1.73f), 1.73f);
  try {
    plane_ground::eval::find_perturbation("pitch11");
    ADD_FAILURE() << "unknown name accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'pitch11'"), std::string::npos) << message;
    for (const plane_ground::eval::Perturbation& p : plane_ground::eval::standard_perturbations())
      EXPECT_NE(message.find(p.name), std::string::npos) << p.name << " not listed: " << message;
  }
}

TEST(Perturb, Pitch10RotatesAboutY) {
  // Ry(10 deg): x' = x cos + z sin, y' = y, z' = -x sin + z cos.
  const double c = std::cos(10 * kDeg), s = std::sin(10 * kDeg);
  const std::vector<float> out = perturbed("pitch10", three_points());
  ASSERT_EQ(out.size(), 12u);
  expect_point(out, 0, 10 * c + -1.73 * s, 0, -10 * s + -1.73 * c, "pitch10");
  expect_point(out, 1, -1.73 * s, 5, -1.73 * c, "pitch10");
  expect_point(out, 2, 4 * c + -0.2 * s, 2, -4 * s + -0.2 * c, "pitch10");
  // The ground ahead goes down, and the extra field is kept.
  EXPECT_LT(out[2], -1.73f - 1.5f);
  EXPECT_EQ(out[3], 0.25f);
  EXPECT_EQ(out[7], 0.5f);
  EXPECT_EQ(out[11], 0.75f);
  // pitch-10 is the inverse rotation.
  const std::vector<float> back = perturbed("pitch-10", out);
  for (std::size_t k = 0; k < back.size(); ++k) EXPECT_NEAR(back[k], three_points()[k], 1e-5);
}

TEST(Perturb, RollAndYawRotateAboutXAndZ) {
  // Rx(20 deg): y' = y cos - z sin, z' = y sin + z cos.
  const double c = std::cos(20 * kDeg), s = std::sin(20 * kDeg);
  const std::vector<float> rolled = perturbed("roll20", three_points());
  expect_point(rolled, 1, 0, 5 * c - -1.73 * s, 5 * s + -1.73 * c, "roll20");
  expect_point(rolled, 0, 10, 1.73 * s, -1.73 * c, "roll20");
  // Rz(90 deg): (x, y) -> (-y, x).
  const std::vector<float> yawed = perturbed("yaw90", three_points());
  expect_point(yawed, 0, 0, 10, -1.73, "yaw90");
  expect_point(yawed, 2, -2, 4, -0.2, "yaw90");
}

TEST(Perturb, UpsideDownTurnsOverAboutX) {
  const std::vector<float> out = perturbed("upside_down", three_points());
  expect_point(out, 0, 10, 0, 1.73, "upside_down");
  expect_point(out, 1, 0, -5, 1.73, "upside_down");
  expect_point(out, 2, 4, -2, 0.2, "upside_down");
  EXPECT_EQ(out[7], 0.5f);
}

TEST(Perturb, VehicleFrameAndRaisedOriginShiftZ) {
  // A vehicle frame puts the ground under the sensor at z = 0: z += the nominal height.
  const std::vector<float> vehicle = perturbed("vehicle_frame", three_points(), 4, 1.84f);
  expect_point(vehicle, 0, 10, 0, -1.73 + 1.84, "vehicle_frame");
  expect_point(vehicle, 2, 4, 2, -0.2 + 1.84, "vehicle_frame");
  // The origin raised 0.8 m: everything is 0.8 m lower.
  const std::vector<float> raised = perturbed("origin_raised_0.8", three_points());
  expect_point(raised, 0, 10, 0, -1.73 - 0.8, "origin_raised_0.8");
  expect_point(raised, 1, 0, 5, -1.73 - 0.8, "origin_raised_0.8");
  expect_point(raised, 2, 4, 2, -0.2 - 0.8, "origin_raised_0.8");
  EXPECT_EQ(raised[11], 0.75f);
}

TEST(Perturb, DropKeepsTheHashedHalfWithTheirLabels) {
  // splitmix64 of indices 0..11 read as [0, 1): 0.883 0.567 0.591 0.113 0.431 0.387 0.74 0.39
  // 0.619 0.682 0.033 0.316 (the same in bench/compare_peers.py).
  const std::string kept_at_half = "111000101100";
  for (std::size_t i = 0; i < kept_at_half.size(); ++i)
    EXPECT_EQ(plane_ground::eval::keeps_point(i, 0.5f), kept_at_half[i] == '1') << "index " << i;
  EXPECT_FALSE(plane_ground::eval::keeps_point(0, 0.9f));
  EXPECT_TRUE(plane_ground::eval::keeps_point(12345, 0.f));

  const std::size_t n = 10000;
  std::vector<float> points(4 * n);
  std::vector<std::uint32_t> labels(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[4 * i] = static_cast<float>(i);  // x names the point
    points[4 * i + 1] = 1.f;
    points[4 * i + 2] = -1.5f;
    points[4 * i + 3] = static_cast<float>(i % 7);
    labels[i] = static_cast<std::uint32_t>(40 + i);
  }
  plane_ground::eval::apply_perturbation(plane_ground::eval::find_perturbation("drop50"), 1.73f, 4,
                                         points, labels);
  const std::size_t kept = labels.size();
  ASSERT_EQ(points.size(), 4 * kept);
  EXPECT_NEAR(static_cast<double>(kept), n / 2.0, 0.03 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!plane_ground::eval::keeps_point(i, 0.5f)) continue;
    ASSERT_LT(k, kept);
    EXPECT_EQ(points[4 * k], static_cast<float>(i)) << "kept point " << k;
    EXPECT_EQ(points[4 * k + 2], -1.5f);                      // not moved
    EXPECT_EQ(points[4 * k + 3], static_cast<float>(i % 7));  // extra field kept
    EXPECT_EQ(labels[k], static_cast<std::uint32_t>(40 + i)) << "label of kept point " << k;
    ++k;
  }
  EXPECT_EQ(k, kept) << "the kept points are exactly those keeps_point() keeps, in order";

  // drop90 keeps about a tenth; without labels, the points alone.
  std::vector<float> xyz(3 * n, 1.f);
  std::vector<std::uint32_t> none;
  plane_ground::eval::apply_perturbation(plane_ground::eval::find_perturbation("drop90"), 1.73f, 3,
                                         xyz, none);
  EXPECT_NEAR(static_cast<double>(xyz.size() / 3), n / 10.0, 0.02 * n);
  EXPECT_TRUE(none.empty());
}

TEST(Perturb, SizeMismatchesThrow) {
  const plane_ground::eval::Perturbation& p = plane_ground::eval::find_perturbation("pitch10");
  std::vector<float> points = three_points();
  std::vector<std::uint32_t> labels = {40, 40};  // 3 points, 2 labels
  EXPECT_THROW(plane_ground::eval::apply_perturbation(p, 1.73f, 4, points, labels),
               std::invalid_argument);
  EXPECT_EQ(points, three_points()) << "nothing changed by a failed call";
  labels.clear();
  std::vector<float> ragged = {1.f, 2.f, 3.f, 4.f, 5.f};  // not a whole number of 4-float points
  EXPECT_THROW(plane_ground::eval::apply_perturbation(p, 1.73f, 4, ragged, labels),
               std::invalid_argument);
  std::vector<float> flat = {1.f, 2.f, 1.f, 2.f};
  EXPECT_THROW(plane_ground::eval::apply_perturbation(p, 1.73f, 2, flat, labels),
               std::invalid_argument);
  // An empty cloud is fine.
  std::vector<float> empty;
  EXPECT_NO_THROW(plane_ground::eval::apply_perturbation(p, 1.73f, 4, empty, labels));
  EXPECT_TRUE(empty.empty());
}

}  // namespace
