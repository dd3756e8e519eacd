// What the three PCL filters (PlaneFitGroundFilter, RansacGroundFilter, GpfGroundFilter in its GPF
// and R-GPF forms) share through GroundFilterBase, tested once for all of them:
// segment(ground, non_ground) gives both sides from one segmentation, equal to filter() and to
// filter() with setNegative(true), disjoint, together exactly the input's indices; errors clear
// both.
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

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>

#include "baseline_scenes.h"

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

}  // namespace
