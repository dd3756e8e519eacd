// Every method on the real scans: the plane-fitting core and its PCL filter (1 and 2 threads), and
// the baselines RANSAC, GPF and R-GPF through their PCL filters, each beside the streaming floor of
// the same scan.
#include <algorithm>
#include <chrono>
#include <numeric>
#include <string>
#include <vector>

#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>

#include "bench_support.h"

namespace plane_ground::bench {
namespace {

void set_ground_fraction(benchmark::State& state, std::size_t ground, std::size_t points) {
  // A sanity figure: a method that found no ground would look fast for the wrong reason.
  state.counters["ground_fraction"] =
      points == 0 ? 0.0 : static_cast<double>(ground) / static_cast<double>(points);
}

/// segment_ground() with a Workspace and a SegmentationResult reused across scans: the core's own
/// cost and its steady-state allocations, without PCL's filter plumbing. Without slope following
/// (planefit_core_no_slopes), the same in the same process: what following costs.
void planefit_core(benchmark::State& state, const Input& input, int threads,
                   bool slope_following = true) {
  const auto points = cloud_or_skip(state, input);
  if (!points) return;
  PlaneFitParams params;
  params.sensor_height_m = input.sensor_height_m;
  params.num_threads = threads;
  params.enable_slope_following = slope_following;
  const PointView view = view_of(*points);
  Workspace workspace;
  SegmentationResult result;
  segment_ground(view, {}, params, workspace, result);  // warm-up: buffers sized, threads started
  AllocationWindow window;
  SegmentationResult::StepTimes total;
  for (auto _ : state) {
    segment_ground(view, {}, params, workspace, result);
    benchmark::DoNotOptimize(result.ground.data());
    benchmark::ClobberMemory();
    const SegmentationResult::StepTimes& t = result.step_ms;
    total.areas_ms += t.areas_ms, total.sort_ms += t.sort_ms, total.prior_ms += t.prior_ms;
    total.fits_ms += t.fits_ms, total.beam_ms += t.beam_ms, total.mount_ms += t.mount_ms;
    total.sample_ms += t.sample_ms;
  }
  window.finish(state);
  // Where the time goes: each step's mean wall time per scan (ms), from the core's own clock.
  const double calls =
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["step_areas_ms"] = total.areas_ms / calls;
  state.counters["step_sort_ms"] = total.sort_ms / calls;
  state.counters["step_prior_ms"] = total.prior_ms / calls;
  state.counters["step_fits_ms"] = total.fits_ms / calls;
  state.counters["step_beam_ms"] = total.beam_ms / calls;
  state.counters["step_mount_ms"] = total.mount_ms / calls;
  state.counters["step_sample_ms"] = total.sample_ms / calls;
  set_scan_counters(state, input, points->size());
  set_ground_fraction(state, std::count(result.ground.begin(), result.ground.end(), 1),
                      points->size());
}

/// Slope following's cost as a ratio that the shared machine's noise does not swamp: each
/// iteration segments the scan with following and without it, back to back in alternating order
/// (each with its own warm Workspace), and the counters give the median over iterations of the
/// pair's time ratio (slope_cost_ratio) and the median time of each (ms).
void planefit_slope_cost(benchmark::State& state, const Input& input, int threads) {
  const auto points = cloud_or_skip(state, input);
  if (!points) return;
  PlaneFitParams with, without;
  with.sensor_height_m = without.sensor_height_m = input.sensor_height_m;
  with.num_threads = without.num_threads = threads;
  without.enable_slope_following = false;
  const PointView view = view_of(*points);
  Workspace with_workspace, without_workspace;
  SegmentationResult with_result, without_result;
  segment_ground(view, {}, with, with_workspace, with_result);
  segment_ground(view, {}, without, without_workspace, without_result);
  using Clock = std::chrono::steady_clock;
  auto timed = [&](const PlaneFitParams& params, Workspace& workspace, SegmentationResult& result) {
    const Clock::time_point start = Clock::now();
    segment_ground(view, {}, params, workspace, result);
    benchmark::DoNotOptimize(result.ground.data());
    benchmark::ClobberMemory();
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  std::vector<double> ratios, with_ms, without_ms;
  bool with_first = true;
  for (auto _ : state) {
    double a, b;
    if (with_first) {
      a = timed(with, with_workspace, with_result);
      b = timed(without, without_workspace, without_result);
    } else {
      b = timed(without, without_workspace, without_result);
      a = timed(with, with_workspace, with_result);
    }
    with_first = !with_first;
    ratios.push_back(a / b), with_ms.push_back(a), without_ms.push_back(b);
  }
  auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["slope_cost_ratio"] = median(ratios);
  state.counters["with_ms"] = median(with_ms);
  state.counters["without_ms"] = median(without_ms);
  set_scan_counters(state, input, points->size());
}

/// A filter as a user calls it: setInputCloud once, then filter(pcl::Indices&) per scan (no
/// setIndices: PCL builds its "fake" indices on the first call and keeps them while the size
/// holds).
template <typename Filter>
void filter_path(benchmark::State& state, const Input& input, Filter& filter) {
  const auto points = cloud_or_skip(state, input);
  if (!points) return;
  filter.setInputCloud(points);
  pcl::Indices kept;
  filter.filter(kept);  // warm-up
  AllocationWindow window;
  for (auto _ : state) {
    filter.filter(kept);
    benchmark::DoNotOptimize(kept.data());
    benchmark::ClobberMemory();
  }
  window.finish(state);
  set_scan_counters(state, input, points->size());
  set_ground_fraction(state, kept.size(), points->size());
}

void planefit_filter(benchmark::State& state, const Input& input, int threads) {
  PlaneFitParams params;
  params.sensor_height_m = input.sensor_height_m;
  params.num_threads = threads;
  PlaneFitGroundFilter<pcl::PointXYZ> filter(params);
  filter_path(state, input, filter);
}

/// Both sides of a scan, as a user gets them: one segment(ground, non_ground) call
/// (planefit_both_sides), or the PCL idiom of two filter() calls with setNegative toggled
/// (planefit_filter_twice), which segments the scan twice.
void planefit_both_sides(benchmark::State& state, const Input& input, bool twice) {
  const auto points = cloud_or_skip(state, input);
  if (!points) return;
  PlaneFitParams params;
  params.sensor_height_m = input.sensor_height_m;
  params.num_threads = 1;
  PlaneFitGroundFilter<pcl::PointXYZ> filter(params);
  filter.setInputCloud(points);
  pcl::Indices ground, non_ground;
  filter.segment(ground, non_ground);  // warm-up
  for (auto _ : state) {
    if (twice) {
      filter.setNegative(false);
      filter.filter(ground);
      filter.setNegative(true);
      filter.filter(non_ground);
    } else {
      filter.segment(ground, non_ground);
    }
    benchmark::DoNotOptimize(ground.data());
    benchmark::DoNotOptimize(non_ground.data());
    benchmark::ClobberMemory();
  }
  set_scan_counters(state, input, points->size());
  set_ground_fraction(state, ground.size(), points->size());
}

void ransac_filter(benchmark::State& state, const Input& input) {
  RansacParams params;
  params.sensor_height_m = input.sensor_height_m;
  RansacGroundFilter<pcl::PointXYZ> filter(params);
  filter_path(state, input, filter);
}

void gpf_filter(benchmark::State& state, const Input& input, bool regionwise) {
  GpfParams params;
  params.sensor_height_m = input.sensor_height_m;
  params.regionwise = regionwise;
  GpfGroundFilter<pcl::PointXYZ> filter(params);
  filter_path(state, input, filter);
}

template <typename Fn>
void add(const std::string& name, Fn&& fn) {
  benchmark::RegisterBenchmark(name.c_str(), std::forward<Fn>(fn))
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();  // OpenMP workers: the main thread's CPU time would undercount
}

}  // namespace

void register_planefit_benchmarks(const Input& input) {
  for (int threads : {1, 2}) {
    const std::string suffix = "/" + input.name + "/threads:" + std::to_string(threads);
    add("planefit_core" + suffix,
        [input, threads](benchmark::State& state) { planefit_core(state, input, threads); });
    add("planefit_core_no_slopes" + suffix,
        [input, threads](benchmark::State& state) { planefit_core(state, input, threads, false); });
    add("planefit_slope_cost" + suffix,
        [input, threads](benchmark::State& state) { planefit_slope_cost(state, input, threads); });
    add("planefit_filter" + suffix,
        [input, threads](benchmark::State& state) { planefit_filter(state, input, threads); });
  }
}

void register_method_benchmarks() {
  for (const Input& input : real_inputs()) {
    register_floor(input);
    register_planefit_benchmarks(input);
    add("planefit_both_sides/" + input.name,
        [input](benchmark::State& state) { planefit_both_sides(state, input, false); });
    add("planefit_filter_twice/" + input.name,
        [input](benchmark::State& state) { planefit_both_sides(state, input, true); });
    add("ransac_filter/" + input.name,
        [input](benchmark::State& state) { ransac_filter(state, input); });
    add("gpf_filter/" + input.name,
        [input](benchmark::State& state) { gpf_filter(state, input, false); });
    add("rgpf_filter/" + input.name,
        [input](benchmark::State& state) { gpf_filter(state, input, true); });
  }
}

}  // namespace plane_ground::bench
