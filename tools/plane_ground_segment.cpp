// plane_ground_segment: segments the ground out of one scan file and writes it labelled.
// See usage() for the options; docs/ARCHITECTURE.md "Tools" for what it is for.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>

#include <plane_ground/eval/bev.h>
#include <plane_ground/eval/metrics.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/io/clouds.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/sensor_presets.h>

#ifdef PLANE_GROUND_HAVE_SIM
#include <plane_ground/sim/simulator.h>
#endif

#include "cli.h"
#include "methods.h"

namespace fs = std::filesystem;
using namespace plane_ground;
using namespace plane_ground::tools;

namespace {

void usage(std::ostream& out) {
  out << "Usage: plane_ground_segment INPUT [options]\n"
         "       plane_ground_segment --demo [options]\n"
         "       plane_ground_segment --simulate SCENARIO [--sensor MODEL] [--seed N] -o OUT.pcd\n"
         "       plane_ground_segment --print-config [--method M] [--sensor-preset NAME]\n"
         "                            [--config P.yaml]\n"
         "       plane_ground_segment --list-presets\n"
         "       plane_ground_segment --simulate-dataset DIR [--frames N] [--frame-time S]\n"
         "                            [--seed N]\n"
         "\n"
         "Segments the ground out of a LiDAR scan. INPUT is a .pcd (ascii, binary or\n"
         "binary_compressed; any fields with x, y, z; organized or not), a .ply or a KITTI .bin.\n"
         "The output keeps every input field and adds `label` (1 ground, 0 non-ground), binary "
         ".pcd.\n"
         "\n"
         "Options:\n"
         "  -o, --output OUT.pcd   labelled cloud (default: <input stem>_labeled.pcd here)\n"
         "  --method M             "
      << method_list()
      << " (default planefit)\n"
         "  --sensor-preset NAME   start from a sensor's parameters (planefit; the baselines take\n"
         "                         its mount height); --config and the options below still win\n"
         "  --list-presets         list the sensor presets, with their figures' sources, and exit\n"
         "  --config P.yaml        parameters of the method (see --print-config)\n"
         "  --print-config         write the method's parameters as YAML to stdout and exit (the\n"
         "                         defaults, or as --config and the options above set them)\n"
         "  --ground G.pcd         also write the ground points alone\n"
         "  --nonground N.pcd      also write the non-ground points alone\n"
         "  --bev B.png            bird's-eye picture: ground, non-ground, area grid, scale bar\n"
         "  --sensor-height H      sensor height above the ground, metres (overrides the config);\n"
         "                         any finite value for planefit (0 or negative for a base_link\n"
         "                         or map frame), > 0 for the baselines\n"
         "  --sensor-pose X Y Z ROLL PITCH YAW\n"
         "                         the sensor's pose in the cloud's frame, metres and degrees\n"
         "                         (planefit; overrides the config and a .pcd VIEWPOINT, which is\n"
         "                         used otherwise)\n"
         "  --mount-estimation M   estimate (default: the scan's ground height and tilt win where\n"
         "                         they contradict the configured ones) or fixed (planefit)\n"
         "  --threads N            OpenMP threads, 0 = all cores (overrides the config)\n"
         "  --label-type T         uint8 (default) or uint32 for the label field\n"
         "  --demo                 segment a built-in synthetic street scan; writes\n"
         "                         demo_labeled.pcd and demo_bev.png here (or -o / --bev)\n"
         "  --simulate SCENARIO    write a simulated scan whose `label` is the simulator's class\n"
         "                         (SemanticKITTI ids) to -o, and print the method's scores on it\n"
         "  --sensor MODEL         sensor model for --simulate (default: the scenario's)\n"
         "  --simulate-dataset DIR write DIR/<sensor>/<scenario>/{velodyne,labels}: every sensor\n"
         "                         preset's simulated sensor at the preset's mount height in\n"
         "                         every scenario (KITTI .bin and SemanticKITTI .label files,\n"
         "                         the simulator's classes), for plane_ground_eval DIR and\n"
         "                         bench/compare_peers.py --data DIR\n"
         "  --frames N             frames per sensor and scenario for --simulate-dataset\n"
         "                         (default 1; Livox frames continue the pattern, 0.1 s each)\n"
         "  --frame-time S         integration time of the Livox patterns' frames for\n"
         "                         --simulate-dataset, seconds in (0, 10] (default 0.1; 1 is\n"
         "                         how Livox users accumulate; spinning sensors ignore it)\n"
         "  --seed N               noise seed for --demo / --simulate (default 1)\n"
         "  -h, --help             this text\n"
         "\n"
         "Prints one line: points in, ground, non-ground, milliseconds of the filter call; for\n"
         "planefit also the ground's height under the sensor and its tilt as the scan shows them.\n"
         "planefit's warnings on the scan (no ground, ground far from the configured height,\n"
         "most areas borrowed their plane, ...) go to stderr, one `warning: ...` line each.\n"
         "Exit status: 0 success, 1 failure (bad file, bad parameters), 2 bad command line.\n";
}

struct Options {
  std::string input;
  std::string output;
  std::string method = "planefit";
  std::string config;
  bool print_config = false;
  bool list_presets = false;
  std::string ground_out, nonground_out, bev_out;
  MethodOverrides overrides;
  io::LabelFieldType label_type = io::LabelFieldType::kUint8;
  bool demo = false;
  std::string simulate, sensor;
  std::string simulate_dataset;
  int frames = 1;
  float frame_time_s = 0.f;  // 0: each sensor model's own
  std::uint64_t seed = 1;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" || a == "--output") {
      o.output = option_value(argc, argv, i);
    } else if (a == "--method") {
      o.method = option_value(argc, argv, i);
      const auto& names = method_names();
      if (std::find(names.begin(), names.end(), o.method) == names.end())
        throw UsageError("--method: unknown method '" + o.method + "' (expected " + method_list() +
                         ")");
    } else if (a == "--config") {
      o.config = option_value(argc, argv, i);
    } else if (a == "--print-config") {
      o.print_config = true;
    } else if (a == "--list-presets") {
      o.list_presets = true;
    } else if (a == "--ground") {
      o.ground_out = option_value(argc, argv, i);
    } else if (a == "--nonground") {
      o.nonground_out = option_value(argc, argv, i);
    } else if (a == "--bev") {
      o.bev_out = option_value(argc, argv, i);
    } else if (parse_override_option(argc, argv, i, o.overrides)) {
      // --sensor-height, --sensor-pose, --mount-estimation, --threads
    } else if (a == "--label-type") {
      const std::string t = option_value(argc, argv, i);
      if (t == "uint8") {
        o.label_type = io::LabelFieldType::kUint8;
      } else if (t == "uint32") {
        o.label_type = io::LabelFieldType::kUint32;
      } else {
        throw UsageError("--label-type: '" + t + "' (expected uint8 or uint32)");
      }
    } else if (a == "--demo") {
      o.demo = true;
    } else if (a == "--simulate") {
      o.simulate = option_value(argc, argv, i);
    } else if (a == "--simulate-dataset") {
      o.simulate_dataset = option_value(argc, argv, i);
    } else if (a == "--frame-time") {
      o.frame_time_s = parse_float(a, option_value(argc, argv, i));
      if (!(o.frame_time_s > 0.f && o.frame_time_s <= 10.f))
        throw UsageError("--frame-time must be in (0, 10] seconds");
    } else if (a == "--frames") {
      o.frames = static_cast<int>(parse_int(a, option_value(argc, argv, i), 1, 100000));
    } else if (a == "--sensor") {
      o.sensor = option_value(argc, argv, i);
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(parse_int(a, option_value(argc, argv, i), 0, 1L << 62));
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      throw UsageError("unknown option '" + a + "'");
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError("one INPUT only (got '" + o.input + "' and '" + a + "')");
    }
  }
  if (o.list_presets) return o;
  if (!o.simulate_dataset.empty()) {
    if (!o.input.empty() || o.demo || !o.simulate.empty() || o.print_config)
      throw UsageError("--simulate-dataset goes alone (with --frames, --frame-time and --seed)");
    return o;
  }
  const int modes = (!o.input.empty()) + o.demo + !o.simulate.empty();
  if (!o.print_config && modes == 0) throw UsageError("no INPUT given (or --demo / --simulate)");
  if (modes > 1) throw UsageError("give one of INPUT, --demo and --simulate");
  if (!o.simulate.empty() && o.output.empty())
    throw UsageError("--simulate needs -o OUT.pcd for the simulated scan");
  if (!o.sensor.empty() && o.simulate.empty()) throw UsageError("--sensor goes with --simulate");
  if (o.frame_time_s > 0.f) throw UsageError("--frame-time goes with --simulate-dataset");
  if ((o.overrides.sensor_pose || o.overrides.mount_estimation) && o.method != "planefit")
    throw UsageError("--sensor-pose and --mount-estimation apply to --method planefit only");
  return o;
}

struct Segmented {
  pcl::Indices ground;
  std::vector<std::uint32_t> labels;  // one per point: 1 ground
  double ms = 0;
  std::optional<ScanDiagnosis> diagnosis;  // planefit's
};

Segmented segment(Method& method, const pcl::PointCloud<pcl::PointXYZ>& xyz) {
  // The filter keeps a shared pointer; the cloud outlives the call, so a non-owning one will do.
  const pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud(&xyz, [](const auto*) {});
  Segmented s;
  method.filter->setInputCloud(cloud);
  const auto start = std::chrono::steady_clock::now();
  method.filter->filter(s.ground);
  s.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  s.labels.assign(xyz.size(), 0u);
  for (const auto i : s.ground) s.labels[static_cast<std::size_t>(i)] = 1u;
  if (const auto* planefit =
          dynamic_cast<const PlaneFitGroundFilter<pcl::PointXYZ>*>(method.filter.get()))
    s.diagnosis = planefit->getDiagnostics();
  return s;
}

// "; ground 1.74 m under the sensor (configured 1.73), tilt 0.6 deg", from planefit's diagnosis.
std::string mount_summary(const ScanDiagnosis& d) {
  char text[200];
  if (!d.estimate_found) {
    std::snprintf(text, sizeof text, "; no ground plane estimated (configured %.2f m)",
                  static_cast<double>(d.configured_height_m));
    return text;
  }
  std::snprintf(
      text, sizeof text, "; ground %.2f m under the sensor (configured %.2f%s), tilt %.1f deg%s%s",
      static_cast<double>(d.estimated_height_m), static_cast<double>(d.configured_height_m),
      d.height_overridden ? ", estimate used" : "", static_cast<double>(d.estimated_tilt_deg),
      d.levelled ? " (levelled)" : "", d.upside_down ? ", sensor upside down" : "");
  return text;
}

pcl::Indices complement(const pcl::Indices& ground, std::size_t n) {
  std::vector<bool> is_ground(n, false);
  for (const auto i : ground) is_ground[static_cast<std::size_t>(i)] = true;
  pcl::Indices rest;
  for (std::size_t i = 0; i < n; ++i)
    if (!is_ground[i]) rest.push_back(static_cast<pcl::index_t>(i));
  return rest;
}

void write_bev(const std::string& path, const Method& method,
               const pcl::PointCloud<pcl::PointXYZ>& xyz,
               const std::vector<std::uint32_t>& labels) {
  std::vector<std::uint8_t> ground(labels.begin(), labels.end());
  eval::BevOptions options;
  options.layout = method.layout;
  eval::write_png(path, eval::render_bev(PointView(&xyz[0].x, xyz.size(), sizeof(pcl::PointXYZ)),
                                         ground, options));
}

// The outputs every mode shares: labelled cloud, ground / non-ground subsets, picture, summary
// line.
void write_outputs(const Options& o, const std::string& name, const std::string& output,
                   const std::string& bev, Method& method, const io::LoadedCloud& cloud,
                   const Segmented& s) {
  if (!output.empty()) {
    // The input's VIEWPOINT (the sensor's pose) goes to every output.
    const Eigen::Vector4f& origin = cloud.xyz.sensor_origin_;
    const Eigen::Quaternionf& orientation = cloud.xyz.sensor_orientation_;
    const pcl::PCLPointCloud2 labelled = io::with_label_field(cloud.fields, s.labels, o.label_type);
    io::write_pcd_binary(output, labelled, origin, orientation);
    if (!o.ground_out.empty())
      io::write_pcd_binary(o.ground_out, io::select_points(labelled, s.ground), origin,
                           orientation);
    if (!o.nonground_out.empty())
      io::write_pcd_binary(o.nonground_out,
                           io::select_points(labelled, complement(s.ground, cloud.xyz.size())),
                           origin, orientation);
  }
  if (!bev.empty()) write_bev(bev, method, cloud.xyz, s.labels);
  std::printf("%s: %zu points in, %zu ground, %zu non-ground, %.2f ms (%s)%s\n", name.c_str(),
              cloud.xyz.size(), s.ground.size(), cloud.xyz.size() - s.ground.size(), s.ms,
              method.name.c_str(), s.diagnosis ? mount_summary(*s.diagnosis).c_str() : "");
  // The filter's own PCL_WARN is silenced (run()): each warning once, here, with its values.
  if (s.diagnosis)
    for (const ScanWarning w : all_scan_warnings())
      if (s.diagnosis->has(w))
        std::fprintf(stderr, "warning: %s\n", warning_message(*s.diagnosis, w).c_str());
}

#ifdef PLANE_GROUND_HAVE_SIM
// A simulated scan as a file would hold it: x, y, z and the simulator's class as `class_field`.
io::LoadedCloud cloud_of(const sim::Scan& scan, const std::string& class_field) {
  io::LoadedCloud cloud;
  cloud.xyz.resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    cloud.xyz[i].x = scan.xyz[3 * i];
    cloud.xyz[i].y = scan.xyz[3 * i + 1];
    cloud.xyz[i].z = scan.xyz[3 * i + 2];
  }
  cloud.xyz.width = scan.width;
  cloud.xyz.height = scan.height;
  cloud.xyz.is_dense = scan.height == 1;
  cloud.fields = io::with_label_field(io::packed_xyz_fields(cloud.xyz), scan.labels,
                                      io::LabelFieldType::kUint32);
  cloud.fields.fields.back().name = class_field;
  return cloud;
}

void print_scores(const io::LoadedCloud& cloud, const sim::Scan& scan, const Segmented& s,
                  float sensor_height_m) {
  std::vector<std::uint8_t> predicted(s.labels.begin(), s.labels.end());
  const eval::Confusion c = eval::score_frame(
      PointView(&cloud.xyz[0].x, cloud.xyz.size(), sizeof(pcl::PointXYZ)), predicted, scan.labels,
      eval::LabelPreset::kSemanticKitti, eval::EvaluationRule::kPatchworkPlusPlus, sensor_height_m);
  std::printf(
      "vs ground truth (patchwork++ rule): precision %.2f  recall %.2f  F1 %.2f  "
      "accuracy %.2f (%%)\n",
      100 * c.precision(), 100 * c.recall(), 100 * c.f1(), 100 * c.accuracy());
}
#endif

#ifdef PLANE_GROUND_HAVE_SIM
// Writes `values` to `path` as raw little-endian bytes (the KITTI formats).
template <typename T>
void write_raw(const fs::path& path, const std::vector<T>& values) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(values.size() * sizeof(T)));
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

// --simulate-dataset: every sensor preset x scenario, `frames` scans each. Scenarios that are
// urban_flat seen by one particular sensor (sparse_vlp16, ouster128_organized) are left out: every
// sensor sees urban_flat here.
int write_simulated_dataset(const Options& o) {
  const fs::path root = o.simulate_dataset;
  std::size_t scans = 0;
  for (const SensorPreset& preset : sensor_presets()) {
    for (const std::string& name : sim::scenario_names()) {
      if (name == "sparse_vlp16" || name == "ouster128_organized") continue;
      sim::Scenario scenario = sim::scenario(name);
      scenario.sensor = sim::sensor_model(preset.name);
      scenario.sensor.organized = false;  // KITTI .bin files hold returns only
      scenario.mount.height_m = preset.params.sensor_height_m;
      if (o.frame_time_s > 0.f && scenario.sensor.pattern != sim::ScanPattern::kSpinning)
        scenario.sensor.frame_time_s = o.frame_time_s;
      const fs::path dir = root / preset.name / name;
      fs::create_directories(dir / "velodyne");
      fs::create_directories(dir / "labels");
      for (int frame = 0; frame < o.frames; ++frame) {
        // Spinning sensors: another noise seed per frame; patterns: the next stretch of the
        // pattern.
        scenario.sensor.frame_start_s = frame * static_cast<double>(scenario.sensor.frame_time_s);
        const sim::Scan scan = sim::simulate(scenario, o.seed + static_cast<std::uint64_t>(frame));
        std::vector<float> xyzi(4 * scan.size());
        for (std::size_t i = 0; i < scan.size(); ++i) {
          for (int k = 0; k < 3; ++k) xyzi[4 * i + k] = scan.xyz[3 * i + k];
          xyzi[4 * i + 3] = 0.f;  // no intensity
        }
        char stem[16];
        std::snprintf(stem, sizeof stem, "%06d", frame);
        write_raw(dir / "velodyne" / (std::string(stem) + ".bin"), xyzi);
        write_raw(dir / "labels" / (std::string(stem) + ".label"), scan.labels);
        ++scans;
      }
    }
  }
  std::printf("%zu scans in %zu sensors' folders under %s\n", scans, sensor_presets().size(),
              root.string().c_str());
  return 0;
}
#endif

int run(const Options& o) {
  if (o.list_presets) {
    std::cout << preset_listing();
    return 0;
  }
  if (!o.simulate_dataset.empty()) {
#ifdef PLANE_GROUND_HAVE_SIM
    return write_simulated_dataset(o);
#else
    std::cerr << "plane_ground_segment: built without the simulator; --simulate-dataset is "
                 "unavailable\n";
    return 1;
#endif
  }
  // The filter reports its scan warnings through PCL_WARN too; this tool prints them itself
  // (write_outputs), once each. (run_tool() lowers the verbosity already; this says why here.)
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const std::string yaml = o.config.empty() ? std::string() : io::read_text_file(o.config);
  MethodOverrides overrides = o.overrides;
  Method method = make_method(o.method, yaml, o.config, overrides);
  if (o.print_config) {
    std::cout << method.params_yaml;
    return 0;
  }

  if (o.demo || !o.simulate.empty()) {
#ifdef PLANE_GROUND_HAVE_SIM
    sim::Scenario scenario = sim::scenario(o.demo ? "urban_flat" : o.simulate);
    if (!o.sensor.empty()) scenario.sensor = sim::sensor_model(o.sensor);
    // The simulator knows the mount: the method starts from the true height (config and
    // --sensor-height still win).
    overrides.default_sensor_height_m = scenario.mount.height_m;
    method = make_method(o.method, yaml, o.config, overrides);
    const sim::Scan scan = sim::simulate(scenario, o.seed);
    const io::LoadedCloud cloud = cloud_of(scan, o.demo ? "class" : "label");
    const Segmented s = segment(method, cloud.xyz);
    if (o.demo) {
      const std::string output = o.output.empty() ? "demo_labeled.pcd" : o.output;
      const std::string bev = o.bev_out.empty() ? "demo_bev.png" : o.bev_out;
      write_outputs(o, "demo (" + scenario.name + ")", output, bev, method, cloud, s);
      std::printf("wrote %s and %s\n", output.c_str(), bev.c_str());
    } else {
      io::write_pcd_binary(o.output, cloud.fields);
      write_outputs(o, "simulated " + scenario.name + " (" + scenario.sensor.name + ")", "",
                    o.bev_out, method, cloud, s);
      std::printf("wrote %s (label = simulator class)\n", o.output.c_str());
    }
    print_scores(cloud, scan, s, method.sensor_height_m);
    return 0;
#else
    std::cerr << "plane_ground_segment: built without the simulator (plane_ground_sim), so "
                 "--demo and --simulate are unavailable\n";
    return 1;
#endif
  }

  const io::LoadedCloud cloud = io::read_cloud(o.input);
  const Segmented s = segment(method, cloud.xyz);
  const std::string output =
      o.output.empty() ? fs::path(o.input).stem().string() + "_labeled.pcd" : o.output;
  write_outputs(o, o.input, output, o.bev_out, method, cloud, s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return plane_ground::tools::run_tool(
      "plane_ground_segment", argc, argv, [](std::ostream& out) { usage(out); },
      [](int c, char** v) { return parse(c, v); },
      [](const auto& options) { return run(options); });
}
