// plane_ground_bench: Google Benchmark timings of every ground segmentation method.
//
// How to run (Release build; the machine is shared and noisy, so compare only within one run):
//   cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && ninja -C build plane_ground_bench
//   build/bin/plane_ground_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   build/bin/plane_ground_bench --benchmark_filter='kitti00'      # one input only
// The real scans are read from $PLANE_GROUND_DATA_DIR (default: the folder configured at build
// time, ../shared/data beside the source tree); a benchmark whose scan is absent is skipped with
// "... not found". Simulated scans (sim_30k ... sim_2M, urban_flat seen by an hdl64 with more
// azimuth steps, seed 1) need no data.
//
// How to read it: names are method/input[/threads:N]. floor/<input> is one streaming pass over the
// same points (read x, y, z, sum the ranges): the least any method could cost on that scan. After
// the usual output, a table gives each benchmark's time per scan, points per second and its ratio
// to the floor of the same input measured in the same run ("x floor"): quote ratios, not absolute
// milliseconds, when comparing runs. allocs_per_scan counts operator new calls per scan after a
// warm-up call (steady state: the design target is 0); heap_allocs_per_scan counts every malloc-
// family call (C code, Eigen, PCL, libgomp included). To find where a steady-state allocation comes
// from: gdb --args build/bin/plane_ground_bench --benchmark_filter=... , then
// `break plane_ground::bench::allocation_hook` and `bt` (the hook fires only inside timed loops).
// planefit_core is segment_ground() with a reused Workspace; *_filter is the PCL filter as a user
// calls it (setInputCloud once, filter(pcl::Indices&) per scan). ground_fraction is a sanity check.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench_support.h"

namespace {

/// The console output, then the ratio table (only for the console format: JSON and CSV output stay
/// machine-readable).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  explicit RatioReporter(OutputOptions options) : ConsoleReporter(options) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = run.run_name.str();
      if (run.run_type == Run::RT_Aggregate) {
        if (run.aggregate_name == "median") {
          Entry& e = entry(name);
          e.median = run;
          e.has_median = true;
        }
      } else {
        entry(name).iterations.push_back(run);
      }
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::map<std::string, double> floor_ms;  // by input label
    for (const Entry& e : entries_) {
      const Run& run = e.representative();
      if (e.name.rfind("floor/", 0) == 0) floor_ms[run.report_label] = milliseconds(run);
    }
    std::ostream& out = GetOutputStream();
    char line[256];
    std::snprintf(line, sizeof line, "\n%-44s %9s %10s %10s %9s %8s %8s %7s\n", "benchmark",
                  "points", "ms/scan", "Mpoints/s", "x floor", "allocs", "heap", "ground");
    out << line;
    for (const Entry& e : entries_) {
      const Run& run = e.representative();
      const double ms = milliseconds(run);
      const auto floor = floor_ms.find(run.report_label);
      const double ratio = floor == floor_ms.end() || floor->second <= 0 ? 0 : ms / floor->second;
      std::snprintf(line, sizeof line, "%-44s %9.0f %10.3f %10.1f %9.1f %8.1f %8.1f %6.1f%%\n",
                    display_name(e.name).c_str(), counter(run, "points"), ms,
                    counter(run, "points_per_s") / 1e6, ratio, counter(run, "allocs_per_scan"),
                    counter(run, "heap_allocs_per_scan"), 100.0 * counter(run, "ground_fraction"));
      out << line;
    }
    out << "(ms/scan: median over repetitions when there are several; x floor: ratio to "
           "floor/<same input> of this run)\n";
    // Where the time goes in the plane-fitting core (its own per-step clock).
    bool header = false;
    for (const Entry& e : entries_) {
      const Run& run = e.representative();
      if (run.counters.find("step_fits_ms") == run.counters.end()) continue;
      if (!header) {
        std::snprintf(line, sizeof line, "\n%-44s %7s %7s %7s %7s %7s %7s %14s   (ms per scan)\n",
                      "planefit_core steps", "sample", "mount", "areas", "sort", "beam", "prior",
                      "fit+classify");
        out << line;
        header = true;
      }
      std::snprintf(line, sizeof line, "%-44s %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f %14.3f\n",
                    display_name(e.name).c_str(), counter(run, "step_sample_ms"),
                    counter(run, "step_mount_ms"), counter(run, "step_areas_ms"),
                    counter(run, "step_sort_ms"), counter(run, "step_beam_ms"),
                    counter(run, "step_prior_ms"), counter(run, "step_fits_ms"));
      out << line;
    }
  }

 private:
  struct Entry {
    std::string name;
    std::vector<Run> iterations;
    bool has_median = false;
    Run median;
    const Run& representative() const {
      if (has_median) return median;
      // No aggregates (a single repetition, or aggregates not computed): the median repetition.
      std::vector<const Run*> sorted;
      for (const Run& r : iterations) sorted.push_back(&r);
      std::sort(sorted.begin(), sorted.end(), [](const Run* a, const Run* b) {
        return a->GetAdjustedRealTime() < b->GetAdjustedRealTime();
      });
      return *sorted[sorted.size() / 2];
    }
  };

  Entry& entry(const std::string& name) {
    for (Entry& e : entries_)
      if (e.name == name) return e;
    entries_.push_back(Entry{name, {}, false, Run{}});
    return entries_.back();
  }

  // Every benchmark uses real time: the suffix says nothing in the table.
  static std::string display_name(std::string name) {
    const std::string suffix = "/real_time";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      name.erase(name.size() - suffix.size());
    return name;
  }

  static double milliseconds(const Run& run) {
    return run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit) * 1e3;
  }
  static double counter(const Run& run, const char* key) {
    const auto found = run.counters.find(key);
    return found == run.counters.end() ? 0.0 : found->second.value;
  }

  std::vector<Entry> entries_;  // in the order the benchmarks ran
};

// The value of --NAME=VALUE in argv, or `fallback`. Read before benchmark::Initialize consumes the
// flags, because a custom display reporter does not see them.
std::string flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  std::string value = fallback;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], prefix.c_str(), prefix.size()) == 0) value = argv[i] + prefix.size();
  return value;
}

// The console options Google Benchmark's own reporter would use for these flags.
benchmark::ConsoleReporter::OutputOptions console_options(int argc, char** argv) {
  const std::string color = flag(argc, argv, "benchmark_color", "auto");
  const bool use_color =
      color == "auto" ? isatty(STDOUT_FILENO) != 0 : (color == "true" || color == "yes");
  const std::string tabular = flag(argc, argv, "benchmark_counters_tabular", "false");
  int options = benchmark::ConsoleReporter::OO_None;
  if (use_color) options |= benchmark::ConsoleReporter::OO_Color;
  if (tabular == "true" || tabular == "yes") options |= benchmark::ConsoleReporter::OO_Tabular;
  return static_cast<benchmark::ConsoleReporter::OutputOptions>(options);
}

}  // namespace

int main(int argc, char** argv) {
  plane_ground::bench::register_method_benchmarks();
  plane_ground::bench::register_scaling_benchmarks();
  const bool console = flag(argc, argv, "benchmark_format", "console") == "console";
  const auto options = console_options(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (console) {
    RatioReporter reporter(options);
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
