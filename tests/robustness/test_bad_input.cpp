// Bad input never crashes (docs/ARCHITECTURE.md "Bad input", issue 7): every ground filter
// (planefit, ransac, gpf, rgpf) and both cores on degenerate clouds, bad indices and absurd
// parameters. Each case has one defined outcome, asserted below:
//
// | input                                  | outcome (every filter unless noted) |
// |----------------------------------------|----------------------------------------------------------|
// | empty cloud                            | no error; no kept and no removed indices | | one point
// | no error; kept + removed = 1; planefit: a point on the    | | | expected ground (z = -sensor
// height) is ground (the area  | |                                        | borrows the horizontal
// prior); gpf/rgpf/ransac: not ground | |                                        | (a plane needs
// three points)                               | | all points identical                   | no
// error; all share one label (identical points cannot    | | | differ); negative flag gives the
// complement               | | all NaN                                | nothing is ground;
// non_finite_count = size                | | +/-Inf or NaN mixed into a scan        | never ground,
// and the finite points' labels are exactly   | |                                        | those of
// the scan without them                            | | 1e30 / -1e30 / FLT_MAX coordinates     | no
// error, no UB (sanitizers); labels 0/1, partition holds;| | | finite, so not counted as non-finite
// | | every point nearer than min_range      | planefit: classified against the first ring's
// (borrowed   | |                                        | prior) plane, flat ground at -h is
// ground; with           | |                                        | classify_out_of_range = false
// nothing is ground           | | every point beyond max_range           | planefit: same as above
// with the last ring's plane        | | every point in one area                | flat ground found
// (>= 90 % ground), a box on it not       | | duplicate entries in setIndices        | each
// occurrence is segmented: output holds it as often   | |                                        |
// as given, duplicates get the same label                   | | index < 0 or >= size in setIndices
// | filter: PCL_ERROR, outputs cleared, planes empty; core:   | | | std::invalid_argument naming
// the index                    | | 10 million points (planefit)           | segmented (>= 95 % of
// the ground found); skipped in       | |                                        | sanitizer builds
// (time, memory), saying so                | | absurd parameters (negative or NaN     | validate(),
// the constructors and the setters throw        | | thresholds, zero rings / sectors,      |
// std::invalid_argument whose message names the field       | | max_range <= min_range, threads <
// 0)   |                                                           |
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/ransac_ground_filter.h>

#include "test_helpers.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PLANE_GROUND_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define PLANE_GROUND_TEST_SANITIZED 1
#endif
#endif
#ifndef PLANE_GROUND_TEST_SANITIZED
#define PLANE_GROUND_TEST_SANITIZED 0
#endif

namespace {

using plane_ground::GpfGroundFilter;
using plane_ground::GpfParams;
using plane_ground::PlaneFitGroundFilter;
using plane_ground::PlaneFitParams;
using plane_ground::RansacGroundFilter;
using plane_ground::RansacParams;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using FilterPtr = std::unique_ptr<pcl::FilterIndices<pcl::PointXYZ>>;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kSensorHeight = 1.73f;

// The four methods of docs/ARCHITECTURE.md Table 1, as the typed suite's parameter.
struct Planefit {
  static FilterPtr make() { return std::make_unique<PlaneFitGroundFilter<pcl::PointXYZ>>(true); }
  static constexpr bool kOnePointIsGround = true;
};
struct Ransac {
  static FilterPtr make() { return std::make_unique<RansacGroundFilter<pcl::PointXYZ>>(true); }
  static constexpr bool kOnePointIsGround = false;
};
struct Gpf {
  static FilterPtr make() { return std::make_unique<GpfGroundFilter<pcl::PointXYZ>>(true); }
  static constexpr bool kOnePointIsGround = false;
};
struct Rgpf {
  static FilterPtr make() {
    GpfParams params;
    params.regionwise = true;
    return std::make_unique<GpfGroundFilter<pcl::PointXYZ>>(params, true);
  }
  static constexpr bool kOnePointIsGround = false;
};

Cloud::Ptr make_cloud(const std::vector<pcl::PointXYZ>& points) {
  auto cloud = std::make_shared<Cloud>();
  for (const auto& p : points) cloud->push_back(p);
  return cloud;
}

Cloud::Ptr scan_cloud(std::uint64_t seed, std::size_t ground_points = 6000) {
  const plane_ground::test::TinyCloud tiny =
      plane_ground::test::ground_with_boxes(seed, ground_points, kSensorHeight);
  auto cloud = std::make_shared<Cloud>();
  for (std::size_t i = 0; i < tiny.size(); ++i)
    cloud->push_back({tiny.xyz[3 * i], tiny.xyz[3 * i + 1], tiny.xyz[3 * i + 2]});
  return cloud;
}

// One filter() run: kept and removed indices (removed extraction is on in every Method::make()).
struct Run {
  pcl::Indices kept, removed;
  std::vector<std::uint8_t> ground;  // per input point (1 = kept by the positive filter)
};

Run run(pcl::FilterIndices<pcl::PointXYZ>& filter, const Cloud::ConstPtr& cloud,
        const pcl::IndicesPtr& indices = nullptr, bool negative = false) {
  filter.setInputCloud(cloud);
  if (indices) filter.setIndices(indices);
  filter.setNegative(negative);
  Run r;
  filter.filter(r.kept);
  r.removed = *filter.getRemovedIndices();
  r.ground.assign(cloud->size(), 0);
  for (const auto i : (negative ? r.removed : r.kept)) r.ground[static_cast<std::size_t>(i)] = 1;
  return r;
}

// The filters' common invariant: every entry is either kept or removed, once.
void expect_partition(const Run& r, std::size_t entries) {
  EXPECT_EQ(r.kept.size() + r.removed.size(), entries);
}

template <typename M>
class BadInput : public ::testing::Test {
 protected:
  // PCL_ERROR lines of the bad-index cases are expected; keep the log readable.
  void SetUp() override { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  void TearDown() override { pcl::console::setVerbosityLevel(pcl::console::L_INFO); }
};
using Methods = ::testing::Types<Planefit, Ransac, Gpf, Rgpf>;
TYPED_TEST_SUITE(BadInput, Methods);

TYPED_TEST(BadInput, EmptyCloudGivesEmptyOutputs) {
  FilterPtr filter = TypeParam::make();
  const Run r = run(*filter, std::make_shared<Cloud>());
  EXPECT_TRUE(r.kept.empty());
  EXPECT_TRUE(r.removed.empty());
  const Run neg = run(*filter, std::make_shared<Cloud>(), nullptr, true);
  EXPECT_TRUE(neg.kept.empty());
}

TYPED_TEST(BadInput, OnePoint) {
  FilterPtr filter = TypeParam::make();
  const auto cloud = make_cloud({{6.f, 1.f, -kSensorHeight}});
  const Run r = run(*filter, cloud);
  expect_partition(r, 1);
  EXPECT_EQ(r.kept.size(), TypeParam::kOnePointIsGround ? 1u : 0u);
  const Run neg = run(*filter, cloud, nullptr, true);
  EXPECT_EQ(neg.kept.size(), TypeParam::kOnePointIsGround ? 0u : 1u);
}

TYPED_TEST(BadInput, AllPointsIdentical) {
  FilterPtr filter = TypeParam::make();
  const auto cloud = make_cloud(std::vector<pcl::PointXYZ>(1000, {6.f, 1.f, -kSensorHeight}));
  const Run r = run(*filter, cloud);
  expect_partition(r, 1000);
  EXPECT_TRUE(r.kept.empty() || r.kept.size() == 1000u) << r.kept.size();
  const Run neg = run(*filter, cloud, nullptr, true);
  EXPECT_EQ(neg.kept.size(), 1000u - r.kept.size());
}

TYPED_TEST(BadInput, AllNaNIsNeverGround) {
  FilterPtr filter = TypeParam::make();
  const auto cloud = make_cloud(std::vector<pcl::PointXYZ>(500, {kNaN, kNaN, kNaN}));
  const Run r = run(*filter, cloud);
  EXPECT_TRUE(r.kept.empty());
  EXPECT_EQ(r.removed.size(), 500u);
}

TYPED_TEST(BadInput, NonFinitePointsChangeNothingElse) {
  const auto clean = scan_cloud(11);
  auto dirty = std::make_shared<Cloud>(*clean);
  const pcl::PointXYZ bad[] = {{kInf, 0.f, -1.7f}, {-kInf, 3.f, -1.7f}, {5.f, kInf, -1.7f},
                               {5.f, 1.f, kInf},   {5.f, 1.f, -kInf},   {kNaN, 1.f, -1.7f},
                               {5.f, 1.f, kNaN},   {kInf, -kInf, kNaN}};
  for (const auto& p : bad) dirty->push_back(p);
  FilterPtr a = TypeParam::make(), b = TypeParam::make();
  const Run want = run(*a, clean);
  const Run got = run(*b, dirty);
  ASSERT_GT(want.kept.size(), 1000u);  // the scan's ground is found at all
  EXPECT_EQ(got.kept, want.kept);      // the same indices: the bad points come last, never ground
  expect_partition(got, dirty->size());
}

TYPED_TEST(BadInput, HugeFiniteCoordinates) {
  const auto clean = scan_cloud(12);
  auto cloud = std::make_shared<Cloud>(*clean);
  const float big = std::numeric_limits<float>::max();
  const pcl::PointXYZ huge[] = {{1e30f, 0.f, -1.7f}, {-1e30f, 1e30f, -1.7f}, {5.f, 1.f, 1e30f},
                                {5.f, 1.f, -1e30f},  {big, big, big},        {-big, -big, -big},
                                {big, -big, 0.f},    {1e-30f, 1e-30f, -1.7f}};
  for (const auto& p : huge) cloud->push_back(p);
  FilterPtr filter = TypeParam::make();
  const Run r = run(*filter, cloud);
  expect_partition(r, cloud->size());
  EXPECT_GT(r.kept.size(), 1000u);  // the rest of the scan is still segmented
  // Points hugely above or below every plane are not ground, whatever their area.
  for (const std::size_t i :
       {clean->size() + 2, clean->size() + 3, clean->size() + 4, clean->size() + 5})
    EXPECT_EQ(r.ground[i], 0) << "point " << i;
}

TYPED_TEST(BadInput, AllPointsInOneArea) {
  // A 0.4 m x 0.4 m patch of flat ground at 10 m, and a box face on it: one area of every layout.
  plane_ground::test::Rng rng(21);
  std::vector<pcl::PointXYZ> points;
  for (int i = 0; i < 400; ++i)
    points.push_back({static_cast<float>(10.0 + rng.uniform(-0.2, 0.2)),
                      static_cast<float>(0.5 + rng.uniform(-0.2, 0.2)),
                      static_cast<float>(-kSensorHeight + 0.005 * rng.normal())});
  for (int i = 0; i < 20; ++i)  // a box top 1 m above that ground
    points.push_back({static_cast<float>(10.0 + rng.uniform(-0.1, 0.1)),
                      static_cast<float>(0.5 + rng.uniform(-0.1, 0.1)), -kSensorHeight + 1.f});
  const auto cloud = make_cloud(points);
  FilterPtr filter = TypeParam::make();
  const Run r = run(*filter, cloud);
  expect_partition(r, cloud->size());
  std::size_t ground = 0;
  for (int i = 0; i < 400; ++i) ground += r.ground[i];
  EXPECT_GE(ground, 360u);
  for (std::size_t i = 400; i < points.size(); ++i) EXPECT_EQ(r.ground[i], 0) << i;
}

TYPED_TEST(BadInput, DuplicateIndicesAreSegmentedAsOftenAsGiven) {
  const auto cloud = scan_cloud(13);
  auto indices = std::make_shared<pcl::Indices>();
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t>(cloud->size()); i += 3) {
    indices->push_back(i);
    indices->push_back(i);  // every index twice, side by side
  }
  FilterPtr filter = TypeParam::make();
  const Run r = run(*filter, cloud, indices);
  expect_partition(r, indices->size());
  ASSERT_GT(r.kept.size(), 100u);
  ASSERT_EQ(r.kept.size() % 2, 0u);  // both copies go the same way
  for (std::size_t k = 0; k + 1 < r.kept.size(); k += 2) ASSERT_EQ(r.kept[k], r.kept[k + 1]);
}

TYPED_TEST(BadInput, OutOfRangeIndicesClearTheOutputs) {
  const auto cloud = scan_cloud(14);
  FilterPtr filter = TypeParam::make();
  // A good run first, so clearing is observable.
  ASSERT_GT(run(*filter, cloud).kept.size(), 100u);
  for (const pcl::index_t bad :
       {static_cast<pcl::index_t>(cloud->size()), pcl::index_t{-1},
        std::numeric_limits<pcl::index_t>::max(), std::numeric_limits<pcl::index_t>::min()}) {
    auto indices = std::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2, bad, 3});
    const Run r = run(*filter, cloud, indices);
    EXPECT_TRUE(r.kept.empty()) << bad;
    EXPECT_TRUE(r.removed.empty()) << bad;
  }
}

// --- the cores --------------------------------------------------------------------------------

TEST(BadInputCore, OutOfRangeIndexThrowsNamingIt) {
  const std::vector<float> xyz = {5.f, 0.f, -1.7f, 6.f, 0.f, -1.7f};
  const auto view = plane_ground::PointView::packed(xyz.data(), 2);
  const std::int32_t indices[] = {0, 7};
  const plane_ground::IndexSpan span{indices, 2};
  try {
    plane_ground::segment_ground(view, span, PlaneFitParams{});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index 7 at position 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plane_ground::segment_ground_gpf(view, span, GpfParams{}), std::invalid_argument);
}

TEST(BadInputCore, EmptyViewGivesEmptyResult) {
  const plane_ground::PointView empty;
  const auto r = plane_ground::segment_ground(empty, PlaneFitParams{});
  EXPECT_TRUE(r.ground.empty());
  EXPECT_EQ(r.planes.size(), plane_ground::AreaGrid(PlaneFitParams{}.layout).area_count());
  EXPECT_EQ(r.non_finite_count, 0u);
  GpfParams rgpf;
  rgpf.regionwise = true;
  for (const GpfParams& p : {GpfParams{}, rgpf}) {
    const auto g = plane_ground::segment_ground_gpf(empty, p);
    EXPECT_TRUE(g.ground.empty());
    for (const auto& plane : g.planes) EXPECT_FALSE(plane.usable());
  }
}

TEST(BadInputCore, AllNaNCountedAsNonFinite) {
  const std::vector<float> xyz(3 * 100, kNaN);
  const auto view = plane_ground::PointView::packed(xyz.data(), 100);
  const auto r = plane_ground::segment_ground(view, PlaneFitParams{});
  EXPECT_EQ(r.non_finite_count, 100u);
  for (const auto g : r.ground) EXPECT_EQ(g, 0);
  const auto g = plane_ground::segment_ground_gpf(view, GpfParams{});
  EXPECT_EQ(g.non_finite_count, 100u);
}

// A cloud in a turned and shifted frame is segmented in the working frame (transform_entries()),
// where a finite point near the float range's end overflows: it is in no area, never ground, and
// still not counted as non-finite, which only the NaN is (fuzz_core found the miscount).
TEST(BadInputCore, OverflowInTheWorkingFrameIsNotCountedAsNonFinite) {
  plane_ground::test::Rng rng(41);
  PlaneFitParams params;
  params.sensor_pose.roll_deg = 30.f;
  params.sensor_pose.z_m = 2.f;
  const Eigen::Matrix3f rotation = params.sensor_pose.rotation();
  const Eigen::Vector3f translation = params.sensor_pose.translation();
  std::vector<float> xyz;
  for (int i = 0; i < 4000; ++i) {
    const double r = rng.uniform(3.0, 40.0), a = rng.uniform(0.0, 2.0 * M_PI);
    const Eigen::Vector3f in_sensor(static_cast<float>(r * std::cos(a)),
                                    static_cast<float>(r * std::sin(a)), -kSensorHeight);
    const Eigen::Vector3f in_cloud = rotation * in_sensor + translation;
    xyz.insert(xyz.end(), {in_cloud.x(), in_cloud.y(), in_cloud.z()});
  }
  const std::size_t first_extra = xyz.size() / 3;
  const float big = 3e38f;  // finite; a 30-degree turn of (big, big) is not
  xyz.insert(xyz.end(), {1.f, big, big, 1.f, -big, -big, kNaN, 1.f, 1.f});
  const auto view = plane_ground::PointView::packed(xyz.data(), xyz.size() / 3);
  const auto r = plane_ground::segment_ground(view, params);
  ASSERT_FALSE(r.working_translation.isZero(0.f));  // the transformed path, where it overflows
  EXPECT_EQ(r.non_finite_count, 1u);
  EXPECT_EQ(r.diagnosis.finite_count, first_extra + 2);
  for (std::size_t i = first_extra; i < first_extra + 3; ++i) EXPECT_EQ(r.ground[i], 0) << i;
  std::size_t ground = 0;
  for (std::size_t i = 0; i < first_extra; ++i) ground += r.ground[i];
  EXPECT_GT(ground, 3800u);  // the plane is still found
}

// Flat ground at -h nearer than min_range / beyond max_range: no area has fitting points, so every
// area borrows the horizontal prior; classify_out_of_range decides whether it is used.
TEST(BadInputCore, EveryPointOutsideTheRange) {
  plane_ground::test::Rng rng(31);
  for (const double r_lo : {0.5, 90.0}) {
    std::vector<float> xyz;
    for (int i = 0; i < 2000; ++i) {
      const double r = r_lo + rng.uniform(0.0, 1.5), a = rng.uniform(0.0, 2.0 * M_PI);
      xyz.insert(xyz.end(), {static_cast<float>(r * std::cos(a)),
                             static_cast<float>(r * std::sin(a)), -kSensorHeight});
    }
    const auto view = plane_ground::PointView::packed(xyz.data(), 2000);
    PlaneFitParams params;
    params.enable_column_check = false;  // isolate the range rule
    const auto in = plane_ground::segment_ground(view, params);
    std::size_t ground = 0;
    for (const auto g : in.ground) ground += g;
    EXPECT_EQ(ground, 2000u) << "ranges from " << r_lo;
    for (const auto& plane : in.planes) EXPECT_NE(plane.status, plane_ground::AreaStatus::kFitted);
    params.classify_out_of_range = false;
    const auto out = plane_ground::segment_ground(view, params);
    for (const auto g : out.ground) ASSERT_EQ(g, 0) << "ranges from " << r_lo;
  }
}

// GPF's slabs along x: a cloud whose x extent overflows a float (FLT_MAX - -FLT_MAX = inf) must
// not cast a NaN or an infinity to a segment number (undefined behaviour; fuzz_core).
TEST(BadInputCore, GpfSegmentsOverAnOverflowingExtent) {
  const float big = std::numeric_limits<float>::max();
  std::vector<float> xyz = {-big, 0.f, -1.7f, big, 0.f, -1.7f, 0.f, 0.f, -1.7f, 1.f, 1.f, -1.7f};
  const auto view = plane_ground::PointView::packed(xyz.data(), 4);
  GpfParams params;
  params.segments_along_x = 3;
  const auto r = plane_ground::segment_ground_gpf(view, params);
  EXPECT_EQ(r.ground.size(), 4u);
  EXPECT_EQ(r.planes.size(), 3u);
}

// The column grid of the planefit core: a range beyond any uint32 cell number (1e30 m, or an
// overflowing hypot = inf) is clamped to the last cell, never cast out of range (fuzz_core).
TEST(BadInputCore, ColumnOfAnOverflowingRange) {
  const std::vector<float> xyz = {1e30f, 1e30f, -1.7f, 3e38f, 3e38f, -1.7f, 5.f, 0.f, -1.7f};
  const auto view = plane_ground::PointView::packed(xyz.data(), 3);
  const auto r = plane_ground::segment_ground(view, PlaneFitParams{});
  EXPECT_EQ(r.ground.size(), 3u);
  EXPECT_EQ(r.non_finite_count, 0u);
}

TEST(BadInputCore, TenMillionPoints) {
  if (PLANE_GROUND_TEST_SANITIZED)
    GTEST_SKIP() << "10 million points skipped in a sanitizer build (minutes and gigabytes of "
                    "shadow memory); the Release suite runs it";
  constexpr std::size_t kPoints = 10'000'000;
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(kPoints);  // 160 MB
  plane_ground::test::Rng rng(41);
  for (std::size_t i = 0; i < kPoints; ++i) {
    // Ground everywhere 3-60 m, every 10th point 1 m above it (obstacle returns).
    const float r = static_cast<float>(rng.uniform(3.0, 60.0));
    const float a = static_cast<float>(rng.uniform(0.0, 2.0 * M_PI));
    const float z = -kSensorHeight + (i % 10 == 0 ? 1.f : 0.f);
    (*cloud)[i] = pcl::PointXYZ(r * std::cos(a), r * std::sin(a), z);
  }
  PlaneFitParams params;
  params.num_threads = 0;
  PlaneFitGroundFilter<pcl::PointXYZ> filter(params);
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  std::size_t ground_found = 0, obstacles_kept = 0;
  for (const auto i : kept) (i % 10 == 0 ? obstacles_kept : ground_found) += 1;
  EXPECT_GE(ground_found, kPoints / 10 * 9 * 95 / 100);
  EXPECT_LE(obstacles_kept, kPoints / 10 / 100);
}

// --- absurd parameters --------------------------------------------------------------------------

template <typename Params>
void expect_rejected(const std::function<void(Params&)>& spoil, const std::string& field) {
  Params params;
  spoil(params);
  try {
    params.validate();
    ADD_FAILURE() << field << ": accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name " << field;
  }
}

TEST(BadParams, PlaneFitParamsNameTheField) {
  using P = PlaneFitParams;
  expect_rejected<P>([](P& p) { p.sensor_height_m = kInf; }, "sensor_height_m");
  expect_rejected<P>([](P& p) { p.sensor_pose.pitch_deg = kNaN; }, "sensor_pose");
  expect_rejected<P>([](P& p) { p.mount_height_tolerance_m = 0.f; }, "mount_height_tolerance_m");
  expect_rejected<P>([](P& p) { p.mount_level_tilt_deg = -1.f; }, "mount_level_tilt_deg");
  expect_rejected<P>([](P& p) { p.sensor_height_m = kNaN; }, "sensor_height_m");
  expect_rejected<P>([](P& p) { p.distance_threshold_m = -0.1f; }, "distance_threshold_m");
  expect_rejected<P>([](P& p) { p.distance_threshold_m = kNaN; }, "distance_threshold_m");
  expect_rejected<P>([](P& p) { p.distance_threshold_m = kInf; }, "distance_threshold_m");
  expect_rejected<P>([](P& p) { p.seed_height_margin_m = -1.f; }, "seed_height_margin_m");
  expect_rejected<P>([](P& p) { p.prediction_margin_m = kNaN; }, "prediction_margin_m");
  expect_rejected<P>([](P& p) { p.reflection_depth_m = 0.f; }, "reflection_depth_m");
  expect_rejected<P>([](P& p) { p.max_depth_below_m = -1.f; }, "max_depth_below_m");
  expect_rejected<P>([](P& p) { p.max_height_step_m = kNaN; }, "max_height_step_m");
  expect_rejected<P>([](P& p) { p.max_normal_angle_deg = -5.f; }, "max_normal_angle_deg");
  expect_rejected<P>([](P& p) { p.max_normal_angle_deg = 90.f; }, "max_normal_angle_deg");
  expect_rejected<P>([](P& p) { p.lowest_point_count = 0; }, "lowest_point_count");
  expect_rejected<P>([](P& p) { p.min_fit_points = 2; }, "min_fit_points");
  expect_rejected<P>([](P& p) { p.min_height_fit_points = 0; }, "min_height_fit_points");
  expect_rejected<P>([](P& p) { p.min_height_fit_points = p.min_fit_points + 1; },
                     "min_height_fit_points");
  expect_rejected<P>([](P& p) { p.fit_iterations = 0; }, "fit_iterations");
  expect_rejected<P>([](P& p) { p.column_azimuth_deg = 0.f; }, "column_azimuth_deg");
  expect_rejected<P>([](P& p) { p.column_radial_m = kNaN; }, "column_radial_m");
  expect_rejected<P>([](P& p) { p.column_gap_m = -1.f; }, "column_gap_m");
  expect_rejected<P>([](P& p) { p.beam_spacing_deg = -1.f; }, "beam_spacing_deg");
  expect_rejected<P>([](P& p) { p.column_cap_m = 0.f; }, "column_cap_m");
  expect_rejected<P>([](P& p) { p.sparse_foot_reach_m = -1.f; }, "sparse_foot_reach_m");
  expect_rejected<P>([](P& p) { p.sparse_foot_reach_m = kNaN; }, "sparse_foot_reach_m");
  expect_rejected<P>([](P& p) { p.sparse_surface_m = -0.01f; }, "sparse_surface_m");
  expect_rejected<P>([](P& p) { p.sparse_surface_m = 0.9f; }, "sparse_surface_m");
  expect_rejected<P>([](P& p) { p.sparse_surface_m = kNaN; }, "sparse_surface_m");
  expect_rejected<P>([](P& p) { p.num_threads = -1; }, "num_threads");
  expect_rejected<P>([](P& p) { p.layout.zones.clear(); }, "layout.zones");
  expect_rejected<P>([](P& p) { p.layout.zones[1].rings = 0; }, "layout.zones[1].rings");
  expect_rejected<P>([](P& p) { p.layout.zones[2].sectors = 0; }, "layout.zones[2].sectors");
  expect_rejected<P>([](P& p) { p.layout.min_range_m = -1.f; }, "layout.min_range_m");
  expect_rejected<P>([](P& p) { p.layout.min_range_m = kNaN; }, "layout.min_range_m");
  // max_range <= min_range: the first zone ends where it starts, or before.
  expect_rejected<P>([](P& p) { p.layout.min_range_m = 100.f; }, "layout.zones[0].outer_radius_m");
  expect_rejected<P>(
      [](P& p) {
        p.layout.zones = {{2.7f, 1, 1}};
      },
      "layout.zones[0].outer_radius_m");
  expect_rejected<P>([](P& p) { p.layout.zones[3].outer_radius_m = kNaN; },
                     "layout.zones[3].outer_radius_m");
  expect_rejected<P>([](P& p) { p.layout.zones = {{80.f, 100000, 1000}}; }, "layout.zones");
}

TEST(BadParams, BaselineParamsNameTheField) {
  using R = RansacParams;
  expect_rejected<R>([](R& p) { p.sensor_height_m = 0.f; }, "RansacParams.sensor_height_m");
  expect_rejected<R>([](R& p) { p.distance_threshold_m = -1.f; }, "distance_threshold_m");
  expect_rejected<R>([](R& p) { p.distance_threshold_m = kNaN; }, "distance_threshold_m");
  expect_rejected<R>([](R& p) { p.max_angle_deg = 0.f; }, "max_angle_deg");
  expect_rejected<R>([](R& p) { p.max_iterations = 0; }, "max_iterations");
  expect_rejected<R>([](R& p) { p.num_threads = -3; }, "num_threads");
  using G = GpfParams;
  expect_rejected<G>([](G& p) { p.sensor_height_m = kNaN; }, "GpfParams.sensor_height_m");
  expect_rejected<G>([](G& p) { p.distance_threshold_m = -0.3f; }, "distance_threshold_m");
  expect_rejected<G>([](G& p) { p.seed_height_margin_m = kNaN; }, "seed_height_margin_m");
  expect_rejected<G>([](G& p) { p.lowest_point_count = 0; }, "lowest_point_count");
  expect_rejected<G>([](G& p) { p.iterations = 0; }, "iterations");
  expect_rejected<G>([](G& p) { p.segments_along_x = 0; }, "segments_along_x");
  expect_rejected<G>([](G& p) { p.num_threads = -1; }, "num_threads");
  expect_rejected<G>([](G& p) { p.layout.zones[0].rings = 0; }, "GpfParams.layout.zones[0].rings");
  expect_rejected<G>([](G& p) { p.layout.zones[0].sectors = 0; }, "layout.zones[0].sectors");
  expect_rejected<G>([](G& p) { p.layout.zones = {{1.f, 1, 1}}; }, "outer_radius_m");
}

TEST(BadParams, FiltersRejectBadValuesAndKeepTheirParameters) {
  PlaneFitGroundFilter<pcl::PointXYZ> planefit;
  RansacGroundFilter<pcl::PointXYZ> ransac;
  GpfGroundFilter<pcl::PointXYZ> gpf;
  EXPECT_THROW(planefit.setDistanceThreshold(-1.f), std::invalid_argument);
  EXPECT_THROW(planefit.setSensorHeight(kNaN), std::invalid_argument);
  EXPECT_THROW(planefit.setNumberOfThreads(-1), std::invalid_argument);
  EXPECT_THROW(ransac.setDistanceThreshold(kNaN), std::invalid_argument);
  EXPECT_THROW(ransac.setNumberOfThreads(-2), std::invalid_argument);
  EXPECT_THROW(gpf.setSensorHeight(-1.73f), std::invalid_argument);
  EXPECT_THROW(gpf.setNumberOfThreads(-1), std::invalid_argument);
  // A rejected setter leaves the filter as it was.
  EXPECT_EQ(planefit.getDistanceThreshold(), PlaneFitParams{}.distance_threshold_m);
  EXPECT_EQ(ransac.getNumberOfThreads(), RansacParams{}.num_threads);
  EXPECT_EQ(gpf.getSensorHeight(), GpfParams{}.sensor_height_m);
  PlaneFitParams zero_sectors;
  zero_sectors.layout.zones[0].sectors = 0;
  EXPECT_THROW(PlaneFitGroundFilter<pcl::PointXYZ>{zero_sectors}, std::invalid_argument);
  GpfParams zero_rings;
  zero_rings.layout.zones[0].rings = 0;
  EXPECT_THROW(GpfGroundFilter<pcl::PointXYZ>{zero_rings}, std::invalid_argument);
}

}  // namespace
