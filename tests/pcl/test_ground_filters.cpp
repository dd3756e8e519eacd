// What the three PCL filters (PlaneFitGroundFilter, RansacGroundFilter, GpfGroundFilter in its GPF
// and R-GPF forms) share through GroundFilterBase, tested once for all of them:
// - segment(ground, non_ground): both sides from one segmentation, equal to filter() and to
//   filter() with setNegative(true), disjoint, together exactly the input's indices, errors clear
//   both;
// - a point type the library does not precompile, used by including the filters' impl headers
//   only: this file is compiled without PCL_NO_PRECOMPILE, so it links only if those headers bring
//   every PCL template definition the filters need.
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>

// For LidarPoint below; each of these alone must be enough for its filter.
#include <plane_ground/impl/gpf_ground_filter.hpp>
#include <plane_ground/impl/plane_fit_ground_filter.hpp>
#include <plane_ground/impl/ransac_ground_filter.hpp>

#include "baseline_scenes.h"

#ifdef PCL_NO_PRECOMPILE
#error "this test proves that custom point types link without PCL_NO_PRECOMPILE"
#endif

// A user's own point type, as a driver might define it: x, y, z plus a float the filters do not
// read, registered with PCL, 16-byte aligned.
struct EIGEN_ALIGN16 LidarPoint {
  PCL_ADD_POINT4D;
  float reflectivity;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(LidarPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, reflectivity,
                                                                          reflectivity))

namespace {

using plane_ground::test::LabelledScan;
using plane_ground::test::road_with_van;
using plane_ground::test::simulate;

// One filter method per typed test: its class template, its parameters, the class name its errors
// carry.
struct PlaneFit {
  template <typename PointT>
  using Filter = plane_ground::PlaneFitGroundFilter<PointT>;
  static plane_ground::PlaneFitParams params() { return {}; }
  static constexpr const char* kClassName = "PlaneFitGroundFilter";
};
struct Ransac {
  template <typename PointT>
  using Filter = plane_ground::RansacGroundFilter<PointT>;
  static plane_ground::RansacParams params() { return {}; }
  static constexpr const char* kClassName = "RansacGroundFilter";
};
struct Gpf {
  template <typename PointT>
  using Filter = plane_ground::GpfGroundFilter<PointT>;
  static plane_ground::GpfParams params() { return {}; }
  static constexpr const char* kClassName = "GpfGroundFilter";
};
struct RegionwiseGpf {
  template <typename PointT>
  using Filter = plane_ground::GpfGroundFilter<PointT>;
  static plane_ground::GpfParams params() {
    plane_ground::GpfParams params;
    params.regionwise = true;
    return params;
  }
  static constexpr const char* kClassName = "GpfGroundFilter";
};

struct MethodNames {
  template <typename Method>
  static std::string GetName(int) {
    if (std::is_same_v<Method, PlaneFit>) return "PlaneFit";
    if (std::is_same_v<Method, Ransac>) return "Ransac";
    if (std::is_same_v<Method, Gpf>) return "Gpf";
    return "RegionwiseGpf";
  }
};

template <typename Method>
class GroundFilters : public ::testing::Test {
 protected:
  template <typename PointT = pcl::PointXYZ>
  using Filter = typename Method::template Filter<PointT>;

  // A simulated HDL-64 scan of a road with a parked van: both labels occur, and the sky rays are
  // NaN (never ground), so non_ground holds more than obstacles.
  static const LabelledScan& scan() {
    static const LabelledScan scan = simulate(road_with_van(), 16);
    return scan;
  }
};

using Methods = ::testing::Types<PlaneFit, Ransac, Gpf, RegionwiseGpf>;
TYPED_TEST_SUITE(GroundFilters, Methods, MethodNames);

// How often each index occurs in `lists`, so that "together exactly the input's indices" also
// holds for an input that names a point twice.
std::map<pcl::index_t, int> occurrences(std::initializer_list<const pcl::Indices*> lists) {
  std::map<pcl::index_t, int> count;
  for (const pcl::Indices* list : lists)
    for (const pcl::index_t i : *list) ++count[i];
  return count;
}

pcl::Indices all_indices(std::size_t n) {
  pcl::Indices all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<pcl::index_t>(i);
  return all;
}

// The entries of `entries` whose label is `ground`, in order: what segment() must give from the
// labels it reports.
pcl::Indices entries_labelled(const pcl::Indices& entries, const std::vector<std::uint8_t>& labels,
                              bool ground) {
  pcl::Indices out;
  for (std::size_t k = 0; k < entries.size(); ++k)
    if ((labels[k] != 0) == ground) out.push_back(entries[k]);
  return out;
}

// ---- segment(): one segmentation, both outputs --------------------------------------------------

TYPED_TEST(GroundFilters, SegmentGivesWhatFilterAndItsNegativeGive) {
  const auto& cloud = this->scan().cloud;
  typename TestFixture::template Filter<> filter(TypeParam::params(), true);
  filter.setInputCloud(cloud);

  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);
  ASSERT_FALSE(ground.empty());
  ASSERT_FALSE(non_ground.empty());
  // After segment(), the removed indices are what filter() would have removed.
  EXPECT_EQ(*filter.getRemovedIndices(), non_ground);

  const pcl::Indices all = all_indices(cloud->size());
  EXPECT_EQ(occurrences({&ground, &non_ground}), occurrences({&all}));  // disjoint, complete
  ASSERT_EQ(filter.getLabels().size(), cloud->size());
  EXPECT_EQ(&filter.getLabels(), &filter.getResult().ground);
  EXPECT_EQ(ground, entries_labelled(all, filter.getLabels(), true));
  EXPECT_EQ(non_ground, entries_labelled(all, filter.getLabels(), false));
  const std::vector<std::uint8_t> labels = filter.getLabels();
  const std::size_t planes = filter.getPlanes().size();

  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, ground);
  EXPECT_EQ(*filter.getRemovedIndices(), non_ground);
  EXPECT_EQ(filter.getLabels(), labels);
  EXPECT_EQ(filter.getPlanes().size(), planes);

  filter.setNegative(true);
  pcl::Indices kept_negative;
  filter.filter(kept_negative);
  EXPECT_EQ(kept_negative, non_ground);
  EXPECT_EQ(*filter.getRemovedIndices(), ground);
}

TYPED_TEST(GroundFilters, SegmentIgnoresNegativeButFillsRemovedAsFilterWould) {
  const auto& cloud = this->scan().cloud;
  typename TestFixture::template Filter<> reference(TypeParam::params());
  reference.setInputCloud(cloud);
  pcl::Indices expected_ground, expected_non_ground;
  reference.segment(expected_ground, expected_non_ground);

  typename TestFixture::template Filter<> filter(TypeParam::params(), true);
  filter.setInputCloud(cloud);
  filter.setNegative(true);
  filter.setKeepOrganized(true);
  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);
  EXPECT_EQ(ground, expected_ground);
  EXPECT_EQ(non_ground, expected_non_ground);
  // filter() with setNegative(true) would have removed the ground.
  EXPECT_EQ(*filter.getRemovedIndices(), ground);

  // Without extract_removed_indices there are none, as with filter().
  EXPECT_TRUE(reference.getRemovedIndices()->empty());
}

TYPED_TEST(GroundFilters, SegmentHonoursSetIndicesIncludingDuplicates) {
  const auto& cloud = this->scan().cloud;
  // Every third point, then every 30th again: a subset, not in one run, naming some points twice.
  auto subset = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); i += 3)
    subset->push_back(static_cast<pcl::index_t>(i));
  for (std::size_t i = 0; i < cloud->size(); i += 30)
    subset->push_back(static_cast<pcl::index_t>(i));

  typename TestFixture::template Filter<> filter(TypeParam::params(), true);
  filter.setInputCloud(cloud);
  filter.setIndices(subset);
  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);
  ASSERT_FALSE(ground.empty());
  ASSERT_FALSE(non_ground.empty());
  EXPECT_EQ(occurrences({&ground, &non_ground}), occurrences({subset.get()}));
  ASSERT_EQ(filter.getLabels().size(), subset->size());
  EXPECT_EQ(ground, entries_labelled(*subset, filter.getLabels(), true));
  EXPECT_EQ(non_ground, entries_labelled(*subset, filter.getLabels(), false));

  pcl::Indices kept;
  filter.filter(kept);
  EXPECT_EQ(kept, ground);
  EXPECT_EQ(*filter.getRemovedIndices(), non_ground);
  filter.setNegative(true);
  filter.filter(kept);
  EXPECT_EQ(kept, non_ground);
}

TYPED_TEST(GroundFilters, SegmentOverwritesListsThatHoldAnEarlierScan) {
  const auto& cloud = this->scan().cloud;
  typename TestFixture::template Filter<> filter(TypeParam::params());
  filter.setInputCloud(cloud);
  pcl::Indices expected_ground, expected_non_ground;
  filter.segment(expected_ground, expected_non_ground);

  // Lists reused across scans: longer than the answer, shorter than it, and full of other values.
  pcl::Indices ground(2 * cloud->size(), -7), non_ground(3, -7);
  filter.segment(ground, non_ground);
  EXPECT_EQ(ground, expected_ground);
  EXPECT_EQ(non_ground, expected_non_ground);
  filter.segment(ground, non_ground);  // and the same lists again
  EXPECT_EQ(ground, expected_ground);
  EXPECT_EQ(non_ground, expected_non_ground);
}

// A filter that counts how often its method labels the scan.
template <typename FilterT>
class CountingFilter : public FilterT {
 public:
  using FilterT::FilterT;
  int labellings = 0;

 protected:
  void labelEntries(const plane_ground::PointView& points, const pcl::Indices& entries,
                    plane_ground::SegmentationResult& result) override {
    ++labellings;
    FilterT::labelEntries(points, entries, result);
  }
};

TYPED_TEST(GroundFilters, SegmentSegmentsTheScanOnce) {
  CountingFilter<typename TestFixture::template Filter<>> filter(TypeParam::params(), true);
  filter.setInputCloud(this->scan().cloud);
  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);
  EXPECT_EQ(filter.labellings, 1);
  EXPECT_FALSE(ground.empty());
  EXPECT_FALSE(non_ground.empty());
}

TYPED_TEST(GroundFilters, SegmentOnAnEmptyCloudGivesTwoEmptyLists) {
  typename TestFixture::template Filter<> filter(TypeParam::params(), true);
  filter.setInputCloud(std::make_shared<pcl::PointCloud<pcl::PointXYZ>>());
  pcl::Indices ground = {1, 2}, non_ground = {3};
  filter.segment(ground, non_ground);
  EXPECT_TRUE(ground.empty());
  EXPECT_TRUE(non_ground.empty());
  EXPECT_TRUE(filter.getLabels().empty());
}

TYPED_TEST(GroundFilters, SegmentErrorClearsBothListsAndReportsIt) {
  const auto& cloud = this->scan().cloud;
  typename TestFixture::template Filter<> filter(TypeParam::params(), true);
  filter.setInputCloud(cloud);
  // A successful call first, so that stale output would show.
  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);
  ASSERT_FALSE(ground.empty());
  ASSERT_FALSE(non_ground.empty());
  ASSERT_FALSE(filter.getPlanes().empty());
  ASSERT_FALSE(filter.getRemovedIndices()->empty());

  const auto outside = static_cast<pcl::index_t>(cloud->size());
  filter.setIndices(std::make_shared<pcl::Indices>(pcl::Indices{0, 1, 2, outside, 3}));
  ::testing::internal::CaptureStderr();
  filter.segment(ground, non_ground);
  const std::string error = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(error.find(std::string("[plane_ground::") + TypeParam::kClassName + "::segment]"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find(std::to_string(outside)), std::string::npos) << error;
  EXPECT_TRUE(ground.empty());
  EXPECT_TRUE(non_ground.empty());
  EXPECT_TRUE(filter.getRemovedIndices()->empty());
  EXPECT_TRUE(filter.getLabels().empty());
  EXPECT_TRUE(filter.getPlanes().empty());

  // The filter recovers once given good input.
  filter.setIndices(std::make_shared<pcl::Indices>(all_indices(cloud->size())));
  filter.segment(ground, non_ground);
  EXPECT_EQ(ground.size() + non_ground.size(), cloud->size());
}

TYPED_TEST(GroundFilters, SegmentWithoutInputCloudClearsBothListsAndReportsIt) {
  typename TestFixture::template Filter<> filter(TypeParam::params());
  pcl::Indices ground = {1, 2}, non_ground = {3};
  ::testing::internal::CaptureStderr();
  filter.segment(ground, non_ground);
  const std::string error = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(error.find(std::string("[plane_ground::") + TypeParam::kClassName + "::segment]"),
            std::string::npos)
      << error;
  EXPECT_TRUE(ground.empty());
  EXPECT_TRUE(non_ground.empty());
}

// ---- a point type the library does not precompile -----------------------------------------------

TYPED_TEST(GroundFilters, CustomPointTypeGivesTheSameGroundAsPointXYZ) {
  const auto& xyz = this->scan().cloud;
  auto custom = std::make_shared<pcl::PointCloud<LidarPoint>>(xyz->width, xyz->height);
  custom->is_dense = xyz->is_dense;
  for (std::size_t i = 0; i < xyz->size(); ++i) {
    LidarPoint& p = (*custom)[i];
    p.x = (*xyz)[i].x, p.y = (*xyz)[i].y, p.z = (*xyz)[i].z;
    p.reflectivity = static_cast<float>(i % 256);  // a field the filters must step over
  }

  typename TestFixture::template Filter<pcl::PointXYZ> on_xyz(TypeParam::params());
  typename TestFixture::template Filter<LidarPoint> on_custom(TypeParam::params());
  on_xyz.setInputCloud(xyz);
  on_custom.setInputCloud(custom);

  pcl::Indices xyz_ground, custom_ground;
  on_xyz.filter(xyz_ground);
  on_custom.filter(custom_ground);
  ASSERT_FALSE(xyz_ground.empty());
  EXPECT_EQ(custom_ground, xyz_ground);
  ASSERT_EQ(on_custom.getPlanes().size(), on_xyz.getPlanes().size());
  for (std::size_t k = 0; k < on_xyz.getPlanes().size(); ++k) {
    EXPECT_EQ(on_custom.getPlanes()[k].status, on_xyz.getPlanes()[k].status) << k;
    EXPECT_EQ(on_custom.getPlanes()[k].d, on_xyz.getPlanes()[k].d) << k;
  }

  pcl::Indices ground, non_ground;
  on_custom.segment(ground, non_ground);
  EXPECT_EQ(ground, xyz_ground);
  EXPECT_EQ(ground.size() + non_ground.size(), custom->size());

  // The cloud output keeps the custom field of each kept point.
  pcl::PointCloud<LidarPoint> ground_cloud;
  on_custom.filter(ground_cloud);
  ASSERT_EQ(ground_cloud.size(), xyz_ground.size());
  for (std::size_t k = 0; k < ground_cloud.size(); k += 101)
    EXPECT_EQ(ground_cloud[k].reflectivity, (*custom)[xyz_ground[k]].reflectivity) << k;
}

}  // namespace
