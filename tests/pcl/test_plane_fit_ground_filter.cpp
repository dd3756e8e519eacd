// PlaneFitGroundFilter's PCL contract (pcl::FilterIndices), mirroring PCL's test_functor_filter:
// the negative x extract_removed_indices x keep_organized matrix, setIndices subsets, bad indices,
// in-place filtering, non-finite points, every precompiled point type and a custom one. Labels are
// checked against the core (segment_ground on the same points): the filter must be a faithful
// adapter.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <plane_ground/io/scans.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/impl/plane_fit_ground_filter.hpp>  // for the custom point type below

#include "test_helpers.h"

// A point type the library does not precompile: x, y, z plus one float, as a user might define it.
struct EIGEN_ALIGN16 CustomPoint {
  PCL_ADD_POINT4D;
  float reflectivity;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(CustomPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, reflectivity,
                                                                          reflectivity))

namespace plane_ground {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr std::uint64_t kSeed = 20240611;

template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr to_pcl(const test::TinyCloud& tiny) {
  auto cloud = std::make_shared<pcl::PointCloud<PointT>>();
  cloud->resize(tiny.size());
  for (std::size_t i = 0; i < tiny.size(); ++i) {
    (*cloud)[i].x = tiny.xyz[3 * i];
    (*cloud)[i].y = tiny.xyz[3 * i + 1];
    (*cloud)[i].z = tiny.xyz[3 * i + 2];
  }
  return cloud;
}

// The core's labels for the whole tiny cloud (or the given entries), default parameters.
std::vector<std::uint8_t> core_labels(const test::TinyCloud& tiny,
                                      const pcl::Indices* indices = nullptr,
                                      const PlaneFitParams& params = {}) {
  IndexSpan span;
  if (indices) span = {indices->data(), indices->size()};
  return segment_ground(PointView::packed(tiny.xyz.data(), tiny.size()), span, params).ground;
}

// The entries of `entries` whose label is (ground != negative), in order.
pcl::Indices select(const pcl::Indices& entries, const std::vector<std::uint8_t>& ground,
                    bool want_ground) {
  pcl::Indices out;
  for (std::size_t e = 0; e < entries.size(); ++e)
    if ((ground[e] != 0) == want_ground) out.push_back(entries[e]);
  return out;
}

pcl::Indices iota_indices(std::size_t n) {
  pcl::Indices all(n);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

bool is_nan_xyz(const pcl::PointXYZ& p) {
  return std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z);
}

TEST(PlaneFitGroundFilter, SyntheticSceneIsSegmentedSensibly) {
  // Guards the rest of this file: the contract tests are only meaningful if both labels occur.
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const auto ground = core_labels(tiny);
  std::size_t tp = 0, fp = 0, truth_ground = 0;
  for (std::size_t i = 0; i < tiny.size(); ++i) {
    truth_ground += tiny.truth[i];
    tp += ground[i] && tiny.truth[i];
    fp += ground[i] && !tiny.truth[i];
  }
  EXPECT_GT(static_cast<double>(tp) / truth_ground, 0.95);
  EXPECT_LT(static_cast<double>(fp) / (tiny.size() - truth_ground), 0.3);
}

// ---- the negative x extract_removed_indices x keep_organized matrix (PCL's test_functor_filter)
// ----

struct MatrixCase {
  bool negative, extract_removed, keep_organized;
};

class FilterMatrix : public ::testing::TestWithParam<MatrixCase> {};

TEST_P(FilterMatrix, IndicesAndCloudAgreeWithTheCore) {
  const MatrixCase c = GetParam();
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  const pcl::Indices all = iota_indices(input->size());
  const auto ground = core_labels(tiny);
  const pcl::Indices expected_kept = select(all, ground, !c.negative);
  const pcl::Indices expected_removed = select(all, ground, c.negative);
  ASSERT_FALSE(expected_kept.empty());
  ASSERT_FALSE(expected_removed.empty());

  PlaneFitGroundFilter<pcl::PointXYZ> filter(c.extract_removed);
  filter.setInputCloud(input);
  filter.setNegative(c.negative);
  filter.setKeepOrganized(c.keep_organized);

  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, expected_kept);
  if (c.extract_removed) {
    const pcl::Indices& removed = *filter.getRemovedIndices();
    EXPECT_EQ(removed, expected_removed);
    // kept + removed partition the input exactly.
    std::vector<int> count(input->size(), 0);
    for (const auto i : kept) ++count[i];
    for (const auto i : removed) ++count[i];
    EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int n) { return n == 1; }));
  } else {
    EXPECT_TRUE(filter.getRemovedIndices()->empty());
  }

  Cloud output;
  filter.filter(output);
  if (c.keep_organized) {
    // Same size and shape; kept points untouched, removed points NaN (PCL's user_filter_value_).
    ASSERT_EQ(output.size(), input->size());
    EXPECT_EQ(output.width, input->width);
    EXPECT_EQ(output.height, input->height);
    EXPECT_FALSE(output.is_dense);
    std::vector<bool> is_kept(input->size(), false);
    for (const auto i : expected_kept) is_kept[i] = true;
    for (std::size_t i = 0; i < input->size(); ++i) {
      if (is_kept[i]) {
        EXPECT_EQ(output[i].x, (*input)[i].x);
        EXPECT_EQ(output[i].z, (*input)[i].z);
      } else {
        EXPECT_TRUE(is_nan_xyz(output[i])) << "point " << i;
      }
    }
  } else {
    ASSERT_EQ(output.size(), expected_kept.size());
    for (std::size_t k = 0; k < expected_kept.size(); ++k) {
      EXPECT_EQ(output[k].x, (*input)[expected_kept[k]].x);
      EXPECT_EQ(output[k].y, (*input)[expected_kept[k]].y);
      EXPECT_EQ(output[k].z, (*input)[expected_kept[k]].z);
    }
  }
  // The per-entry labels the filter exposes are the core's.
  EXPECT_EQ(filter.getResult().ground, ground);
}

INSTANTIATE_TEST_SUITE_P(
    NegativeRemovedOrganized, FilterMatrix,
    ::testing::Values(MatrixCase{false, false, false}, MatrixCase{false, false, true},
                      MatrixCase{false, true, false}, MatrixCase{false, true, true},
                      MatrixCase{true, false, false}, MatrixCase{true, false, true},
                      MatrixCase{true, true, false}, MatrixCase{true, true, true}),
    [](const auto& info) {
      const MatrixCase& c = info.param;
      return std::string(c.negative ? "Negative" : "Positive") +
             (c.extract_removed ? "Removed" : "NoRemoved") +
             (c.keep_organized ? "Organized" : "Dense");
    });

TEST(PlaneFitGroundFilter, SetIndicesProcessesOnlyThoseIndices) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  auto subset = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < input->size(); i += 3) subset->push_back(static_cast<int>(i));
  const auto ground = core_labels(tiny, subset.get());

  PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(input);
  filter.setIndices(subset);
  pcl::Indices kept;
  filter.filter(kept);
  const pcl::Indices& removed = *filter.getRemovedIndices();
  EXPECT_EQ(kept, select(*subset, ground, true));
  EXPECT_EQ(removed, select(*subset, ground, false));
  EXPECT_EQ(kept.size() + removed.size(), subset->size());
  const std::set<int> allowed(subset->begin(), subset->end());
  for (const auto i : kept) EXPECT_TRUE(allowed.count(i)) << i;
  for (const auto i : removed) EXPECT_TRUE(allowed.count(i)) << i;
  EXPECT_EQ(filter.getResult().ground.size(), subset->size());

  // Only the subset's points shape the planes: points outside it are not in any area count.
  std::uint32_t counted = 0;
  for (const Plane& plane : filter.getPlanes()) counted += plane.area_point_count;
  EXPECT_EQ(counted, subset->size());

  // The negative keeps the subset's complement within the subset, never the other points.
  filter.setNegative(true);
  pcl::Indices obstacles;
  filter.filter(obstacles);
  EXPECT_EQ(obstacles, select(*subset, ground, false));
}

TEST(PlaneFitGroundFilter, DuplicateIndicesAreSegmentedAsOftenAsTheyAppear) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  auto indices = std::make_shared<pcl::Indices>(iota_indices(input->size()));
  // Every tenth point twice more, at the end.
  for (std::size_t i = 0; i < input->size(); i += 10) {
    indices->push_back(static_cast<int>(i));
    indices->push_back(static_cast<int>(i));
  }
  const auto ground = core_labels(tiny, indices.get());
  PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(input);
  filter.setIndices(indices);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, select(*indices, ground, true));
  EXPECT_EQ(kept.size() + filter.getRemovedIndices()->size(), indices->size());
  // A duplicated point gets the same label every time it appears.
  const std::size_t n = input->size();
  for (std::size_t k = 0; n + 2 * k + 1 < indices->size(); ++k) {
    const auto point = static_cast<std::size_t>((*indices)[n + 2 * k]);
    EXPECT_EQ(ground[n + 2 * k], ground[point]);
    EXPECT_EQ(ground[n + 2 * k + 1], ground[point]);
  }
}

TEST(PlaneFitGroundFilter, OutOfRangeIndexReportsAnErrorAndGivesEmptyOutput) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  for (const int bad : {static_cast<int>(input->size()), -1, 1 << 30}) {
    auto indices = std::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2, bad, 3});
    PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
    filter.setInputCloud(input);
    // A successful call first, so stale output would show.
    pcl::Indices kept;
    filter.filter(kept);
    ASSERT_FALSE(kept.empty());
    ASSERT_FALSE(filter.getPlanes().empty());

    filter.setIndices(indices);
    ::testing::internal::CaptureStderr();
    filter.filter(kept);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("[plane_ground::PlaneFitGroundFilter::applyFilter]"), std::string::npos)
        << err;
    EXPECT_NE(err.find(std::to_string(bad)), std::string::npos) << err;
    EXPECT_TRUE(kept.empty());
    EXPECT_TRUE(filter.getRemovedIndices()->empty());
    EXPECT_TRUE(filter.getPlanes().empty());

    Cloud output;
    ::testing::internal::CaptureStderr();
    filter.filter(output);
    ::testing::internal::GetCapturedStderr();
    EXPECT_TRUE(output.empty());

    // Keep-organized: the failed call's cloud keeps its shape with every point blanked, never
    // the input handed back as if all of it were ground.
    filter.setKeepOrganized(true);
    Cloud organized;
    ::testing::internal::CaptureStderr();
    filter.filter(organized);
    ::testing::internal::GetCapturedStderr();
    ASSERT_EQ(organized.size(), input->size());
    for (const auto& p : organized) EXPECT_TRUE(is_nan_xyz(p));
  }
}

TEST(PlaneFitGroundFilter, InPlaceFilteringMatchesOutOfPlace) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  for (const bool organized : {false, true}) {
    const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
    PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
    filter.setKeepOrganized(organized);
    filter.setInputCloud(input);
    Cloud expected;
    filter.filter(expected);
    filter.filter(*input);  // the output is the input cloud itself
    ASSERT_EQ(input->size(), expected.size()) << "organized " << organized;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const auto &a = (*input)[i], &b = expected[i];
      EXPECT_TRUE((a.x == b.x && a.y == b.y && a.z == b.z) || (is_nan_xyz(a) && is_nan_xyz(b)))
          << "point " << i;
    }
  }
}

TEST(PlaneFitGroundFilter, NonFinitePointsAreNeverGround) {
  test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Corrupt every 50th point (they were mostly ground) in each coordinate in turn.
  std::vector<int> corrupted;
  for (std::size_t i = 0; i < tiny.size(); i += 50) {
    const int k = static_cast<int>((i / 50) % 6);
    tiny.xyz[3 * i + k % 3] = k < 3 ? nan : (k == 4 ? -inf : inf);
    corrupted.push_back(static_cast<int>(i));
  }
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  input->is_dense = false;
  PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(input);
  pcl::Indices kept;
  filter.filter(kept);
  const std::set<int> ground(kept.begin(), kept.end());
  for (const int i : corrupted) EXPECT_FALSE(ground.count(i)) << "non-finite point " << i;
  const std::set<int> removed(filter.getRemovedIndices()->begin(),
                              filter.getRemovedIndices()->end());
  for (const int i : corrupted) EXPECT_TRUE(removed.count(i)) << "non-finite point " << i;
  EXPECT_EQ(filter.getResult().non_finite_count, corrupted.size());
  // The rest of the scene is still segmented: the finite ground is found.
  EXPECT_GT(kept.size(), tiny.size() / 2);
  // With setNegative the non-finite points are kept as non-ground.
  filter.setNegative(true);
  pcl::Indices obstacles;
  filter.filter(obstacles);
  const std::set<int> non_ground(obstacles.begin(), obstacles.end());
  for (const int i : corrupted) EXPECT_TRUE(non_ground.count(i));
}

TEST(PlaneFitGroundFilter, EmptyCloudGivesEmptyOutput) {
  PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
  filter.setInputCloud(std::make_shared<Cloud>());
  pcl::Indices kept{1, 2, 3};
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  Cloud output;
  output.resize(5);
  filter.filter(output);
  EXPECT_TRUE(output.empty());
  // An empty index list on a non-empty cloud too.
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(test::ground_with_boxes(kSeed));
  filter.setInputCloud(input);
  filter.setIndices(std::make_shared<pcl::Indices>());
  filter.filter(kept);
  EXPECT_TRUE(kept.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
}

TEST(PlaneFitGroundFilter, PlanesCoverTheGridWithSensibleStatuses) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  PlaneFitGroundFilter<pcl::PointXYZ> filter;
  EXPECT_TRUE(filter.getPlanes().empty());  // before the first call
  filter.setInputCloud(to_pcl<pcl::PointXYZ>(tiny));
  pcl::Indices kept;
  filter.filter(kept);
  const auto& planes = filter.getPlanes();
  ASSERT_EQ(planes.size(), filter.getAreaGrid().area_count());
  ASSERT_EQ(planes.size(), AreaGrid(AreaLayout{}).area_count());
  std::uint32_t counted = 0, fitted = 0, level = 0, enough = 0;
  for (std::size_t a = 0; a < planes.size(); ++a) {
    const Plane& p = planes[a];
    counted += p.area_point_count;
    enough += p.area_point_count >= filter.getParams().min_fit_points;
    EXPECT_EQ(p.status == AreaStatus::kEmpty, p.area_point_count == 0) << "area " << a;
    EXPECT_TRUE(p.normal.allFinite());
    EXPECT_NEAR(p.normal.norm(), 1.f, 1e-4f);
    EXPECT_GE(p.normal.z(), 0.f);
    if (p.status == AreaStatus::kFitted) {
      ++fitted;
      // Fewer than min_fit_points: a height under the neighbour's normal, no spread of its own.
      EXPECT_GE(p.fit_point_count, filter.getParams().min_height_fit_points);
      if (p.fit_point_count < filter.getParams().min_fit_points) {
        EXPECT_EQ(p.eigenvalues, Eigen::Vector3f::Zero()) << "area " << a;
      }
      EXPECT_LE(p.fit_point_count, p.area_point_count);
      // Accepted planes pass the normal screening.
      EXPECT_LE(normal_angle(p, filter.getResult().reference_normal),
                filter.getParams().max_normal_angle_deg * static_cast<float>(M_PI) / 180.f);
      // The ground is flat at -1.73: accepted planes say so where their points are. A few areas
      // that a box dominates (~100 box points against a few ground points) may tilt.
      level += std::fabs(p.height_at(p.centroid.x(), p.centroid.y()) + 1.73f) < 0.05f &&
               normal_angle(p, Eigen::Vector3f::UnitZ()) < 0.1f;
    }
  }
  EXPECT_GT(level, 0.95 * fitted);
  // Every point lies in the 3.7-37.2 m annulus, inside the grid.
  EXPECT_EQ(counted, tiny.size());
  // The simulated scan has ~2 azimuth steps per sector beyond 22 m, so the areas there hold fewer
  // than min_fit_points points: they borrow, or take their height from the few (fitted too); the
  // areas nearer (a quarter of the grid) are fitted, and so is nearly every area that holds enough
  // points.
  EXPECT_GT(fitted, planes.size() / 4);
  EXPECT_GE(fitted, 0.95 * enough);
  EXPECT_LT(normal_angle(Plane{filter.getResult().reference_normal}, Eigen::Vector3f::UnitZ()),
            0.05f);
}

TEST(PlaneFitGroundFilter, DefaultFilterOnKittiScanFindsMostlyGround) {
  const std::filesystem::path path =
      test::data_dir() / "semantickitti" / "00" / "velodyne" / "000000.bin";
  if (test::data_dir().empty() || !std::filesystem::exists(path))
    GTEST_SKIP() << "KITTI scan not found at '" << path.string()
                 << "' (set PLANE_GROUND_DATA_DIR to the shared/data folder to run this test)";
  const io::KittiScan scan = io::read_kitti_bin(path.string());
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  cloud->resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    (*cloud)[i].x = scan.xyzi[4 * i];
    (*cloud)[i].y = scan.xyzi[4 * i + 1];
    (*cloud)[i].z = scan.xyzi[4 * i + 2];
    (*cloud)[i].intensity = scan.xyzi[4 * i + 3];
  }
  PlaneFitGroundFilter<pcl::PointXYZI> filter;
  filter.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZI> ground;
  filter.filter(ground);
  EXPECT_GT(ground.size(), 0.4 * cloud->size()) << ground.size() << " of " << cloud->size();
  // Ground points lie low: well below the sensor.
  double mean_z = 0;
  for (const auto& p : ground) mean_z += p.z;
  EXPECT_LT(mean_z / ground.size(), -1.2);
}

TEST(PlaneFitGroundFilter, SettersValidate) {
  PlaneFitGroundFilter<pcl::PointXYZ> filter;
  EXPECT_THROW(filter.setDistanceThreshold(-0.1f), std::invalid_argument);
  EXPECT_THROW(filter.setDistanceThreshold(0.f), std::invalid_argument);
  EXPECT_THROW(filter.setDistanceThreshold(std::numeric_limits<float>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(filter.setSensorHeight(std::numeric_limits<float>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(filter.setSensorHeight(std::numeric_limits<float>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(filter.setNumberOfThreads(-1), std::invalid_argument);
  // A rejected value leaves the filter as it was.
  EXPECT_FLOAT_EQ(filter.getDistanceThreshold(), PlaneFitParams{}.distance_threshold_m);
  EXPECT_FLOAT_EQ(filter.getSensorHeight(), PlaneFitParams{}.sensor_height_m);
  EXPECT_EQ(filter.getNumberOfThreads(), PlaneFitParams{}.num_threads);

  filter.setDistanceThreshold(0.2f);
  filter.setSensorHeight(1.84f);
  filter.setNumberOfThreads(0);
  EXPECT_FLOAT_EQ(filter.getDistanceThreshold(), 0.2f);
  EXPECT_FLOAT_EQ(filter.getParams().distance_threshold_m, 0.2f);
  EXPECT_FLOAT_EQ(filter.getSensorHeight(), 1.84f);
  EXPECT_EQ(filter.getNumberOfThreads(), 0);

  PlaneFitParams bad;
  bad.layout.zones[0].sectors = 0;
  EXPECT_THROW(filter.setParams(bad), std::invalid_argument);
  EXPECT_THROW(PlaneFitGroundFilter<pcl::PointXYZ>{bad}, std::invalid_argument);
  try {
    filter.setParams(bad);
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("sectors"), std::string::npos) << error.what();
  }
  EXPECT_FLOAT_EQ(filter.getDistanceThreshold(), 0.2f);
}

TEST(PlaneFitGroundFilter, ParametersAreHonoured) {
  // A wider distance threshold can only add ground; the parameters reach the core.
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  PlaneFitParams params;
  params.distance_threshold_m = 2.f;  // above the 1.5 m boxes: their tops become "ground"
  PlaneFitGroundFilter<pcl::PointXYZ> wide(params);
  wide.setInputCloud(input);
  pcl::Indices wide_kept;
  wide.filter(wide_kept);
  EXPECT_EQ(wide_kept,
            select(iota_indices(input->size()), core_labels(tiny, nullptr, params), true));
  PlaneFitGroundFilter<pcl::PointXYZ> normal;
  normal.setInputCloud(input);
  pcl::Indices kept;
  normal.filter(kept);
  EXPECT_GT(wide_kept.size(), kept.size());
}

TEST(PlaneFitGroundFilter, InputCloudIsNotModified) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const Cloud::Ptr input = to_pcl<pcl::PointXYZ>(tiny);
  const Cloud copy = *input;
  for (const bool organized : {false, true}) {
    for (const bool negative : {false, true}) {
      PlaneFitGroundFilter<pcl::PointXYZ> filter(true);
      filter.setKeepOrganized(organized);
      filter.setNegative(negative);
      filter.setInputCloud(input);
      Cloud output;
      filter.filter(output);
      pcl::Indices kept;
      filter.filter(kept);
    }
  }
  ASSERT_EQ(input->size(), copy.size());
  EXPECT_EQ(
      std::memcmp(input->points.data(), copy.points.data(), copy.size() * sizeof(pcl::PointXYZ)),
      0);
}

TEST(PlaneFitGroundFilter, RepeatedCallsGiveIdenticalResults) {
  // The filter reuses its buffers: a second scan of a different size, then the first again, must
  // give the first result again.
  const Cloud::Ptr a = to_pcl<pcl::PointXYZ>(test::ground_with_boxes(kSeed));
  const Cloud::Ptr b = to_pcl<pcl::PointXYZ>(test::ground_with_boxes(kSeed + 1, 9000));
  PlaneFitGroundFilter<pcl::PointXYZ> filter;
  pcl::Indices first, other, again;
  filter.setInputCloud(a);
  filter.filter(first);
  filter.setInputCloud(b);
  filter.filter(other);
  filter.setInputCloud(a);
  filter.filter(again);
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
}

// ---- every precompiled point type gives the same indices on the same coordinates ----

template <typename PointT>
class AllPointTypes : public ::testing::Test {};
using PrecompiledTypes =
    ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, pcl::PointXYZRGB, pcl::PointXYZRGBA,
                     pcl::PointXYZL, pcl::PointXYZINormal, pcl::PointNormal, CustomPoint>;
TYPED_TEST_SUITE(AllPointTypes, PrecompiledTypes);

TYPED_TEST(AllPointTypes, SameIndicesAsTheCore) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const auto cloud = to_pcl<TypeParam>(tiny);
  // Non-coordinate fields hold junk that must not matter (a stride bug would read them as x, y, z).
  if constexpr (std::is_same_v<TypeParam, CustomPoint>) {
    for (auto& p : *cloud) p.reflectivity = 1e6f;
  }
  const auto ground = core_labels(tiny);
  const pcl::Indices all = iota_indices(cloud->size());
  PlaneFitGroundFilter<TypeParam> filter(true);
  filter.setInputCloud(cloud);
  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, select(all, ground, true));
  EXPECT_EQ(*filter.getRemovedIndices(), select(all, ground, false));
  pcl::PointCloud<TypeParam> output;
  filter.filter(output);
  ASSERT_EQ(output.size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(output[k].z, (*cloud)[kept[k]].z);
}

TEST(PlaneFitGroundFilter, CustomPointTypeKeepsItsExtraField) {
  const test::TinyCloud tiny = test::ground_with_boxes(kSeed);
  const auto cloud = to_pcl<CustomPoint>(tiny);
  for (std::size_t i = 0; i < cloud->size(); ++i) (*cloud)[i].reflectivity = static_cast<float>(i);
  PlaneFitGroundFilter<CustomPoint> filter;
  filter.setInputCloud(cloud);
  pcl::PointCloud<CustomPoint> ground;
  filter.filter(ground);
  ASSERT_FALSE(ground.empty());
  for (const auto& p : ground) {
    const auto& source = (*cloud)[static_cast<std::size_t>(p.reflectivity)];
    EXPECT_EQ(p.x, source.x);
    EXPECT_EQ(p.z, source.z);
  }
}

}  // namespace
}  // namespace plane_ground
