// The scenario suite: every ground filter (PlaneFitGroundFilter and the baselines of
// docs/ARCHITECTURE.md Table 1: RANSAC, GPF, R-GPF) on every built-in simulator scenario
// (plane_ground/sim/simulator.h), scored against the simulator's exact labels under the Patchwork++
// rule. The simulated scans are deterministic (fixed seed), so each (method, scenario) pair has a
// floor on precision and F1 just under what it reaches today: a change that costs a method a point
// or two on any scenario fails here. The summary test prints the whole table (ctest -V shows it).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval.h>
#include <plane_ground/io.h>
#include <plane_ground/plane_ground.h>
#include <plane_ground/sim/simulator.h>

namespace plane_ground {
namespace {

namespace sim = plane_ground::sim;

/// One seed for every scan: the figures below are reproducible bit for bit.
constexpr std::uint64_t kSeed = 20240611;

enum class Method { kPlaneFit, kRansac, kGpf, kRgpf };
const std::vector<Method> kMethods = {Method::kPlaneFit, Method::kRansac, Method::kGpf,
                                      Method::kRgpf};

const char* to_string(Method method) {
  switch (method) {
    case Method::kPlaneFit:
      return "planefit";
    case Method::kRansac:
      return "ransac";
    case Method::kGpf:
      return "gpf";
    case Method::kRgpf:
      return "rgpf";
  }
  return "?";
}

/// Floors in percent, measured with kSeed and set 1-2 points under the measured figure.
struct Floor {
  Method method;
  const char* scenario;
  double precision;
  double f1;
};

// One row per (method, scenario). A low floor is a known failure of the method, still asserted so
// that it cannot get worse unnoticed; the comment says why it fails.
const Floor kFloors[] = {
    // clang-format off
    {Method::kPlaneFit,  "urban_flat",           97.0,  97.5},  //  98.80  99.74  99.26
    {Method::kPlaneFit,  "hills",                98.0,  97.0},  //  99.98  97.60  98.77
    {Method::kPlaneFit,  "wall_close",           97.0,  97.5},  //  98.99  99.51  99.25
    {Method::kPlaneFit,  "curbs",                97.0,  97.5},  //  98.94  99.36  99.15
    {Method::kPlaneFit,  "tilted_5deg",          97.0,  97.5},  //  98.71  99.77  99.24
    {Method::kPlaneFit,  "sparse_vlp16",         97.5,  95.0},  //  99.47  94.18  96.75
    {Method::kPlaneFit,  "ouster128_organized",  97.5,  97.5},  //  99.11  99.63  99.37
    // Precision: the feet of the facades 12-13 m away (0.1-0.3 m up the wall) lie within the
    // distance threshold of the road plane.
    {Method::kPlaneFit,  "crowded",              89.5,  93.0},  //  91.04  98.97  94.84
    // The near rings see the bumpers of the cars parked 6 m around and little ground: with the
    // 0.35 m height step their planes borrow the ground already found (FarSparseScenario in
    // test_ground_segmenter.cpp); some ground beyond 40 m is still missed.
    {Method::kPlaneFit,  "far_sparse",           86.0,  82.0},  //  88.07  80.45  84.09
    {Method::kPlaneFit, "embankment",             98.5,  99.0},  // 99.59  99.95  99.77
    {Method::kPlaneFit, "ditch",                  98.5,  96.5},  // 99.56  94.94  97.19
    {Method::kPlaneFit, "road_cut",               98.0,  99.0},  // 99.19  99.91  99.55

    {Method::kRansac,    "urban_flat",           95.5,  97.0},  //  97.27 100.00  98.62
    // One plane for the scan cannot follow rolling terrain and 10-15 deg hillsides.
    {Method::kRansac,    "hills",                98.0,  78.5},  //  99.69  66.90  80.07
    {Method::kRansac,    "wall_close",           94.0,  94.0},  //  95.88  95.80  95.84
    // One plane: the raised walkway and planter 0.25-0.35 m above the road lie beyond the 0.2 m
    // distance.
    {Method::kRansac,    "curbs",                97.5,  92.5},  //  99.02  90.17  94.39
    {Method::kRansac,    "tilted_5deg",          96.0,  97.0},  //  97.64 100.00  98.81
    {Method::kRansac,    "sparse_vlp16",         94.0,  96.0},  //  95.76 100.00  97.84
    {Method::kRansac,    "ouster128_organized",  96.0,  97.0},  //  97.62 100.00  98.80
    {Method::kRansac,    "crowded",              88.5,  93.0},  //  90.12 100.00  94.81
    // Known failure: the candidate band holds 8x more car-body points than ground, so the one plane
    // lies on the cars.
    {Method::kRansac,    "far_sparse",            3.5,   5.5},  //   5.23  12.75   7.41
    {Method::kRansac,   "embankment",             97.5,  94.0},  // 98.84  91.44  95.00
    {Method::kRansac,   "ditch",                  97.5,  93.0},  // 98.75  89.95  94.15
    {Method::kRansac,   "road_cut",               95.5,  97.5},  // 97.01 100.00  98.48

    {Method::kGpf,       "urban_flat",           93.0,  95.5},  //  94.75 100.00  97.30
    // One plane for the scan (segments_along_x = 1) cannot follow the hills.
    {Method::kGpf,       "hills",                98.0,  62.5},  //  99.68  47.59  64.42
    {Method::kGpf,       "wall_close",           92.5,  95.0},  //  94.06 100.00  96.94
    {Method::kGpf,       "curbs",                96.0,  97.0},  //  97.63 100.00  98.80
    // The reflection cut at -1.5 x sensor height is applied in the sensor frame: ahead of a sensor
    // pitched 4 deg the ground drops below it (2.8 m lower at 40 m) and is lost.
    {Method::kGpf,       "tilted_5deg",          94.0,  75.5},  //  95.76  64.68  77.21
    {Method::kGpf,       "sparse_vlp16",         91.0,  94.5},  //  92.89 100.00  96.31
    {Method::kGpf,       "ouster128_organized",  93.5,  96.0},  //  95.46 100.00  97.68
    {Method::kGpf,       "crowded",              83.5,  90.5},  //  85.35 100.00  92.10
    {Method::kGpf,       "far_sparse",           63.5,  77.0},  //  65.44  98.99  78.79
    {Method::kGpf,      "embankment",             97.0,  94.5},  // 98.49  92.72  95.52
    {Method::kGpf,      "ditch",                  97.0,  93.0},  // 98.26  90.05  93.97
    {Method::kGpf,      "road_cut",               94.0,  96.5},  // 95.16 100.00  97.52

    // Precision on the street scenes: areas with no ground but a facade or a car side fit a plane
    // to it (R-GPF has no normal or height check).
    {Method::kRgpf,      "urban_flat",           83.5,  90.5},  //  85.39  99.94  92.10
    {Method::kRgpf,      "hills",                98.0,  97.0},  //  99.51  97.81  98.65
    // No normal check: the areas behind the wall hold nothing but wall, R-GPF fits a plane to it and
    // calls most of the wall ground.
    {Method::kRgpf,      "wall_close",           43.5,  60.5},  //  45.44  99.96  62.48
    {Method::kRgpf,      "curbs",                86.0,  92.0},  //  87.98  99.92  93.58
    {Method::kRgpf,      "tilted_5deg",          78.5,  86.0},  //  80.38  96.04  87.52
    // As on every street scene, but worse with 16 beams: areas that hold only a facade (or a car
    // side) fit a plane to it.
    {Method::kRgpf,      "sparse_vlp16",         64.5,  78.0},  //  66.05  99.97  79.54
    {Method::kRgpf,      "ouster128_organized",  73.0,  84.0},  //  74.71  99.94  85.50
    // Known failure: no screening, so the areas full of car bodies fit planes on them.
    {Method::kRgpf,      "crowded",               8.0,  15.5},  //   9.54  99.37  17.41
    // Known failure: as on crowded, the areas beside the parked cars fit the cars.
    {Method::kRgpf,      "far_sparse",           17.0,  30.0},  //  18.88  98.29  31.68
    {Method::kRgpf,     "embankment",             87.0,  92.5},  // 88.20  99.88  93.68
    {Method::kRgpf,     "ditch",                  85.5,  87.5},  // 86.63  90.11  88.33
    {Method::kRgpf,     "road_cut",               91.0,  95.0},  // 92.30  99.94  95.97
    // clang-format on
};

const Floor* find_floor(Method method, const std::string& scenario) {
  for (const Floor& floor : kFloors)
    if (floor.method == method && scenario == floor.scenario) return &floor;
  return nullptr;
}

/// A simulated scenario as the filters see it.
struct SimulatedScenario {
  sim::Scenario scenario;
  sim::Scan scan;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
};

/// The scan as a PCL cloud in the scan's own layout: organized scans stay width x height with their
/// NaN misses (is_dense = false), as a driver would publish them.
pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const sim::Scan& scan) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(scan.size());
  bool dense = true;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    pcl::PointXYZ& p = (*cloud)[i];
    p.x = scan.xyz[3 * i];
    p.y = scan.xyz[3 * i + 1];
    p.z = scan.xyz[3 * i + 2];
    dense = dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  cloud->width = scan.width;
  cloud->height = scan.height;
  cloud->is_dense = dense;
  return cloud;
}

/// Simulating a scan takes 0.1-0.5 s: each scenario is simulated once per process and shared by
/// the four methods and the summary.
const SimulatedScenario& simulated(const std::string& name) {
  static std::map<std::string, std::unique_ptr<SimulatedScenario>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<SimulatedScenario>();
    slot->scenario = sim::scenario(name);
    slot->scan = sim::simulate(slot->scenario, kSeed);
    slot->cloud = to_cloud(slot->scan);
  }
  return *slot;
}

/// Kept indices -> one 0/1 prediction per point of the cloud, as score_frame() wants.
std::vector<std::uint8_t> per_point(const pcl::Indices& ground, std::size_t size) {
  std::vector<std::uint8_t> predicted(size, 0);
  for (const pcl::index_t i : ground) predicted.at(static_cast<std::size_t>(i)) = 1;
  return predicted;
}

template <typename Filter>
pcl::Indices run_filter(Filter& filter, const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud) {
  filter.setInputCloud(cloud);
  pcl::Indices ground;
  filter.filter(ground);
  return ground;
}

/// Every method with its default parameters, sensor height set to the scenario's mount.
pcl::Indices segment(Method method, const SimulatedScenario& s) {
  const float height = s.scenario.mount.height_m;
  switch (method) {
    case Method::kPlaneFit: {
      PlaneFitParams params;
      params.sensor_height_m = height;
      PlaneFitGroundFilter<pcl::PointXYZ> filter(params);
      return run_filter(filter, s.cloud);
    }
    case Method::kRansac: {
      RansacParams params;
      params.sensor_height_m = height;
      RansacGroundFilter<pcl::PointXYZ> filter(params);
      return run_filter(filter, s.cloud);
    }
    case Method::kGpf:
    case Method::kRgpf: {
      GpfParams params;
      params.sensor_height_m = height;
      params.regionwise = method == Method::kRgpf;
      GpfGroundFilter<pcl::PointXYZ> filter(params);
      return run_filter(filter, s.cloud);
    }
  }
  return {};
}

/// The score of one (method, scenario) pair, computed once per process.
const eval::Confusion& score(Method method, const std::string& name) {
  static std::map<std::pair<Method, std::string>, eval::Confusion> cache;
  const auto key = std::make_pair(method, name);
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  const SimulatedScenario& s = simulated(name);
  const pcl::Indices ground = segment(method, s);
  const PointView view(&(*s.cloud)[0].x, s.cloud->size(), sizeof(pcl::PointXYZ));
  const eval::Confusion c = eval::score_frame(
      view, per_point(ground, s.cloud->size()), s.scan.labels, eval::LabelPreset::kSemanticKitti,
      eval::EvaluationRule::kPatchworkPlusPlus, s.scenario.mount.height_m);
  return cache.emplace(key, c).first->second;
}

struct Case {
  Method method;
  std::string scenario;
};

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const Method m : kMethods)
    for (const std::string& name : sim::scenario_names()) cases.push_back({m, name});
  return cases;
}

// Readable parameters in gtest's and ctest's output ("rgpf on crowded", not a byte dump).
void PrintTo(const Case& c, std::ostream* os) {
  *os << to_string(c.method) << " on " << c.scenario;
}

class ScenarioSuite : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioSuite, ReachesItsFloors) {
  const Case& c = GetParam();
  const Floor* floor = find_floor(c.method, c.scenario);
  ASSERT_NE(floor, nullptr) << "no floor for " << to_string(c.method) << " on " << c.scenario
                            << ": add a row to kFloors";
  const eval::Confusion& m = score(c.method, c.scenario);
  ASSERT_GT(m.true_positive + m.false_negative, 0u) << "the scenario has no ground to find";
  const double precision = 100.0 * m.precision(), recall = 100.0 * m.recall(), f1 = 100.0 * m.f1();
  RecordProperty("precision", std::to_string(precision));
  RecordProperty("recall", std::to_string(recall));
  RecordProperty("f1", std::to_string(f1));
  EXPECT_GE(precision, floor->precision) << "recall " << recall << ", F1 " << f1;
  EXPECT_GE(f1, floor->f1) << "precision " << precision << ", recall " << recall;
}

INSTANTIATE_TEST_SUITE_P(AllMethodsAllScenarios, ScenarioSuite, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(to_string(info.param.method)) + "_" +
                                  info.param.scenario;
                         });

// Every pair has a floor, and every floor names a pair that exists: a scenario added to the
// simulator without a row here fails instead of being silently unchecked.
TEST(ScenarioFloors, CoverEveryPairExactlyOnce) {
  const std::vector<Case> cases = all_cases();
  EXPECT_EQ(std::size(kFloors), cases.size());
  for (const Case& c : cases)
    EXPECT_NE(find_floor(c.method, c.scenario), nullptr)
        << to_string(c.method) << " on " << c.scenario;
}

// The table of the whole suite (method x scenario: P, R, F1 in percent), printed once, and the
// paper's claim checked on it: PlaneFitGroundFilter is the best method, or within
// kNearBestPoints F1 of the best, on every scenario but the one it is known to lose. It recomputes
// what the parameterised tests computed: ctest runs each test in its own process.
TEST(ScenarioSummary, PlaneFitIsBestOrNearBestOnEveryScenario) {
  std::printf("\nScenario suite (seed %llu, Patchwork++ rule), P / R / F1 in percent\n",
              static_cast<unsigned long long>(kSeed));
  std::printf("%-20s", "scenario");
  for (const Method m : kMethods) std::printf(" | %-20s", to_string(m));
  std::printf("\n");
  for (const std::string& name : sim::scenario_names()) {
    std::printf("%-20s", name.c_str());
    for (const Method m : kMethods) {
      const eval::Confusion& c = score(m, name);
      std::printf(" | %6.2f %6.2f %6.2f", 100.0 * c.precision(), 100.0 * c.recall(),
                  100.0 * c.f1());
    }
    std::printf("\n");
  }
  std::fflush(stdout);

  // sparse_vlp16 is the closest (RANSAC leads by 1.1): areas holding one scan line give planes
  // whose radial tilt the points barely constrain.
  constexpr double kNearBestPoints = 1.5;
  for (const std::string& name : sim::scenario_names()) {
    double best = 0;
    for (const Method m : kMethods) best = std::max(best, 100.0 * score(m, name).f1());
    EXPECT_GE(100.0 * score(Method::kPlaneFit, name).f1(), best - kNearBestPoints) << name;
  }
}

}  // namespace
}  // namespace plane_ground
