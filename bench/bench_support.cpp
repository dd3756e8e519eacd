#include "bench_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

#include <pcl/io/pcd_io.h>

#include <plane_ground/io/scans.h>
#include <plane_ground/sim/simulator.h>

#ifndef PLANE_GROUND_BENCH_DATA_DIR
#define PLANE_GROUND_BENCH_DATA_DIR "../shared/data"
#endif

namespace plane_ground::bench {
namespace {

std::string data_dir() {
  const char* env = std::getenv("PLANE_GROUND_DATA_DIR");
  return env != nullptr && *env != '\0' ? std::string(env)
                                        : std::string(PLANE_GROUND_BENCH_DATA_DIR);
}

std::shared_ptr<Cloud> load_real(const Input& input) {
  if (!std::filesystem::exists(input.path)) throw std::runtime_error(input.path + " not found");
  auto cloud = std::make_shared<Cloud>();
  if (std::filesystem::path(input.path).extension() == ".pcd") {
    // Keeps the organized layout and its NaN returns: the filters must handle them on real data.
    if (pcl::io::loadPCDFile(input.path, *cloud) != 0)
      throw std::runtime_error(input.path + ": unreadable .pcd");
    return cloud;
  }
  const io::KittiScan scan = io::read_kitti_bin(input.path);
  cloud->resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(scan.xyzi[4 * i], scan.xyzi[4 * i + 1], scan.xyzi[4 * i + 2]);
  return cloud;
}

std::shared_ptr<Cloud> load_simulated(const Input& input) {
  sim::Scenario scenario = sim::scenario("urban_flat");
  scenario.sensor.azimuth_steps = input.azimuth_steps;
  scenario.mount.height_m = input.sensor_height_m;
  const sim::Scan scan = sim::simulate(scenario, /*seed=*/1);  // fixed: the same scan every run
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2]);
  return cloud;
}

}  // namespace

std::vector<Input> real_inputs() {
  const std::string dir = data_dir();
  // The Ouster scans' mount height is not documented (shared/data/README.md): KITTI's 1.73 m.
  return {
      {"kitti00", 1.73f, dir + "/semantickitti/00/velodyne/000000.bin", 0},
      {"nuscenes1072", 1.84f, dir + "/nuscenes/1072/velodyne/000000.bin", 0},
      {"ouster128", 1.73f, dir + "/unlabeled/ouster128/000000.pcd", 0},
  };
}

std::vector<Input> simulated_inputs() {
  // hdl64 gives ~120k returns in urban_flat at its own 2000 steps; the sizes scale with the steps.
  return {
      {"sim_30k", 1.73f, "", 500},
      {"sim_120k", 1.73f, "", 2000},
      {"sim_500k", 1.73f, "", 8333},
      {"sim_2M", 1.73f, "", 33333},
  };
}

std::shared_ptr<const Cloud> cloud(const Input& input, std::string& error) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Cloud>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = cache.find(input.name);
  if (found != cache.end()) return found->second;
  try {
    std::shared_ptr<const Cloud> loaded =
        input.path.empty() ? load_simulated(input) : load_real(input);
    cache.emplace(input.name, loaded);
    return loaded;
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}

std::shared_ptr<const Cloud> cloud_or_skip(benchmark::State& state, const Input& input) {
  std::string error;
  auto loaded = cloud(input, error);
  // The caller returns before its loop: Google Benchmark allows that once an error is set.
  if (!loaded) state.SkipWithError(error.c_str());
  return loaded;
}

void AllocationWindow::finish(benchmark::State& state) {
  arm_allocation_hook(false);
  const AllocationCounts end = allocation_counts();
  state.counters["allocs_per_scan"] = benchmark::Counter(
      static_cast<double>(end.news - start_.news), benchmark::Counter::kAvgIterations);
  if (counts_c_allocations())
    state.counters["heap_allocs_per_scan"] = benchmark::Counter(
        static_cast<double>(end.heap - start_.heap), benchmark::Counter::kAvgIterations);
}

void set_scan_counters(benchmark::State& state, const Input& input, std::size_t points) {
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(points);
  state.SetLabel(input.name);
}

void register_floor(const Input& input) {
  benchmark::RegisterBenchmark(
      ("floor/" + input.name).c_str(),
      [input](benchmark::State& state) {
        const auto points = cloud_or_skip(state, input);
        if (!points) return;
        const PointView view = view_of(*points);
        // The cheapest honest pass: x, y, z read once per point at the cloud's own stride, and the
        // range computed as the algorithm computes its distances (sqrt of squares; std::hypot's
        // overflow guard would slow the floor and flatter every ratio).
        auto pass = [&view] {
          float sum = 0.f;
          for (std::size_t i = 0; i < view.size(); ++i) {
            const float* p = view.xyz(i);
            sum += std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
          }
          return sum;
        };
        benchmark::DoNotOptimize(pass());  // warm-up: the cloud in cache as it is for the methods
        AllocationWindow window;
        for (auto _ : state) {
          float sum = pass();
          benchmark::DoNotOptimize(sum);
        }
        window.finish(state);
        set_scan_counters(state, input, points->size());
      })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace plane_ground::bench
