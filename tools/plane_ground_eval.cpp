// plane_ground_eval: scores ground segmentation methods on labelled LiDAR sequences, the way the
// paper's Table 1 reports them (per-frame metrics, mean over a sequence's frames). See usage().
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <pcl/console/print.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/eval/perturb.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/io/scans.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/sensor_presets.h>

#include "cli.h"
#include "methods.h"

namespace fs = std::filesystem;
using namespace plane_ground;
using namespace plane_ground::tools;

namespace {

// "none, height-1.0, ...": the standard suite's names, lines broken before `width` characters and
// continued after `indent` spaces (usage text).
std::string perturbation_list(std::size_t first_line_used = 0, std::size_t indent = 0,
                              std::size_t width = 1000) {
  std::string list;
  std::size_t column = first_line_used;
  const auto& suite = eval::standard_perturbations();
  for (std::size_t k = 0; k < suite.size(); ++k) {
    const std::string item = suite[k].name + (k + 1 < suite.size() ? "," : "");
    if (k > 0 && column + 1 + item.size() > width) {
      list += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (k > 0) {
      list += ' ';
      ++column;
    }
    list += item;
    column += item.size();
  }
  return list;
}

void usage(std::ostream& out) {
  out << "Usage: plane_ground_eval ROOT [options]\n"
         "       plane_ground_eval --merge A.json B.json ... [--json OUT.json] [--csv OUT.csv]\n"
         "\n"
         "Scores ground segmentation on labelled scans. ROOT is searched for sequences laid out "
         "as\n"
         "  ROOT/<preset>/<sequence>/{velodyne,labels}   (preset: semantickitti, nuscenes, "
         "rellis3d)\n"
         "  ROOT/sequences/NN/{velodyne,labels}          (SemanticKITTI layout)\n"
         "  ROOT/<sequence>/{velodyne,labels}            (ROOT named after its preset)\n"
         "or ROOT is one sequence folder itself. velodyne/*.bin are KITTI scans, labels/*.label "
         "one\n"
         "label per point. A frame without a label file is skipped with a warning.\n"
         "\n"
         "Options:\n"
         "  --method M           "
      << method_list()
      << "|all (default planefit)\n"
         "  --labels P           auto (default: from the folder "
         "names)|semantickitti|nuscenes|rellis3d\n"
         "  --rule R             patchwork++ (default)|patchwork\n"
         "  --config P.yaml      parameters of the method (one method only; see\n"
         "                       plane_ground_segment --print-config)\n"
         "  --sensor-preset NAME start planefit from a sensor's parameters (the baselines take "
         "its\n"
         "                       mount height; see plane_ground_segment --list-presets)\n"
         "  --sensor-height H    metres; default per preset (1.73, 1.84, 1.3) unless the config\n"
         "                       sets it; any finite value for planefit, > 0 for the baselines\n"
         "  --sensor-pose X Y Z ROLL PITCH YAW\n"
         "                       the sensor's pose in the clouds' frame, metres and degrees\n"
         "                       (planefit)\n"
         "  --mount-estimation M estimate (default) or fixed: whether planefit's per-scan\n"
         "                       estimate of the ground's height and tilt may override the\n"
         "                       configured ones\n"
         "  --perturb LIST       score every sequence once per mount perturbation, LIST being\n"
         "                       comma-separated names or 'all': each case changes the height the\n"
         "                       method is told (replacing the config's) and the points. Cases:\n"
         "                       "
      << perturbation_list(23, 23, 95)
      << "\n"
         "  --threads N          OpenMP threads of the filters, 0 = all cores (default: the "
         "config's)\n"
         "  --shard I/N          only frames I, I+N, I+2N, ... of each sequence (sorted by name)\n"
         "  --errors             after the table, where each method's errors lie: false ground "
         "and\n"
         "                       missed ground by class, range band and height above the local\n"
         "                       plane (planefit: its area's plane; the baselines: none)\n"
         "  --json OUT.json      results as JSON (with sums, so shards merge exactly)\n"
         "  --csv OUT.csv        results as CSV\n"
         "  --merge A.json ...   combine shard JSONs into the figures of a single run\n"
         "  -h, --help           this text\n"
         "\n"
         "Table columns (percent, the paper's order): precision, F1, recall, accuracy; ms/frame "
         "and Hz\n"
         "time the filter call only; --perturb adds a case column. Points at exactly (0, 0, 0)\n"
         "are padding and are dropped (before a perturbation). After the table, one line per\n"
         "sequence, method and case counts the frames with no predicted ground and the frames\n"
         "that raised each of planefit's scan warnings (no_ground, height_far_from_configured,\n"
         "...); the JSON and CSV hold the counts too.\n"
         "Exit status: 0 success, 1 failure (bad or mismatched file), 2 bad command line.\n";
}

struct Options {
  std::string root;
  std::vector<std::string> methods{"planefit"};
  std::string labels = "auto";
  eval::EvaluationRule rule = eval::EvaluationRule::kPatchworkPlusPlus;
  std::string config;
  MethodOverrides overrides;  // --sensor-height, --sensor-pose, --mount-estimation,
                              // --sensor-preset, --threads
  std::vector<const eval::Perturbation*> perturbations;  // --perturb, in the suite's order
  std::size_t shard_index = 0, shard_count = 1;
  std::string json, csv;
  std::vector<std::string> merge;
  bool errors = false;  // --errors: the breakdown of false and missed ground
};

// --perturb LIST: names of the standard suite, comma-separated, or "all"; the suite's order,
// each once.
std::vector<const eval::Perturbation*> parse_perturbations(const std::string& list) {
  std::set<std::string> wanted;
  if (list != "all") {
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      const std::string name = list.substr(start, comma - start);
      if (name.empty()) throw UsageError("--perturb: empty name in '" + list + "'");
      try {
        eval::find_perturbation(name);
      } catch (const std::invalid_argument&) {
        throw UsageError("--perturb: unknown case '" + name +
                         "' (expected all or a comma-separated list of: " + perturbation_list() +
                         ")");
      }
      wanted.insert(name);
      start = comma + 1;
    }
  }
  std::vector<const eval::Perturbation*> cases;
  for (const eval::Perturbation& p : eval::standard_perturbations())
    if (list == "all" || wanted.count(p.name)) cases.push_back(&p);
  return cases;
}

Options parse(int argc, char** argv) {
  Options o;
  bool merging = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--method") {
      const std::string m = option_value(argc, argv, i);
      if (m == "all") {
        o.methods = method_names();
      } else if (std::find(method_names().begin(), method_names().end(), m) !=
                 method_names().end()) {
        o.methods = {m};
      } else {
        throw UsageError("--method: unknown method '" + m + "' (expected " + method_list() +
                         "|all)");
      }
    } else if (a == "--labels") {
      o.labels = option_value(argc, argv, i);
      if (o.labels != "auto") {
        try {
          eval::parse_label_preset(o.labels);
        } catch (const std::invalid_argument& e) {
          throw UsageError(std::string("--labels: ") + e.what());
        }
      }
    } else if (a == "--rule") {
      try {
        o.rule = eval::parse_rule(option_value(argc, argv, i));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--rule: ") + e.what());
      }
    } else if (a == "--config") {
      o.config = option_value(argc, argv, i);
    } else if (parse_override_option(argc, argv, i, o.overrides)) {
      // --sensor-height, --sensor-pose, --mount-estimation, --threads
    } else if (a == "--perturb") {
      o.perturbations = parse_perturbations(option_value(argc, argv, i));
    } else if (a == "--shard") {
      const std::string s = option_value(argc, argv, i);
      const auto slash = s.find('/');
      if (slash == std::string::npos) throw UsageError("--shard: expected I/N, got '" + s + "'");
      o.shard_count =
          static_cast<std::size_t>(parse_int("--shard N", s.substr(slash + 1), 1, 1000000));
      o.shard_index = static_cast<std::size_t>(
          parse_int("--shard I", s.substr(0, slash), 0, static_cast<long>(o.shard_count) - 1));
    } else if (a == "--errors") {
      o.errors = true;
    } else if (a == "--json") {
      o.json = option_value(argc, argv, i);
    } else if (a == "--csv") {
      o.csv = option_value(argc, argv, i);
    } else if (a == "--merge") {
      merging = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (merging) {
      o.merge.push_back(a);
    } else if (o.root.empty()) {
      o.root = a;
    } else {
      throw UsageError("one ROOT only (got '" + o.root + "' and '" + a + "')");
    }
  }
  if (merging && o.merge.empty()) throw UsageError("--merge needs at least one JSON file");
  if (merging && !o.root.empty()) throw UsageError("give either ROOT or --merge, not both");
  if (merging && o.errors)
    throw UsageError("--errors breaks a run's own frames down: the shard JSONs do not keep it");
  if (!merging && o.root.empty()) throw UsageError("no ROOT given");
  if (!o.config.empty() && o.methods.size() > 1)
    throw UsageError("--config holds one method's parameters: use it with a single --method");
  if ((o.overrides.sensor_pose || o.overrides.mount_estimation) &&
      std::find(o.methods.begin(), o.methods.end(), "planefit") == o.methods.end())
    throw UsageError("--sensor-pose and --mount-estimation apply to planefit only");
  if (merging && !o.perturbations.empty())
    throw UsageError("--perturb scores scans; --merge keeps the cases of its files apart");
  return o;
}

// ---------------------------------------------------------------------------------------------
// Finding sequences.
struct Sequence {
  std::string name;  // "<preset>/<folder>", as the JSON reports it
  fs::path dir;
  eval::LabelPreset preset;
  /// Set for a folder of a sensor preset (plane_ground_segment --simulate-dataset's
  /// <sensor>/<scenario>): its methods run with that preset unless --sensor-preset says otherwise.
  std::optional<std::string> sensor_preset;
};

// A folder named after a sensor preset (sensor_presets.h).
bool is_sensor_preset_name(const std::string& name) {
  const std::vector<std::string> names = sensor_preset_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool is_sequence_dir(const fs::path& dir) {
  return fs::is_directory(dir / "velodyne");
}

std::optional<eval::LabelPreset> preset_named(const std::string& name) {
  try {
    return eval::parse_label_preset(name);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::vector<fs::path> sorted_subdirs(const fs::path& dir) {
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory()) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<Sequence> find_sequences(const fs::path& root_in, const std::string& labels) {
  const fs::path root = fs::absolute(root_in).lexically_normal();
  const fs::path root_clean = root.filename().empty() ? root.parent_path() : root;
  if (!fs::is_directory(root_clean))
    throw std::runtime_error(root_in.string() + ": no such folder");
  const std::optional<eval::LabelPreset> forced =
      labels == "auto" ? std::nullopt
                       : std::optional<eval::LabelPreset>(eval::parse_label_preset(labels));
  // Sequences named after the preset folder they sit in; `fallback` when the folder says nothing.
  auto preset_for =
      [&](const fs::path& folder,
          std::optional<eval::LabelPreset> fallback) -> std::optional<eval::LabelPreset> {
    if (forced) return forced;
    if (auto p = preset_named(folder.filename().string())) return p;
    return fallback;
  };
  std::vector<Sequence> found;
  auto add = [&](const fs::path& dir, eval::LabelPreset preset) {
    found.push_back(
        {std::string(to_string(preset)) + "/" + dir.filename().string(), dir, preset, {}});
  };
  // A simulated dataset's scenario folder, under its sensor's folder: the simulator's SemanticKITTI
  // classes, and that sensor's preset.
  auto add_simulated = [&](const fs::path& dir) {
    const std::string sensor = dir.parent_path().filename().string();
    found.push_back({sensor + "/" + dir.filename().string(), dir,
                     forced.value_or(eval::LabelPreset::kSemanticKitti), sensor});
  };
  auto add_sensor_folder = [&](const fs::path& sensor_dir) {
    for (const fs::path& d : sorted_subdirs(sensor_dir))
      if (is_sequence_dir(d)) add_simulated(d);
  };
  auto add_children = [&](const fs::path& parent, eval::LabelPreset preset) {
    for (const fs::path& d : sorted_subdirs(parent))
      if (is_sequence_dir(d)) add(d, preset);
  };

  if (is_sequence_dir(root_clean) && is_sensor_preset_name(root_clean.parent_path().filename())) {
    add_simulated(root_clean);  // ROOT is one scenario of a sensor's folder
    return found;
  }
  if (is_sensor_preset_name(root_clean.filename())) {
    add_sensor_folder(root_clean);  // ROOT is one sensor's folder
  }
  if (is_sequence_dir(root_clean)) {
    // ROOT is a sequence: its parent names the preset (or "sequences" of SemanticKITTI).
    const fs::path parent = root_clean.parent_path();
    std::optional<eval::LabelPreset> p = preset_for(parent, std::nullopt);
    if (!p && parent.filename() == "sequences") p = eval::LabelPreset::kSemanticKitti;
    if (!p)
      throw std::runtime_error(root_in.string() +
                               ": cannot tell its label preset from the folder names; pass "
                               "--labels semantickitti|nuscenes|rellis3d");
    add(root_clean, *p);
    return found;
  }
  if (fs::is_directory(root_clean / "sequences")) {
    add_children(root_clean / "sequences",
                 preset_for(root_clean, eval::LabelPreset::kSemanticKitti).value());
  }
  if (auto p = preset_for(root_clean, std::nullopt); p && !forced) {
    add_children(root_clean, *p);  // ROOT is a preset folder
  }
  for (const fs::path& d : sorted_subdirs(root_clean)) {
    if (d.filename() == "sequences") continue;
    if (is_sensor_preset_name(d.filename())) {
      add_sensor_folder(d);
      continue;
    }
    // Only folders named after a preset (with --labels, after that preset): unlabeled/ and the
    // like hold nothing the evaluator can score.
    const std::optional<eval::LabelPreset> p = preset_named(d.filename().string());
    if (!p || (forced && *p != *forced)) continue;
    if (fs::is_directory(d / "sequences")) add_children(d / "sequences", *p);
    add_children(d, *p);
  }
  if (forced) {
    // With an explicit preset, sequences directly under ROOT count too.
    add_children(root_clean, *forced);
  }
  // A folder reached two ways (explicit preset) is scored once.
  std::set<fs::path> seen;
  std::vector<Sequence> unique;
  for (Sequence& s : found)
    if (seen.insert(s.dir).second) unique.push_back(std::move(s));
  std::sort(unique.begin(), unique.end(),
            [](const Sequence& a, const Sequence& b) { return a.name < b.name; });
  if (unique.empty())
    throw std::runtime_error(root_in.string() +
                             ": no sequences found (expected <preset>/<sequence>/velodyne, "
                             "sequences/NN/velodyne or a sequence folder)");
  return unique;
}

// ---------------------------------------------------------------------------------------------
// Results: MeanMetrics keeps sums, so shards add up to exactly what one run computes.
struct Result {
  std::string sequence, method;
  std::string perturbation;  // the --perturb case ("" without --perturb)
  eval::MeanMetrics metrics;
  double ms_sum = 0, points_sum = 0;
  float sensor_height_m = 0.f;       // the height the method was told (m)
  std::size_t no_ground_frames = 0;  // frames with no point predicted ground
  // Frames whose planefit ScanDiagnosis raised each warning (all_scan_warnings() order); empty for
  // the baselines, which have no diagnosis.
  std::vector<std::size_t> warning_frames;
  eval::ErrorBreakdown errors;  // with --errors (not written to JSON: a run's, not a shard's)
  eval::LabelPreset label_preset = eval::LabelPreset::kSemanticKitti;  // the sequence's classes

  bool has_counts() const {
    return no_ground_frames > 0 || std::any_of(warning_frames.begin(), warning_frames.end(),
                                               [](std::size_t n) { return n > 0; });
  }

  double ms_per_frame() const { return metrics.frames ? ms_sum / metrics.frames : 0.0; }
  double points_per_frame() const { return metrics.frames ? points_sum / metrics.frames : 0.0; }
};

// Each point's signed height above the plane of its area (m), in the frame the planes are in
// (the filter's working frame); NaN for a point outside the area grid.
void heights_above_planes(const PlaneFitGroundFilter<pcl::PointXYZ>& filter,
                          const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<float>& out) {
  const SegmentationResult& r = filter.getResult();
  const AreaGrid& grid = filter.getAreaGrid();
  out.assign(cloud.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f p =
        r.working_rotation * cloud[i].getVector3fMap() + r.working_translation;
    const std::uint32_t area = grid.area_of(p.x(), p.y());
    if (area < r.planes.size() && r.planes[area].usable())
      out[i] = r.planes[area].signed_distance(p.x(), p.y(), p.z());
  }
}

// The --errors breakdown of one result: the false ground and the missed ground, each by class (the
// largest first, up to 8), by range band and by height above the local plane.
void print_errors(const Result& r) {
  const eval::ErrorBreakdown& e = r.errors;
  const eval::LabelPreset preset = r.label_preset;
  std::printf("\nerrors: %s %s%s%s\n", r.sequence.c_str(), r.method.c_str(),
              r.perturbation.empty() ? "" : " ", r.perturbation.c_str());
  auto band = [](const std::vector<float>& edges, std::size_t b) {
    char text[48];
    if (b + 1 >= edges.size())
      std::snprintf(text, sizeof text, "no plane");
    else if (std::isinf(edges[b]))
      std::snprintf(text, sizeof text, "< %g", static_cast<double>(edges[b + 1]));
    else if (std::isinf(edges[b + 1]))
      std::snprintf(text, sizeof text, ">= %g", static_cast<double>(edges[b]));
    else
      std::snprintf(text, sizeof text, "%g..%g", static_cast<double>(edges[b]),
                    static_cast<double>(edges[b + 1]));
    return std::string(text);
  };
  auto side = [&](const char* what, std::uint64_t total,
                  const std::map<std::uint32_t, std::uint64_t>& by_class,
                  const std::vector<std::uint64_t>& by_range,
                  const std::vector<std::uint64_t>& by_height) {
    std::printf("  %s: %llu points\n", what, static_cast<unsigned long long>(total));
    if (total == 0) return;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> classes;
    for (const auto& [label, count] : by_class) classes.emplace_back(count, label);
    std::sort(classes.begin(), classes.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    std::printf("    by class:");
    for (std::size_t k = 0; k < classes.size() && k < 8; ++k)
      std::printf(" %s %llu%s", eval::class_name(classes[k].second, preset).c_str(),
                  static_cast<unsigned long long>(classes[k].first),
                  k + 1 < std::min<std::size_t>(classes.size(), 8) ? "," : "");
    std::printf("\n    by range (m):");
    for (std::size_t b = 0; b < by_range.size(); ++b)
      std::printf(" %s %llu%s", band(eval::ErrorBreakdown::range_edges(), b).c_str(),
                  static_cast<unsigned long long>(by_range[b]), b + 1 < by_range.size() ? "," : "");
    std::printf("\n    by height above the local plane (m):");
    for (std::size_t b = 0; b < by_height.size(); ++b)
      if (by_height[b] > 0)
        std::printf(" %s %llu;", band(eval::ErrorBreakdown::height_edges(), b).c_str(),
                    static_cast<unsigned long long>(by_height[b]));
    std::printf("\n");
  };
  side("false ground", e.false_ground, e.false_ground_by_class, e.false_ground_by_range,
       e.false_ground_by_height);
  side("missed ground", e.missed, e.missed_by_class, e.missed_by_range, e.missed_by_height);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", std::isfinite(v) ? v : 0.0);
  return buffer;
}

void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << text;
    if (!out.flush()) throw std::runtime_error(path + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot move into place (" + ec.message() + ")");
}

void write_json(const std::string& path, eval::EvaluationRule rule,
                const std::vector<Result>& results) {
  std::ostringstream out;
  out << "{\"rule\": " << json_string(to_string(rule)) << ", \"results\": [";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    const eval::MeanMetrics& m = r.metrics;
    out << (i ? ",\n  " : "\n  ") << "{\"sequence\": " << json_string(r.sequence)
        << ", \"method\": " << json_string(r.method)
        << ", \"perturbation\": " << json_string(r.perturbation) << ", \"frames\": " << m.frames
        << ", \"points_per_frame\": " << number(r.points_per_frame())
        << ", \"precision\": " << number(m.precision()) << ", \"recall\": " << number(m.recall())
        << ", \"f1\": " << number(m.f1()) << ", \"accuracy\": " << number(m.accuracy())
        << ", \"ms_per_frame\": " << number(r.ms_per_frame())
        << ", \"sensor_height_m\": " << number(r.sensor_height_m)
        << ", \"precision_sum\": " << number(m.precision_sum)
        << ", \"recall_sum\": " << number(m.recall_sum) << ", \"f1_sum\": " << number(m.f1_sum)
        << ", \"accuracy_sum\": " << number(m.accuracy_sum) << ", \"ms_sum\": " << number(r.ms_sum)
        << ", \"points_sum\": " << number(r.points_sum)
        << ", \"no_ground_frames\": " << r.no_ground_frames << ", \"warning_frames\": {";
    for (std::size_t k = 0; k < r.warning_frames.size(); ++k)
      out << (k ? ", " : "") << json_string(to_string(all_scan_warnings()[k])) << ": "
          << r.warning_frames[k];
    out << "}}";
  }
  out << "\n]}\n";
  write_text(path, out.str());
}

void write_csv(const std::string& path, eval::EvaluationRule rule,
               const std::vector<Result>& results) {
  std::ostringstream out;
  out << "rule,sequence,method,perturbation,frames,points_per_frame,precision,recall,f1,accuracy,"
         "ms_per_frame,sensor_height_m,precision_sum,recall_sum,f1_sum,accuracy_sum,ms_sum,"
         "points_sum,no_ground_frames";
  // One column per warning: frames that raised it (empty for the baselines: no diagnosis).
  for (const ScanWarning w : all_scan_warnings()) out << ",warning_" << to_string(w) << "_frames";
  out << '\n';
  for (const Result& r : results) {
    const eval::MeanMetrics& m = r.metrics;
    out << to_string(rule) << ',' << r.sequence << ',' << r.method << ',' << r.perturbation << ','
        << m.frames << ',' << number(r.points_per_frame()) << ',' << number(m.precision()) << ','
        << number(m.recall()) << ',' << number(m.f1()) << ',' << number(m.accuracy()) << ','
        << number(r.ms_per_frame()) << ',' << number(r.sensor_height_m) << ','
        << number(m.precision_sum) << ',' << number(m.recall_sum) << ',' << number(m.f1_sum) << ','
        << number(m.accuracy_sum) << ',' << number(r.ms_sum) << ',' << number(r.points_sum) << ','
        << r.no_ground_frames;
    for (std::size_t k = 0; k < all_scan_warnings().size(); ++k) {
      out << ',';
      if (k < r.warning_frames.size()) out << r.warning_frames[k];
    }
    out << '\n';
  }
  write_text(path, out.str());
}

void print_table(eval::EvaluationRule rule, const std::vector<Result>& results) {
  // A case column when any result is of a perturbation (--perturb, or merged files of one).
  const bool cases = std::any_of(results.begin(), results.end(),
                                 [](const Result& r) { return !r.perturbation.empty(); });
  std::printf("rule: %s\n", to_string(rule));
  std::printf("%-26s %-9s ", "sequence", "method");
  if (cases) std::printf("%-17s ", "case");
  std::printf("%6s %9s %7s %7s %8s %9s %8s\n", "frames", "precision", "F1", "recall", "accuracy",
              "ms/frame", "Hz");
  for (const Result& r : results) {
    const eval::MeanMetrics& m = r.metrics;
    const double ms = r.ms_per_frame();
    std::printf("%-26s %-9s ", r.sequence.c_str(), r.method.c_str());
    if (cases) std::printf("%-17s ", r.perturbation.c_str());
    std::printf("%6zu %9.2f %7.2f %7.2f %8.2f %9.2f %8.1f\n", m.frames, 100 * m.precision(),
                100 * m.f1(), 100 * m.recall(), 100 * m.accuracy(), ms, ms > 0 ? 1000.0 / ms : 0.0);
  }
  // Frames without ground and planefit's scan warnings, counted (never printed per frame).
  for (const Result& r : results) {
    if (!r.has_counts()) continue;
    std::string line = r.sequence + " " + r.method;
    if (!r.perturbation.empty()) line += " " + r.perturbation;
    line += ": " + std::to_string(r.no_ground_frames) + " of " + std::to_string(r.metrics.frames) +
            " frames with no predicted ground";
    std::string warned;
    for (std::size_t k = 0; k < r.warning_frames.size(); ++k)
      if (r.warning_frames[k] > 0)
        warned += (warned.empty() ? "" : ", ") + std::string(to_string(all_scan_warnings()[k])) +
                  " " + std::to_string(r.warning_frames[k]);
    if (!warned.empty()) line += "; warnings: " + warned;
    std::printf("%s\n", line.c_str());
  }
}

// ---------------------------------------------------------------------------------------------
// Evaluation.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(::isatty(2) != 0) {}
  void step(const std::string& what) {
    ++done_;
    // Redraw in place on a terminal; in a log, a line every tenth keeps it short.
    const std::size_t width = 30;
    const std::size_t filled = total_ ? done_ * width / total_ : width;
    if (tty_) {
      std::fprintf(stderr, "\r[%s%s] %zu/%zu %s\x1b[K", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), done_, total_, what.c_str());
      if (done_ == total_) std::fputc('\n', stderr);
    } else if (done_ == total_ || done_ * 10 / std::max<std::size_t>(total_, 1) !=
                                      (done_ - 1) * 10 / std::max<std::size_t>(total_, 1)) {
      std::fprintf(stderr, "[%s%s] %zu/%zu %s\n", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), done_, total_, what.c_str());
    }
  }

 private:
  std::size_t total_, done_ = 0;
  bool tty_;
};

std::vector<fs::path> shard_frames(const Sequence& s, const Options& o) {
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(s.dir / "velodyne"))
    if (entry.path().extension() == ".bin") all.push_back(entry.path());
  std::sort(all.begin(), all.end());
  std::vector<fs::path> mine;
  for (std::size_t k = o.shard_index; k < all.size(); k += o.shard_count) mine.push_back(all[k]);
  return mine;
}

std::vector<Result> evaluate(const Options& o) {
  const std::vector<Sequence> sequences = find_sequences(o.root, o.labels);
  const std::string yaml = o.config.empty() ? std::string() : io::read_text_file(o.config);
  std::vector<std::vector<fs::path>> frames;
  std::size_t total = 0;
  for (const Sequence& s : sequences) {
    frames.push_back(shard_frames(s, o));
    total += frames.back().size();
  }
  // Without --perturb, one pass as given (nullptr); with it, one per case.
  std::vector<const eval::Perturbation*> cases = o.perturbations;
  if (cases.empty()) cases.push_back(nullptr);
  Progress progress(total);
  std::vector<Result> results;
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    const Sequence& seq = sequences[q];
    // The dataset's sensor height: what the rule's vegetation test and the perturbations use,
    // whatever a method is told.
    const float nominal = o.overrides.sensor_height_m.value_or(
        seq.sensor_preset ? sensor_preset(*seq.sensor_preset).params.sensor_height_m
                          : eval::default_sensor_height(seq.preset));
    // methods[c][m], seq_results[c][m]: case c, method m.
    std::vector<std::vector<Method>> methods(cases.size());
    std::vector<std::vector<Result>> seq_results(cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
      MethodOverrides overrides = o.overrides;
      overrides.default_sensor_height_m = eval::default_sensor_height(seq.preset);
      if (seq.sensor_preset && !overrides.sensor_preset)
        overrides.sensor_preset = seq.sensor_preset;
      if (cases[c]) overrides.sensor_height_m = cases[c]->told_height(nominal);
      for (const std::string& name : o.methods) {
        try {
          methods[c].push_back(make_method(name, yaml, o.config, overrides));
        } catch (const std::invalid_argument& e) {
          if (!cases[c]) throw;
          throw std::invalid_argument(
              seq.name + ", " + name + ", case " + cases[c]->name + " (told sensor height " +
              std::to_string(*overrides.sensor_height_m) + " m): " + e.what());
        }
        Result r;
        r.sequence = seq.name;
        r.label_preset = seq.preset;
        r.method = name;
        r.perturbation = cases[c] ? cases[c]->name : std::string();
        r.sensor_height_m = methods[c].back().sensor_height_m;
        if (dynamic_cast<const PlaneFitGroundFilter<pcl::PointXYZ>*>(
                methods[c].back().filter.get()))
          r.warning_frames.assign(all_scan_warnings().size(), 0);
        seq_results[c].push_back(r);
      }
    }
    const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<float> points, perturbed;  // x, y, z of the frame's returns, padding dropped
    std::vector<std::uint32_t> point_labels, labels;
    std::vector<std::uint8_t> predicted;
    std::vector<float> heights;  // --errors: each point's height above its area's plane (m)
    pcl::Indices ground;
    for (const fs::path& scan_path : frames[q]) {
      const fs::path label_path = seq.dir / "labels" / (scan_path.stem().string() + ".label");
      if (!fs::exists(label_path)) {
        std::fprintf(stderr, "warning: %s: no label file %s, frame skipped\n",
                     scan_path.string().c_str(), label_path.string().c_str());
        progress.step(seq.name);
        continue;
      }
      const io::KittiScan scan = io::read_kitti_bin(scan_path.string());
      const std::vector<std::uint32_t> all_labels =
          io::read_labels(label_path.string(), eval::label_format(seq.preset));
      if (all_labels.size() != scan.size())
        throw std::runtime_error(label_path.string() + ": " + std::to_string(all_labels.size()) +
                                 " labels for the " + std::to_string(scan.size()) + " points of " +
                                 scan_path.string());
      // (0, 0, 0) is padding for a missing return (RELLIS-3D): not a point to segment.
      points.clear();
      point_labels.clear();
      for (std::size_t i = 0; i < scan.size(); ++i) {
        const float* p = &scan.xyzi[4 * i];
        if (p[0] == 0.f && p[1] == 0.f && p[2] == 0.f) continue;
        points.insert(points.end(), p, p + 3);
        point_labels.push_back(all_labels[i]);
      }
      for (std::size_t c = 0; c < cases.size(); ++c) {
        perturbed = points;
        labels = point_labels;
        if (cases[c]) eval::apply_perturbation(*cases[c], nominal, 3, perturbed, labels);
        cloud->clear();
        cloud->reserve(labels.size());
        for (std::size_t i = 0; i < labels.size(); ++i)
          cloud->push_back(
              pcl::PointXYZ(perturbed[3 * i], perturbed[3 * i + 1], perturbed[3 * i + 2]));
        const PointView view =
            cloud->empty() ? PointView()
                           : PointView(&(*cloud)[0].x, cloud->size(), sizeof(pcl::PointXYZ));
        for (std::size_t m = 0; m < methods[c].size(); ++m) {
          Method& method = methods[c][m];
          Result& result = seq_results[c][m];
          method.filter->setInputCloud(cloud);
          const auto start = std::chrono::steady_clock::now();
          method.filter->filter(ground);
          const double ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
          predicted.assign(cloud->size(), 0);
          for (const auto i : ground) predicted[static_cast<std::size_t>(i)] = 1;
          result.metrics.add(
              eval::score_frame(view, predicted, labels, seq.preset, o.rule, nominal));
          result.ms_sum += ms;
          result.points_sum += static_cast<double>(cloud->size());
          if (ground.empty()) ++result.no_ground_frames;
          const auto* planefit =
              dynamic_cast<const PlaneFitGroundFilter<pcl::PointXYZ>*>(method.filter.get());
          if (planefit) {
            const ScanDiagnosis& diagnosis = planefit->getDiagnostics();
            for (std::size_t k = 0; k < all_scan_warnings().size(); ++k)
              if (diagnosis.has(all_scan_warnings()[k])) ++result.warning_frames[k];
          }
          if (o.errors) {
            if (planefit) heights_above_planes(*planefit, *cloud, heights);
            result.errors.add(view, predicted, labels, seq.preset, o.rule, nominal,
                              planefit ? &heights : nullptr);
          }
        }
      }
      progress.step(seq.name);
    }
    // Methods in Table 1 order, each method's cases in the suite's order.
    for (std::size_t m = 0; m < o.methods.size(); ++m)
      for (std::size_t c = 0; c < cases.size(); ++c) results.push_back(seq_results[c][m]);
  }
  return results;
}

// ---------------------------------------------------------------------------------------------
// Merging shard JSONs (yaml-cpp parses JSON: it is YAML 1.2).
double get_number(const YAML::Node& entry, const char* key, const std::string& file) {
  const YAML::Node n = entry[key];
  if (!n || !n.IsScalar())
    throw std::runtime_error(file + ": a result lacks '" + key +
                             "' (not a plane_ground_eval JSON?)");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(file + ": '" + key + "' is not a number: " + n.Scalar());
  }
}

// A count that older files (before --perturb and the warning counts) do not hold: 0 then.
std::size_t get_count(const YAML::Node& entry, const char* key, const std::string& file) {
  if (!entry[key]) return 0;
  const double v = get_number(entry, key, file);
  if (!(v >= 0) || v != std::floor(v))
    throw std::runtime_error(file + ": '" + key + "' is not a count: " + entry[key].Scalar());
  return static_cast<std::size_t>(v);
}

std::vector<Result> merge(const std::vector<std::string>& files, eval::EvaluationRule& rule) {
  std::vector<Result> merged;
  // (sequence, method, case): results of different cases stay apart.
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> where;
  std::optional<std::string> rule_name;
  for (const std::string& file : files) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
      throw std::runtime_error(file + ": cannot open");
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(file + ": not valid JSON (" + e.what() + ")");
    }
    if (!root.IsMap() || !root["rule"] || !root["results"] || !root["results"].IsSequence())
      throw std::runtime_error(file + ": expected {\"rule\": ..., \"results\": [...]}");
    const std::string this_rule = root["rule"].as<std::string>();
    if (rule_name && *rule_name != this_rule)
      throw std::runtime_error(file + ": rule " + this_rule + " differs from " + *rule_name +
                               " of the files before it: never merge across rules");
    rule_name = this_rule;
    for (const YAML::Node& entry : root["results"]) {
      if (!entry["sequence"] || !entry["method"])
        throw std::runtime_error(file + ": a result lacks 'sequence' or 'method'");
      const std::string perturbation =
          entry["perturbation"] ? entry["perturbation"].as<std::string>() : std::string();
      const auto key = std::make_tuple(entry["sequence"].as<std::string>(),
                                       entry["method"].as<std::string>(), perturbation);
      const YAML::Node warnings = entry["warning_frames"];
      if (warnings && !warnings.IsMap())
        throw std::runtime_error(file + ": 'warning_frames' is not a mapping");
      auto it = where.find(key);
      if (it == where.end()) {
        it = where.emplace(key, merged.size()).first;
        Result r;
        r.sequence = std::get<0>(key);
        r.method = std::get<1>(key);
        r.perturbation = perturbation;
        r.sensor_height_m = static_cast<float>(get_number(entry, "sensor_height_m", file));
        if (warnings && warnings.size() > 0) r.warning_frames.assign(all_scan_warnings().size(), 0);
        merged.push_back(r);
      }
      Result& r = merged[it->second];
      r.no_ground_frames += get_count(entry, "no_ground_frames", file);
      if (warnings && warnings.size() > 0) {
        if (r.warning_frames.empty()) r.warning_frames.assign(all_scan_warnings().size(), 0);
        for (const auto& w : warnings) {
          const std::string name = w.first.as<std::string>();
          std::size_t k = 0;
          while (k < all_scan_warnings().size() && name != to_string(all_scan_warnings()[k])) ++k;
          if (k == all_scan_warnings().size())
            throw std::runtime_error(file + ": unknown warning '" + name + "' in 'warning_frames'");
          r.warning_frames[k] += get_count(warnings, name.c_str(), file);
        }
      }
      eval::MeanMetrics shard;
      shard.frames = static_cast<std::size_t>(get_number(entry, "frames", file));
      shard.precision_sum = get_number(entry, "precision_sum", file);
      shard.recall_sum = get_number(entry, "recall_sum", file);
      shard.f1_sum = get_number(entry, "f1_sum", file);
      shard.accuracy_sum = get_number(entry, "accuracy_sum", file);
      r.metrics += shard;
      r.ms_sum += get_number(entry, "ms_sum", file);
      r.points_sum += get_number(entry, "points_sum", file);
    }
  }
  rule = eval::parse_rule(rule_name.value_or("patchwork++"));
  // The order of a single run: sequences by name, methods in Table 1 order.
  auto method_rank = [](const std::string& m) {
    const auto& names = method_names();
    return std::find(names.begin(), names.end(), m) - names.begin();
  };
  // Cases in the suite's order ("" first: no perturbation; unknown names last).
  auto case_rank = [](const std::string& name) -> std::ptrdiff_t {
    if (name.empty()) return -1;
    const auto& suite = eval::standard_perturbations();
    return std::find_if(suite.begin(), suite.end(),
                        [&](const eval::Perturbation& p) { return p.name == name; }) -
           suite.begin();
  };
  std::stable_sort(merged.begin(), merged.end(), [&](const Result& a, const Result& b) {
    if (a.sequence != b.sequence) return a.sequence < b.sequence;
    if (method_rank(a.method) != method_rank(b.method))
      return method_rank(a.method) < method_rank(b.method);
    return case_rank(a.perturbation) < case_rank(b.perturbation);
  });
  return merged;
}

int run(const Options& o) {
  // The filter reports scan warnings through PCL_WARN; the evaluator counts them instead, so the
  // progress output stays clean (run_tool() lowers the verbosity already; this says why here).
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  eval::EvaluationRule rule = o.rule;
  const std::vector<Result> results = o.merge.empty() ? evaluate(o) : merge(o.merge, rule);
  print_table(rule, results);
  if (o.errors)
    for (const Result& r : results) print_errors(r);
  if (!o.json.empty()) write_json(o.json, rule, results);
  if (!o.csv.empty()) write_csv(o.csv, rule, results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return plane_ground::tools::run_tool(
      "plane_ground_eval", argc, argv, [](std::ostream& out) { usage(out); },
      [](int c, char** v) { return parse(c, v); },
      [](const auto& options) { return run(options); });
}
