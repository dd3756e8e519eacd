// GpfGroundFilter and segment_ground_gpf(): the pcl::FilterIndices contract (negative x removed
// indices x keep-organized, setIndices, NaN, empty, bad parameters) for GPF and R-GPF, determinism
// over thread counts, and the baselines' known weaknesses on hand-made scenes: GPF's one plane per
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
#include <plane_ground/impl/gpf_ground_filter.hpp>  // also for a point type not precompiled

using plane_ground::AreaStatus;
using plane_ground::GpfGroundFilter;
using plane_ground::GpfParams;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kHeight = 1.73f;

// A hand-made world seen by a 64-beam spinning LiDAR at kHeight: flat ground, optionally rising at
// slope_deg beyond x = slope_start_m, a box obstacle (a parked van) at (box_x, box_y), and a wall.
struct Scene {
  float slope_start_m = std::numeric_limits<float>::infinity();
  float slope_deg = 0.f;
  bool box = true;
  float box_x = 8.f, box_y = -4.f, box_half = 1.5f, box_top = 1.0f;  // box top: z above sensor
  bool wall = false;  // a building face along x at y = wall_y (> 0), from the ground to wall_top
  float wall_y = 2.f, wall_x0 = -30.f, wall_x1 = 30.f, wall_top = 1.5f;
};

struct LabelledScan {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  // organized 64 x azimuths, NaN where no return
  std::vector<std::uint8_t> ground;           // truth per point
};

// Nearest hit of the ray t * d (t > 0): ground (flat or slope), the box or the wall; +inf if none
// within 80 m.
float cast(const Scene& s, const Eigen::Vector3f& d, bool& is_ground) {
  float best = std::numeric_limits<float>::infinity();
  const float slope = std::tan(s.slope_deg * static_cast<float>(M_PI) / 180.f);
  if (d.z() < 0.f) {  // flat part
    const float t = -kHeight / d.z();
    if (t * d.x() < s.slope_start_m) best = t, is_ground = true;
  }
  if (std::isfinite(s.slope_start_m)) {  // sloped part
    const float denom = d.z() - slope * d.x();
    if (std::fabs(denom) > 1e-6f) {
      const float t = (-kHeight - slope * s.slope_start_m) / denom;
      if (t > 0.f && t * d.x() >= s.slope_start_m && t < best) best = t, is_ground = true;
    }
  }
  if (s.box) {  // axis-aligned box from the ground to box_top: slab test
    const Eigen::Vector3f lo(s.box_x - s.box_half, s.box_y - s.box_half, -kHeight);
    const Eigen::Vector3f hi(s.box_x + s.box_half, s.box_y + s.box_half, s.box_top);
    float t0 = 0.f, t1 = best;
    for (int k = 0; k < 3; ++k) {
      const float inv = 1.f / d[k];
      float a = (lo[k]) * inv, b = (hi[k]) * inv;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 <= t1 && t0 > 0.f && t0 < best) best = t0, is_ground = false;
  }
  if (s.wall && d.y() > 0.f) {  // the wall's face towards the sensor (flat ground under it)
    const float t = s.wall_y / d.y();
    const float x = t * d.x(), z = t * d.z();
    if (x >= s.wall_x0 && x <= s.wall_x1 && z >= -kHeight && z <= s.wall_top && t < best)
      best = t, is_ground = false;
  }
  return best < 80.f ? best : std::numeric_limits<float>::infinity();
}

LabelledScan simulate(const Scene& scene, std::uint32_t seed, int azimuths = 720) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, 0.02f);
  LabelledScan scan;
  scan.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(azimuths, 64);
  scan.ground.assign(scan.cloud->size(), 0);
  for (int beam = 0; beam < 64; ++beam) {
    const float elevation = (2.f - 26.8f * static_cast<float>(beam) / 63.f) * M_PI / 180.f;
    for (int a = 0; a < azimuths; ++a) {
      const float azimuth = 2.f * M_PI * static_cast<float>(a) / static_cast<float>(azimuths);
      const Eigen::Vector3f d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      bool is_ground = false;
      const float t = cast(scene, d, is_ground);
      const float n = noise(rng);  // drawn for every ray, so the noise does not depend on the scene
      pcl::PointXYZ& p = (*scan.cloud)(a, beam);
      if (!std::isfinite(t)) {
        p.x = p.y = p.z = kNaN;
        continue;
      }
      const Eigen::Vector3f q = (t + n) * d;
      p.x = q.x(), p.y = q.y(), p.z = q.z();
      scan.ground[static_cast<std::size_t>(beam) * azimuths + a] = is_ground;
    }
  }
  return scan;
}

std::set<pcl::index_t> as_set(const pcl::Indices& v) {
  return {v.begin(), v.end()};
}

struct Rates {
  double precision, recall;
};
// Precision and recall of `kept` (ground predictions) against truth, over points where `select`
// holds.
template <typename Select>
Rates score(const LabelledScan& scan, const pcl::Indices& kept, Select select) {
  std::vector<std::uint8_t> predicted(scan.ground.size(), 0);
  for (pcl::index_t i : kept) predicted[i] = 1;
  double tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (!select((*scan.cloud)[i])) continue;
    tp += predicted[i] && scan.ground[i];
    fp += predicted[i] && !scan.ground[i];
    fn += !predicted[i] && scan.ground[i];
  }
  return {tp + fp > 0 ? tp / (tp + fp) : 1.0, tp + fn > 0 ? tp / (tp + fn) : 1.0};
}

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
  const LabelledScan scan = simulate(Scene{}, 7);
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
  const LabelledScan scan = simulate(Scene{}, 8);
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
  const LabelledScan scan = simulate(Scene{}, 9);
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
  const LabelledScan scan = simulate(Scene{}, 9);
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
  LabelledScan scan = simulate(Scene{}, 10);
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
  const LabelledScan scan = simulate(Scene{}, 12);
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
  const LabelledScan scan = simulate(Scene{}, 13);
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
  const LabelledScan scan = simulate(Scene{}, 15);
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
  const LabelledScan scan = simulate(Scene{}, 20);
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

Scene slope_scene() {
  Scene scene;
  scene.slope_start_m = 15.f;
  scene.slope_deg = 10.f;
  scene.box = false;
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
  Scene scene;
  scene.box = false;
  scene.wall = true;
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
