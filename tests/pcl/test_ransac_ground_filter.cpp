// RansacGroundFilter: the pcl::FilterIndices contract (negative x removed indices x keep-organized,
// setIndices, NaN, empty, bad parameters), repeatability, and the baseline's known weakness: one
// plane for the whole scan misses the ground beyond a change of slope.
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/ransac_ground_filter.h>
#include <plane_ground/sim/simulator.h>

#include <plane_ground/impl/ransac_ground_filter.hpp>  // also for a point type not precompiled
#include "baseline_scenes.h"

using plane_ground::AreaStatus;
using plane_ground::RansacGroundFilter;
using plane_ground::RansacParams;
namespace sim = plane_ground::sim;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using plane_ground::test::as_set;
using plane_ground::test::kHeight;
using plane_ground::test::LabelledScan;
using plane_ground::test::Rates;
using plane_ground::test::road_with_van;
using plane_ground::test::score;
using plane_ground::test::simulate;

// ---- the filter contract ----------------------------------------------------------------------

class RansacContract : public ::testing::TestWithParam<std::tuple<bool, bool, bool>> {};

TEST_P(RansacContract, NegativeRemovedOrganizedMatrix) {
  const auto [negative, extract_removed, keep_organized] = GetParam();
  const LabelledScan scan = simulate(road_with_van(), 7);
  RansacGroundFilter<pcl::PointXYZ> filter(extract_removed);
  filter.setInputCloud(scan.cloud);
  filter.setNegative(negative);
  filter.setKeepOrganized(keep_organized);

  pcl::Indices kept;
  filter.filter(kept);
  const std::vector<std::uint8_t>& labels = filter.getResult().ground;
  ASSERT_EQ(labels.size(), scan.cloud->size());
  ASSERT_EQ(filter.getPlane().status, AreaStatus::kFitted);
  // Kept = the entries whose label says ground (non-ground with negative), in cloud order.
  pcl::Indices expected;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if ((labels[i] != 0) != negative) expected.push_back(static_cast<pcl::index_t>(i));
  EXPECT_EQ(kept, expected);
  if (extract_removed) {
    const pcl::Indices& removed = *filter.getRemovedIndices();
    EXPECT_EQ(kept.size() + removed.size(), scan.cloud->size());
    const auto kept_set = as_set(kept);
    for (pcl::index_t i : removed) EXPECT_EQ(kept_set.count(i), 0u);
  } else {
    EXPECT_TRUE(filter.getRemovedIndices()->empty());
  }

  pcl::PointCloud<pcl::PointXYZ> out;
  filter.filter(out);
  if (keep_organized) {
    ASSERT_EQ(out.size(), scan.cloud->size());
    EXPECT_EQ(out.width, scan.cloud->width);
    EXPECT_EQ(out.height, scan.cloud->height);
    const auto kept_set = as_set(kept);
    for (std::size_t i = 0; i < out.size(); i += 97) {
      const bool is_kept = kept_set.count(static_cast<pcl::index_t>(i)) != 0;
      if (is_kept && std::isfinite((*scan.cloud)[i].x)) {
        EXPECT_EQ(out[i].x, (*scan.cloud)[i].x);
      } else if (!is_kept) {
        EXPECT_TRUE(std::isnan(out[i].x));
      }
    }
  } else {
    EXPECT_EQ(out.size(), kept.size());
  }

  // The labels are right on this easy scene: ground within 0.2 m of the road, the box is not.
  const pcl::Indices ground = negative ? pcl::Indices{} : kept;
  if (!negative) {
    const Rates r = score(scan, ground, [](const pcl::PointXYZ& p) { return std::isfinite(p.x); });
    EXPECT_GT(r.recall, 0.99);
    EXPECT_GT(r.precision, 0.97);
  }
}

INSTANTIATE_TEST_SUITE_P(Matrix, RansacContract,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(),
                                            ::testing::Bool()));

TEST(RansacGroundFilter, NegativeIsTheComplement) {
  const LabelledScan scan = simulate(road_with_van(), 8);
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(scan.cloud);
  pcl::Indices ground, rest;
  filter.filter(ground);
  filter.setNegative(true);
  filter.filter(rest);
  EXPECT_EQ(ground.size() + rest.size(), scan.cloud->size());
  const auto g = as_set(ground);
  for (pcl::index_t i : rest) EXPECT_EQ(g.count(i), 0u);
}

TEST(RansacGroundFilter, HonoursSetIndices) {
  const LabelledScan scan = simulate(road_with_van(), 9);
  auto subset = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < scan.cloud->size(); i += 3) subset->push_back(static_cast<int>(i));
  RansacGroundFilter<pcl::PointXYZ> full, part;
  full.setInputCloud(scan.cloud);
  part.setInputCloud(scan.cloud);
  part.setIndices(subset);
  pcl::Indices full_ground, part_ground;
  full.filter(full_ground);
  part.filter(part_ground);
  ASSERT_EQ(part.getResult().ground.size(), subset->size());
  ASSERT_FALSE(part_ground.empty());
  const auto allowed = as_set(*subset);
  for (pcl::index_t i : part_ground) EXPECT_EQ(allowed.count(i), 1u) << i;
  // The subset's plane is the same road: its labels agree with the full scan's almost everywhere.
  const auto full_set = as_set(full_ground);
  std::size_t agree = 0;
  const auto part_set = as_set(part_ground);
  for (pcl::index_t i : *subset) agree += full_set.count(i) == part_set.count(i);
  EXPECT_GT(static_cast<double>(agree) / static_cast<double>(subset->size()), 0.995);
}

TEST(RansacGroundFilter, NonFinitePointsAreNeverGround) {
  LabelledScan scan = simulate(road_with_van(), 10);
  // Poison a few ground points: NaN in each coordinate, and an infinity.
  const std::vector<std::size_t> poisoned = {100 * 720 / 100 + 5, 60 * 720 + 3, 61 * 720 + 400,
                                             62 * 720 + 10};
  (*scan.cloud)[poisoned[0]].x = kNaN;
  (*scan.cloud)[poisoned[1]].y = kNaN;
  (*scan.cloud)[poisoned[2]].z = kNaN;
  (*scan.cloud)[poisoned[3]].x = std::numeric_limits<float>::infinity();
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(scan.cloud);
  pcl::Indices ground;
  filter.filter(ground);
  const auto g = as_set(ground);
  for (std::size_t i : poisoned) EXPECT_EQ(g.count(static_cast<pcl::index_t>(i)), 0u);
  std::size_t nan_rays = 0;
  for (std::size_t i = 0; i < scan.cloud->size(); ++i)
    if (!std::isfinite((*scan.cloud)[i].x)) {
      ++nan_rays;
      EXPECT_EQ(g.count(static_cast<pcl::index_t>(i)), 0u);
    }
  EXPECT_GT(nan_rays, 1000u);  // the sky rays of the organized scan
  EXPECT_GE(filter.getResult().non_finite_count, nan_rays);
}

TEST(RansacGroundFilter, EmptyCloudGivesEmptyOutput) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  RansacGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  pcl::PointCloud<pcl::PointXYZ> out;
  filter.filter(out);
  EXPECT_TRUE(out.empty());
}

TEST(RansacGroundFilter, TooFewCandidatesMeansNoGround) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->push_back({5.f, 0.f, -kHeight});
  cloud->push_back({6.f, 0.f, -kHeight});
  cloud->push_back({5.f, 3.f, 2.f});  // far above the candidate band
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_EQ(filter.getPlane().status, AreaStatus::kEmpty);
  EXPECT_EQ(filter.getPlane().area_point_count, 2u);
}

TEST(RansacGroundFilter, RejectsAPlaneFarFromTheExpectedGround) {
  // Only a distant 8 deg ramp lies in the candidate band: RANSAC finds it (8 < 10 deg), but
  // extended back to the sensor it passes 6.6 m below it, not 1.73 m: not the ground here.
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const float rise = std::tan(8.f * static_cast<float>(M_PI) / 180.f);
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const float x = 30.f + 0.25f * static_cast<float>(i),
                  y = -5.f + 0.25f * static_cast<float>(j);
      cloud->push_back({x, y, -kHeight + rise * (x - 35.f)});
    }
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(filter.getPlane().status, AreaStatus::kRejectedHeight);
  EXPECT_NEAR(filter.getPlane().height_at(0.f, 0.f), -kHeight - 35.f * rise, 0.05f);
  EXPECT_TRUE(kept.empty());
}

TEST(RansacGroundFilter, OutOfRangeIndicesReportAnErrorAndClearTheOutput) {
  const LabelledScan scan = simulate(road_with_van(), 12);
  auto bad =
      std::make_shared<pcl::Indices>(pcl::Indices{0, 1, static_cast<int>(scan.cloud->size())});
  RansacGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(scan.cloud);
  filter.setIndices(bad);
  pcl::Indices kept = {42};
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  EXPECT_TRUE(filter.getPlanes().empty());
}

TEST(RansacGroundFilter, InvalidParamsThrowNamingTheField) {
  auto expect_field = [](auto mutate, const std::string& field) {
    RansacParams params;
    mutate(params);
    try {
      RansacGroundFilter<pcl::PointXYZ> filter(params);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("RansacParams." + field), std::string::npos) << e.what();
    }
  };
  expect_field([](RansacParams& p) { p.distance_threshold_m = 0.f; }, "distance_threshold_m");
  expect_field([](RansacParams& p) { p.distance_threshold_m = kNaN; }, "distance_threshold_m");
  expect_field([](RansacParams& p) { p.sensor_height_m = -1.f; }, "sensor_height_m");
  expect_field([](RansacParams& p) { p.max_angle_deg = 0.f; }, "max_angle_deg");
  expect_field([](RansacParams& p) { p.max_angle_deg = 90.f; }, "max_angle_deg");
  expect_field([](RansacParams& p) { p.max_iterations = 0; }, "max_iterations");
  expect_field([](RansacParams& p) { p.num_threads = -1; }, "num_threads");

  RansacGroundFilter<pcl::PointXYZ> filter;
  EXPECT_THROW(filter.setSensorHeight(0.f), std::invalid_argument);
  EXPECT_THROW(filter.setDistanceThreshold(-0.1f), std::invalid_argument);
  EXPECT_THROW(filter.setNumberOfThreads(-2), std::invalid_argument);
  EXPECT_FLOAT_EQ(filter.getSensorHeight(), 1.73f);  // a rejected value leaves the old one
  filter.setDistanceThreshold(0.3f);
  EXPECT_FLOAT_EQ(filter.getParams().distance_threshold_m, 0.3f);
}

TEST(RansacGroundFilter, RepeatsExactlyAndForAnyThreadCount) {
  const LabelledScan scan = simulate(road_with_van(), 13);
  pcl::Indices first, second, threaded;
  RansacGroundFilter<pcl::PointXYZ> a, b;
  a.setInputCloud(scan.cloud);
  b.setInputCloud(scan.cloud);
  a.filter(first);
  b.filter(second);
  EXPECT_EQ(first, second);
  EXPECT_EQ(a.getPlane().normal, b.getPlane().normal);
  EXPECT_EQ(a.getPlane().d, b.getPlane().d);
  a.filter(second);  // the same object again
  EXPECT_EQ(first, second);
  b.setNumberOfThreads(2);
  b.filter(threaded);
  EXPECT_EQ(first, threaded);
}

TEST(RansacGroundFilter, FindsTheRoadPlane) {
  const LabelledScan scan = simulate(road_with_van(), 14);
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(scan.cloud);
  pcl::Indices kept;
  filter.filter(kept);
  const plane_ground::Plane& plane = filter.getPlane();
  EXPECT_EQ(plane.status, AreaStatus::kFitted);
  EXPECT_GT(plane.normal.z(), std::cos(0.5f * static_cast<float>(M_PI) / 180.f));
  EXPECT_NEAR(plane.height_at(0.f, 0.f), -kHeight, 0.02f);
  EXPECT_GT(plane.fit_point_count, 10000u);
}

TEST(RansacGroundFilter, WorksForOtherPointTypes) {
  const LabelledScan scan = simulate(road_with_van(), 15);
  pcl::PointCloud<pcl::PointXYZI>::Ptr xyzi(new pcl::PointCloud<pcl::PointXYZI>);
  pcl::PointCloud<pcl::PointWithRange>::Ptr ranged(new pcl::PointCloud<pcl::PointWithRange>);
  pcl::copyPointCloud(*scan.cloud, *xyzi);
  pcl::copyPointCloud(*scan.cloud, *ranged);
  RansacGroundFilter<pcl::PointXYZ> base;
  RansacGroundFilter<pcl::PointXYZI> precompiled;
  RansacGroundFilter<pcl::PointWithRange> from_impl;  // not precompiled: instantiated from the .hpp
  base.setInputCloud(scan.cloud);
  precompiled.setInputCloud(xyzi);
  from_impl.setInputCloud(ranged);
  pcl::Indices a, b, c;
  base.filter(a);
  precompiled.filter(b);
  from_impl.filter(c);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

// ---- the baseline's weakness
// ---------------------------------------------------------------------

TEST(RansacGroundFilter, OnePlaneMissesTheGroundBeyondASlopeChange) {
  sim::Scene scene;
  scene.flat_ground().slope(10.f, 15.f);  // flat, then rising at 10 deg beyond x = 15 m
  const LabelledScan scan = simulate(scene, 16, 1440);
  RansacGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(scan.cloud);
  pcl::Indices kept;
  filter.filter(kept);
  const Rates flat = score(scan, kept, [](const pcl::PointXYZ& p) { return p.x < 15.f; });
  const Rates slope = score(scan, kept, [](const pcl::PointXYZ& p) { return p.x > 17.f; });
  std::printf("RANSAC on a 10 deg slope beyond x = 15 m: recall flat %.3f, slope %.3f\n",
              flat.recall, slope.recall);
  EXPECT_GT(flat.recall, 0.99);   // the plane is the flat road...
  EXPECT_LT(slope.recall, 0.10);  // ...and the slope beyond 17 m is almost all missed
  EXPECT_GT(filter.getPlane().normal.z(), std::cos(2.f * static_cast<float>(M_PI) / 180.f));
}

}  // namespace
