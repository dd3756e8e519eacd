// Concurrency (issue 7): separate filter objects used from several std::threads at once, on
// different clouds, give exactly the results they give one after another, with and without
// OpenMP threads inside each call. Run under ThreadSanitizer by scripts/sanitize.sh, this is also
// the data-race check of the OpenMP paths.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>

#include "test_helpers.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using FilterPtr = std::unique_ptr<pcl::FilterIndices<pcl::PointXYZ>>;

constexpr int kWorkers = 4;
constexpr int kScansPerWorker = 3;

// Different clouds for every worker and scan (seeded, so the serial and threaded runs agree).
Cloud::Ptr scan(int worker, int k) {
  const auto tiny = plane_ground::test::ground_with_boxes(
      static_cast<std::uint64_t>(1000 + 10 * worker + k), 4000 + 500 * static_cast<std::size_t>(k));
  auto cloud = std::make_shared<Cloud>();
  for (std::size_t i = 0; i < tiny.size(); ++i)
    cloud->push_back({tiny.xyz[3 * i], tiny.xyz[3 * i + 1], tiny.xyz[3 * i + 2]});
  return cloud;
}

FilterPtr make_filter(int method, int omp_threads) {
  switch (method) {
    case 0: {
      plane_ground::PlaneFitParams p;
      p.num_threads = omp_threads;
      return std::make_unique<plane_ground::PlaneFitGroundFilter<pcl::PointXYZ>>(p);
    }
    case 1: {
      plane_ground::RansacParams p;
      p.num_threads = omp_threads;
      return std::make_unique<plane_ground::RansacGroundFilter<pcl::PointXYZ>>(p);
    }
    default: {
      plane_ground::GpfParams p;
      p.regionwise = method == 3;
      p.num_threads = omp_threads;
      return std::make_unique<plane_ground::GpfGroundFilter<pcl::PointXYZ>>(p);
    }
  }
}

// What one worker does: its own filter object, its own clouds, one after another.
std::vector<pcl::Indices> work(int method, int omp_threads, int worker,
                               const std::vector<std::vector<Cloud::Ptr>>& clouds) {
  FilterPtr filter = make_filter(method, omp_threads);
  std::vector<pcl::Indices> out;
  for (const auto& cloud : clouds[worker]) {
    filter->setInputCloud(cloud);
    out.emplace_back();
    filter->filter(out.back());
  }
  return out;
}

class Concurrency : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(Concurrency, SeparateFiltersInThreadsMatchSerial) {
  // Not a structured binding: C++17 lambdas cannot capture those (clang rejects it).
  const int method = std::get<0>(GetParam()), omp_threads = std::get<1>(GetParam());
  std::vector<std::vector<Cloud::Ptr>> clouds(kWorkers);
  for (int w = 0; w < kWorkers; ++w)
    for (int k = 0; k < kScansPerWorker; ++k) clouds[w].push_back(scan(w, k));

  std::vector<std::vector<pcl::Indices>> serial(kWorkers);
  for (int w = 0; w < kWorkers; ++w) serial[w] = work(method, omp_threads, w, clouds);

  std::vector<std::vector<pcl::Indices>> threaded(kWorkers);
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w)
    threads.emplace_back([&, w] { threaded[w] = work(method, omp_threads, w, clouds); });
  for (auto& t : threads) t.join();

  for (int w = 0; w < kWorkers; ++w) {
    ASSERT_EQ(threaded[w].size(), serial[w].size());
    for (int k = 0; k < kScansPerWorker; ++k) {
      EXPECT_GT(serial[w][k].size(), 1000u) << "worker " << w << " scan " << k;  // ground found
      EXPECT_EQ(threaded[w][k], serial[w][k]) << "worker " << w << " scan " << k;
    }
  }
}

std::string method_name(const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
  static const char* const kNames[] = {"planefit", "ransac", "gpf", "rgpf"};
  return std::string(kNames[std::get<0>(info.param)]) + "_omp" +
         std::to_string(std::get<1>(info.param));
}

// method: 0 planefit, 1 ransac, 2 gpf, 3 rgpf; OpenMP threads inside each call: 1 or 2.
INSTANTIATE_TEST_SUITE_P(AllMethods, Concurrency,
                         ::testing::Combine(::testing::Values(0, 1, 2, 3), ::testing::Values(1, 2)),
                         method_name);

// The cores: one Workspace / Result per thread, one shared read-only view.
TEST(ConcurrencyCore, SharedViewSeparateWorkspaces) {
  const auto tiny = plane_ground::test::ground_with_boxes(77, 8000);
  const auto view = plane_ground::PointView::packed(tiny.xyz.data(), tiny.size());
  plane_ground::PlaneFitParams planefit;
  planefit.num_threads = 2;
  plane_ground::GpfParams rgpf;
  rgpf.regionwise = true;
  rgpf.num_threads = 2;
  const auto want = plane_ground::segment_ground(view, planefit).ground;
  const auto want_gpf = plane_ground::segment_ground_gpf(view, rgpf).ground;
  std::vector<std::vector<std::uint8_t>> got(kWorkers), got_gpf(kWorkers);
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w)
    threads.emplace_back([&, w] {
      plane_ground::Workspace ws;
      plane_ground::SegmentationResult r;
      for (int k = 0; k < 2; ++k) plane_ground::segment_ground(view, {}, planefit, ws, r);
      got[w] = r.ground;
      got_gpf[w] = plane_ground::segment_ground_gpf(view, rgpf).ground;
    });
  for (auto& t : threads) t.join();
  for (int w = 0; w < kWorkers; ++w) {
    EXPECT_EQ(got[w], want) << w;
    EXPECT_EQ(got_gpf[w], want_gpf) << w;
  }
}

}  // namespace
