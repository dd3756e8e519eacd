// GpfGroundFilter and segment_ground_gpf(): the pcl::FilterIndices contract (negative x removed
// indices x keep-organized, setIndices, NaN, empty, bad parameters) for GPF and R-GPF, determinism
// over thread counts, and the baselines' known weaknesses on simulated scenes: GPF's one plane per
// segment misses a slope that R-GPF follows; a wall beside the sensor.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/sim/simulator.h>

#include <plane_ground/impl/gpf_ground_filter.hpp>  // also for a point type not precompiled
#include "baseline_scenes.h"

using plane_ground::AreaStatus;
using plane_ground::GpfGroundFilter;
using plane_ground::GpfParams;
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

GpfParams rgpf_params() {
  GpfParams params;
  params.regionwise = true;
  return params;
}

double f1(const Rates& r) {
  return r.precision + r.recall > 0 ? 2 * r.precision * r.recall / (r.precision + r.recall) : 0.0;
}

// ---- the filter contract, for GPF (false) and R-GPF (true) --------------------------------------

class GpfContract : public ::testing::TestWithParam<std::tuple<bool, bool, bool, bool>> {};

TEST_P(GpfContract, NegativeRemovedOrganizedMatrix) {
  const auto [regionwise, negative, extract_removed, keep_organized] = GetParam();
  const LabelledScan scan = simulate(road_with_van(), 7);
  GpfParams params;
  params.regionwise = regionwise;
  GpfGroundFilter<pcl::PointXYZ> filter(params, extract_removed);
  filter.setInputCloud(scan.cloud);
  filter.setNegative(negative);
  filter.setKeepOrganized(keep_organized);

  pcl::Indices kept;
  filter.filter(kept);
  const std::vector<std::uint8_t>& labels = filter.getResult().ground;
  ASSERT_EQ(labels.size(), scan.cloud->size());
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

  if (!negative) {  // flat road and a van: both methods get it right
    const Rates r = score(scan, kept, [](const pcl::PointXYZ& p) { return std::isfinite(p.x); });
    EXPECT_GT(r.recall, 0.99);
    EXPECT_GT(r.precision, 0.97);
  }
}

INSTANTIATE_TEST_SUITE_P(Matrix, GpfContract,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(), ::testing::Bool(),
                                            ::testing::Bool()));

class GpfBoth : public ::testing::TestWithParam<bool> {
 protected:
  GpfParams params() const {
    GpfParams p;
    p.regionwise = GetParam();
    return p;
  }
};

TEST_P(GpfBoth, NegativeIsTheComplement) {
  const LabelledScan scan = simulate(road_with_van(), 8);
  GpfGroundFilter<pcl::PointXYZ> filter(params());
  filter.setInputCloud(scan.cloud);
  pcl::Indices ground, rest;
  filter.filter(ground);
  filter.setNegative(true);
  filter.filter(rest);
  EXPECT_EQ(ground.size() + rest.size(), scan.cloud->size());
  const auto g = as_set(ground);
  for (pcl::index_t i : rest) EXPECT_EQ(g.count(i), 0u);
}

TEST_P(GpfBoth, HonoursSetIndices) {
  const LabelledScan scan = simulate(road_with_van(), 9);
  auto subset = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < scan.cloud->size(); i += 3) subset->push_back(static_cast<int>(i));
  GpfGroundFilter<pcl::PointXYZ> full(params()), part(params());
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
  const auto full_set = as_set(full_ground), part_set = as_set(part_ground);
  std::size_t agree = 0;
  for (pcl::index_t i : *subset) agree += full_set.count(i) == part_set.count(i);
  EXPECT_GT(static_cast<double>(agree) / static_cast<double>(subset->size()), 0.99);
}

TEST_P(GpfBoth, DuplicateIndicesAreSegmentedAsOftenAsTheyAppear) {
  const LabelledScan scan = simulate(road_with_van(), 9);
  auto twice = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < scan.cloud->size(); ++i)
    twice->insert(twice->end(), 2, static_cast<pcl::index_t>(i));
  GpfGroundFilter<pcl::PointXYZ> filter(params());
  filter.setInputCloud(scan.cloud);
  filter.setIndices(twice);
  pcl::Indices kept;
  filter.filter(kept);
  ASSERT_EQ(kept.size() % 2, 0u);
  for (std::size_t k = 0; k < kept.size(); k += 2) EXPECT_EQ(kept[k], kept[k + 1]);
}

TEST_P(GpfBoth, NonFinitePointsAreNeverGround) {
  LabelledScan scan = simulate(road_with_van(), 10);
  const std::vector<std::size_t> poisoned = {60 * 720 + 3, 61 * 720 + 400, 62 * 720 + 10};
  (*scan.cloud)[poisoned[0]].y = kNaN;
  (*scan.cloud)[poisoned[1]].z = kNaN;
  (*scan.cloud)[poisoned[2]].x = -std::numeric_limits<float>::infinity();
  GpfGroundFilter<pcl::PointXYZ> filter(params());
  filter.setInputCloud(scan.cloud);
  pcl::Indices ground;
  filter.filter(ground);
  const auto g = as_set(ground);
  std::size_t non_finite = 0;
  for (std::size_t i = 0; i < scan.cloud->size(); ++i) {
    const auto& p = (*scan.cloud)[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) continue;
    ++non_finite;
    EXPECT_EQ(g.count(static_cast<pcl::index_t>(i)), 0u) << i;
  }
  EXPECT_EQ(filter.getResult().non_finite_count, non_finite);
  EXPECT_GT(non_finite, 1000u);
}

TEST_P(GpfBoth, EmptyCloudGivesEmptyOutput) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  GpfGroundFilter<pcl::PointXYZ> filter(params(), true);
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  pcl::PointCloud<pcl::PointXYZ> out;
  filter.filter(out);
  EXPECT_TRUE(out.empty());
}

TEST_P(GpfBoth, OutOfRangeIndicesReportAnErrorAndClearTheOutput) {
  const LabelledScan scan = simulate(road_with_van(), 12);
  auto bad = std::make_shared<pcl::Indices>(pcl::Indices{0, 1, -5});
  GpfGroundFilter<pcl::PointXYZ> filter(params(), true);
  filter.setInputCloud(scan.cloud);
  filter.setIndices(bad);
  pcl::Indices kept = {42};
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  EXPECT_TRUE(filter.getPlanes().empty());
}

TEST_P(GpfBoth, SameOutputForAnyThreadCountAndRepeatedCalls) {
  const LabelledScan scan = simulate(road_with_van(), 13);
  GpfParams p = params();
  GpfGroundFilter<pcl::PointXYZ> one(p);
  p.num_threads = 2;
  GpfGroundFilter<pcl::PointXYZ> two(p);
  p.num_threads = 0;
  GpfGroundFilter<pcl::PointXYZ> all(p);
  pcl::Indices a, b, c, again;
  for (auto* f : {&one, &two, &all}) f->setInputCloud(scan.cloud);
  one.filter(a);
  two.filter(b);
  all.filter(c);
  one.filter(again);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(a, again);
  ASSERT_EQ(one.getPlanes().size(), two.getPlanes().size());
  for (std::size_t k = 0; k < one.getPlanes().size(); ++k) {
    EXPECT_EQ(one.getPlanes()[k].normal, two.getPlanes()[k].normal);
    EXPECT_EQ(one.getPlanes()[k].d, two.getPlanes()[k].d);
  }
}

TEST_P(GpfBoth, WorksForOtherPointTypes) {
  const LabelledScan scan = simulate(road_with_van(), 15);
  pcl::PointCloud<pcl::PointXYZI>::Ptr xyzi(new pcl::PointCloud<pcl::PointXYZI>);
  pcl::PointCloud<pcl::PointWithRange>::Ptr ranged(new pcl::PointCloud<pcl::PointWithRange>);
  pcl::copyPointCloud(*scan.cloud, *xyzi);
  pcl::copyPointCloud(*scan.cloud, *ranged);
  GpfGroundFilter<pcl::PointXYZ> base(params());
  GpfGroundFilter<pcl::PointXYZI> precompiled(params());
  GpfGroundFilter<pcl::PointWithRange> from_impl(params());  // instantiated from the .hpp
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

INSTANTIATE_TEST_SUITE_P(GpfAndRgpf, GpfBoth, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "RGpf" : "Gpf"; });

TEST(GpfGroundFilter, InvalidParamsThrowNamingTheField) {
  auto expect_field = [](auto mutate, const std::string& field) {
    GpfParams params;
    mutate(params);
    try {
      GpfGroundFilter<pcl::PointXYZ> filter(params);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("GpfParams." + field), std::string::npos) << e.what();
    }
  };
  expect_field([](GpfParams& p) { p.sensor_height_m = 0.f; }, "sensor_height_m");
  expect_field([](GpfParams& p) { p.lowest_point_count = 0; }, "lowest_point_count");
  expect_field([](GpfParams& p) { p.seed_height_margin_m = -0.1f; }, "seed_height_margin_m");
  expect_field([](GpfParams& p) { p.distance_threshold_m = kNaN; }, "distance_threshold_m");
  expect_field([](GpfParams& p) { p.iterations = 0; }, "iterations");
  expect_field([](GpfParams& p) { p.segments_along_x = 0; }, "segments_along_x");
  expect_field([](GpfParams& p) { p.layout.zones.clear(); }, "layout.zones");
  expect_field([](GpfParams& p) { p.num_threads = -1; }, "num_threads");

  GpfGroundFilter<pcl::PointXYZ> filter;
  EXPECT_THROW(filter.setSensorHeight(-1.f), std::invalid_argument);
  EXPECT_THROW(filter.setDistanceThreshold(0.f), std::invalid_argument);
  EXPECT_THROW(filter.setNumberOfThreads(-1), std::invalid_argument);
  EXPECT_FLOAT_EQ(filter.getDistanceThreshold(), 0.3f);
  GpfParams bad;
  bad.iterations = 0;
  EXPECT_THROW(plane_ground::segment_ground_gpf(plane_ground::PointView{}, bad),
               std::invalid_argument);
}

// ---- the core
// -------------------------------------------------------------------------------------

TEST(SegmentGroundGpf, OnePlanePerSegmentOrArea) {
  const LabelledScan scan = simulate(road_with_van(), 20);
  const auto view =
      plane_ground::PointView(&(*scan.cloud)[0].x, scan.cloud->size(), sizeof(pcl::PointXYZ));
  GpfParams params;
  params.segments_along_x = 3;
  const auto gpf = plane_ground::segment_ground_gpf(view, params);
  ASSERT_EQ(gpf.planes.size(), 3u);
  for (const auto& plane : gpf.planes) {
    EXPECT_EQ(plane.status, AreaStatus::kFitted);
    EXPECT_NEAR(plane.height_at(0.f, 0.f), -kHeight, 0.05f);
  }
  // Segments are ordered by x: the first one holds the rearmost points.
  EXPECT_LT(gpf.planes[0].centroid.x(), gpf.planes[1].centroid.x());
  EXPECT_LT(gpf.planes[1].centroid.x(), gpf.planes[2].centroid.x());

  const auto rgpf = plane_ground::segment_ground_gpf(view, rgpf_params());
  const plane_ground::AreaGrid grid(GpfParams{}.layout);
  EXPECT_EQ(rgpf.planes.size(), grid.area_count());
}

TEST(SegmentGroundGpf, ReflectionsNeitherSeedNorBecomeGround) {
  // A flat road and, under it, a dense sheet of multipath returns 2 m deeper: taken as the lowest
  // points they would pull the seeds (and the plane) down under the road.
  std::vector<float> xyz;
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  std::normal_distribution<float> noise(0.f, 0.02f);
  for (int i = 0; i < 4000; ++i) xyz.insert(xyz.end(), {u(rng), u(rng), -kHeight + noise(rng)});
  for (int i = 0; i < 1000; ++i)
    xyz.insert(xyz.end(), {u(rng), u(rng), -kHeight - 2.f + noise(rng)});
  const auto view = plane_ground::PointView::packed(xyz.data(), xyz.size() / 3);
  const auto result = plane_ground::segment_ground_gpf(view, GpfParams{});
  ASSERT_EQ(result.planes.size(), 1u);
  EXPECT_NEAR(result.planes[0].height_at(0.f, 0.f), -kHeight, 0.01f);
  for (int i = 0; i < 4000; ++i) EXPECT_EQ(result.ground[i], 1) << i;
  for (int i = 4000; i < 5000; ++i) EXPECT_EQ(result.ground[i], 0) << i;
}

TEST(SegmentGroundGpf, AreasWithTooFewPointsAreNonGround) {
  // R-GPF: a lone pair of ground points in an otherwise empty area gets no plane.
  std::vector<float> xyz = {30.f, 0.5f, -kHeight, 30.5f, 0.6f, -kHeight};
  const auto view = plane_ground::PointView::packed(xyz.data(), 2);
  const auto result = plane_ground::segment_ground_gpf(view, rgpf_params());
  EXPECT_EQ(result.ground, (std::vector<std::uint8_t>{0, 0}));
  for (const auto& plane : result.planes) EXPECT_EQ(plane.status, AreaStatus::kEmpty);
  const plane_ground::AreaGrid grid(GpfParams{}.layout);
  EXPECT_EQ(result.planes[grid.area_of(30.f, 0.5f)].area_point_count, 2u);
}

// ---- the baselines' weaknesses
// --------------------------------------------------------------------

sim::Scene slope_scene() {
  sim::Scene scene;
  scene.flat_ground().slope(10.f, 15.f);  // flat, then rising at 10 deg beyond x = 15 m
  return scene;
}

TEST(GpfWeakness, RegionwiseFollowsASlopeThatOnePlaneMisses) {
  const LabelledScan scan = simulate(slope_scene(), 16, 1440);
  GpfGroundFilter<pcl::PointXYZ> gpf, rgpf(rgpf_params());
  gpf.setInputCloud(scan.cloud);
  rgpf.setInputCloud(scan.cloud);
  pcl::Indices gpf_ground, rgpf_ground;
  gpf.filter(gpf_ground);
  rgpf.filter(rgpf_ground);
  auto everywhere = [](const pcl::PointXYZ& p) { return std::isfinite(p.x); };
  auto on_slope = [](const pcl::PointXYZ& p) { return p.x > 17.f; };
  const Rates gpf_all = score(scan, gpf_ground, everywhere);
  const Rates rgpf_all = score(scan, rgpf_ground, everywhere);
  const Rates gpf_slope = score(scan, gpf_ground, on_slope);
  const Rates rgpf_slope = score(scan, rgpf_ground, on_slope);
  std::printf("slope scene: GPF F1 %.3f (slope recall %.3f), R-GPF F1 %.3f (slope recall %.3f)\n",
              f1(gpf_all), gpf_slope.recall, f1(rgpf_all), rgpf_slope.recall);
  EXPECT_LT(gpf_slope.recall, 0.10);   // one plane through the flat road
  EXPECT_GT(rgpf_slope.recall, 0.90);  // a plane per area follows the slope
  // The slope is a small share of the scan's points (the density falls with range), so the gap in
  // F1 over the whole scan is smaller than on the slope, but clear.
  EXPECT_GT(f1(rgpf_all), f1(gpf_all) + 0.03);
}

TEST(GpfWeakness, WallBesideTheSensor) {
  // A building face along x, 2 m to the left of the sensor (the wall's centre line is half its
  // 0.3 m thickness further), from x = -30 to 30 m, its top 1.5 m above the sensor.
  sim::Scene scene;
  scene.flat_ground().wall(-30.f, 2.15f, 30.f, 2.15f, kHeight + 1.5f, 0.3f);
  const LabelledScan scan = simulate(scene, 17, 1440);
  GpfGroundFilter<pcl::PointXYZ> gpf, rgpf(rgpf_params());
  gpf.setInputCloud(scan.cloud);
  rgpf.setInputCloud(scan.cloud);
  pcl::Indices gpf_ground, rgpf_ground;
  gpf.filter(gpf_ground);
  rgpf.filter(rgpf_ground);
  auto wall_points = [&](const pcl::Indices& ground, float below_z) {
    std::size_t n = 0;
    for (pcl::index_t i : ground) n += !scan.ground[i] && (*scan.cloud)[i].z < below_z;
    return n;
  };
  std::size_t wall_total = 0;
  for (std::size_t i = 0; i < scan.ground.size(); ++i)
    wall_total += std::isfinite((*scan.cloud)[i].x) && !scan.ground[i];
  const float inf = std::numeric_limits<float>::infinity();
  const std::size_t gpf_wall = wall_points(gpf_ground, inf);
  const std::size_t gpf_base = wall_points(gpf_ground, -kHeight + 0.35f);
  const std::size_t rgpf_wall = wall_points(rgpf_ground, inf);
  std::printf(
      "wall scene: %zu wall points; called ground: GPF %zu (%zu in the 0.35 m base strip), "
      "R-GPF %zu\n",
      wall_total, gpf_wall, gpf_base, rgpf_wall);
  // GPF (one plane for the scan) keeps the wall's base strip, within the distance threshold of the
  // road, and nothing above it.
  EXPECT_GT(gpf_base, 100u);
  EXPECT_EQ(gpf_wall, gpf_base);
  EXPECT_LT(static_cast<double>(gpf_wall), 0.1 * static_cast<double>(wall_total));
  // R-GPF fails outright: an area behind the wall line holds wall points only, its seeds are the
  // wall's lowest strip, and the plane through them is the wall itself (GPF has no normal check),
  // so most of the wall is called ground.
  EXPECT_GT(static_cast<double>(rgpf_wall), 0.5 * static_cast<double>(wall_total));
  std::size_t vertical_planes = 0;
  for (const auto& plane : rgpf.getPlanes())
    vertical_planes += plane.status == AreaStatus::kFitted && plane.normal.z() < 0.5f;
  EXPECT_GT(vertical_planes, 0u);
}

}  // namespace
