/// @file bench_support.h
/// @brief What every benchmark group shares: the inputs (real scans, simulated scans), loaded once
/// and outside the timed loops, and the counters every benchmark reports.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <plane_ground/point_view.h>

#include "counting_allocator.h"

namespace plane_ground::bench {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// One scan the benchmarks run on. Loaded lazily by cloud(), so a --benchmark_filter that skips an
/// input also skips reading or simulating it.
struct Input {
  std::string name;               ///< short, used in benchmark names ("kitti00", "sim_120k" ...)
  float sensor_height_m = 1.73f;  ///< metres, passed to every method
  /// Real scans: path of the file. Simulated scans: empty.
  std::string path;
  /// Simulated scans: azimuth steps of the hdl64 model in the urban_flat scene (0 for real scans).
  int azimuth_steps = 0;
};

/// The real scans under the data folder: $PLANE_GROUND_DATA_DIR, else the folder configured at
/// build time (PLANE_GROUND_BENCH_DATA_DIR, default ../shared/data beside the source tree).
std::vector<Input> real_inputs();
/// Simulated urban_flat scans of ~30k, ~120k, ~500k and ~2M points (hdl64 with more azimuth steps).
std::vector<Input> simulated_inputs();

/// The input's points, loaded on first use and kept for the process. Null (and `error` set) when a
/// real scan's file is absent or unreadable.
std::shared_ptr<const Cloud> cloud(const Input& input, std::string& error);

/// The cloud's x, y, z as the core sees them (no copy).
inline PointView view_of(const Cloud& cloud) {
  return cloud.empty() ? PointView() : PointView(&cloud[0].x, cloud.size(), sizeof(pcl::PointXYZ));
}

/// Measures the allocations of a timed loop: construct after the warm-up call, just before the
/// loop; call finish() right after it. Arms allocation_hook() in between.
class AllocationWindow {
 public:
  AllocationWindow() : start_(allocation_counts()) { arm_allocation_hook(true); }
  /// Sets the counters allocs_per_scan (operator new calls) and heap_allocs_per_scan (every
  /// malloc-family call, operator new included), both averaged over the iterations.
  void finish(benchmark::State& state);

 private:
  AllocationCounts start_;
};

/// Sets points_per_s (a rate over the timed loop), points and the label (the input's name) that
/// the ratio table groups by.
void set_scan_counters(benchmark::State& state, const Input& input, std::size_t points);

/// Loads the input or marks the benchmark skipped ("... not found"); null when skipped.
std::shared_ptr<const Cloud> cloud_or_skip(benchmark::State& state, const Input& input);

/// Registration of the groups (bench_methods.cpp, bench_scaling.cpp).
void register_method_benchmarks();
void register_scaling_benchmarks();

/// planefit_core and planefit_filter at 1 and 2 threads on `input` (bench_methods.cpp).
void register_planefit_benchmarks(const Input& input);

/// The streaming floor: one pass over the points reading x, y, z, summing the range. Registered by
/// both groups, for every input, so each figure has its floor measured in the same run.
void register_floor(const Input& input);

}  // namespace plane_ground::bench
