// plane_ground_eval: scores ground segmentation methods on labelled LiDAR sequences, the way the
// paper's Table 1 reports them (per-frame metrics, mean over a sequence's frames). See usage().
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/console/print.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <plane_ground/io.h>
#include <plane_ground/metrics.h>
#include <plane_ground/params_yaml.h>

#include "cli.h"
#include "methods.h"

namespace fs = std::filesystem;
using namespace plane_ground;
using namespace plane_ground::tools;

namespace {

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
         "  --sensor-height H    metres; default per preset (1.73, 1.84, 1.3) unless the config "
         "sets it\n"
         "  --threads N          OpenMP threads of the filters, 0 = all cores (default: the "
         "config's)\n"
         "  --shard I/N          only frames I, I+N, I+2N, ... of each sequence (sorted by name)\n"
         "  --json OUT.json      results as JSON (with sums, so shards merge exactly)\n"
         "  --csv OUT.csv        results as CSV\n"
         "  --merge A.json ...   combine shard JSONs into the figures of a single run\n"
         "  -h, --help           this text\n"
         "\n"
         "Table columns (percent, the paper's order): precision, F1, recall, accuracy; ms/frame "
         "and Hz\n"
         "time the filter call only. Points at exactly (0, 0, 0) are padding and are dropped.\n"
         "Exit status: 0 success, 1 failure (bad or mismatched file), 2 bad command line.\n";
}

struct Options {
  std::string root;
  std::vector<std::string> methods{"planefit"};
  std::string labels = "auto";
  EvaluationRule rule = EvaluationRule::kPatchworkPlusPlus;
  std::string config;
  std::optional<float> sensor_height_m;
  std::optional<int> threads;
  std::size_t shard_index = 0, shard_count = 1;
  std::string json, csv;
  std::vector<std::string> merge;
};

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
          parse_label_preset(o.labels);
        } catch (const std::invalid_argument& e) {
          throw UsageError(std::string("--labels: ") + e.what());
        }
      }
    } else if (a == "--rule") {
      try {
        o.rule = parse_rule(option_value(argc, argv, i));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--rule: ") + e.what());
      }
    } else if (a == "--config") {
      o.config = option_value(argc, argv, i);
    } else if (a == "--sensor-height") {
      const float h = parse_float(a, option_value(argc, argv, i));
      if (!(h > 0.f)) throw UsageError("--sensor-height must be > 0 metres");
      o.sensor_height_m = h;
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_int(a, option_value(argc, argv, i), 0, 4096));
    } else if (a == "--shard") {
      const std::string s = option_value(argc, argv, i);
      const auto slash = s.find('/');
      if (slash == std::string::npos) throw UsageError("--shard: expected I/N, got '" + s + "'");
      o.shard_count =
          static_cast<std::size_t>(parse_int("--shard N", s.substr(slash + 1), 1, 1000000));
      o.shard_index = static_cast<std::size_t>(
          parse_int("--shard I", s.substr(0, slash), 0, static_cast<long>(o.shard_count) - 1));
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
  if (!merging && o.root.empty()) throw UsageError("no ROOT given");
  if (!o.config.empty() && o.methods.size() > 1)
    throw UsageError("--config holds one method's parameters: use it with a single --method");
  return o;
}

// ---------------------------------------------------------------------------------------------
// Finding sequences.
struct Sequence {
  std::string name;  // "<preset>/<folder>", as the JSON reports it
  fs::path dir;
  LabelPreset preset;
};

bool is_sequence_dir(const fs::path& dir) {
  return fs::is_directory(dir / "velodyne");
}

std::optional<LabelPreset> preset_named(const std::string& name) {
  try {
    return parse_label_preset(name);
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
  const std::optional<LabelPreset> forced =
      labels == "auto" ? std::nullopt : std::optional<LabelPreset>(parse_label_preset(labels));
  // Sequences named after the preset folder they sit in; `fallback` when the folder says nothing.
  auto preset_for = [&](const fs::path& folder,
                        std::optional<LabelPreset> fallback) -> std::optional<LabelPreset> {
    if (forced) return forced;
    if (auto p = preset_named(folder.filename().string())) return p;
    return fallback;
  };
  std::vector<Sequence> found;
  auto add = [&](const fs::path& dir, LabelPreset preset) {
    found.push_back({std::string(to_string(preset)) + "/" + dir.filename().string(), dir, preset});
  };
  auto add_children = [&](const fs::path& parent, LabelPreset preset) {
    for (const fs::path& d : sorted_subdirs(parent))
      if (is_sequence_dir(d)) add(d, preset);
  };

  if (is_sequence_dir(root_clean)) {
    // ROOT is a sequence: its parent names the preset (or "sequences" of SemanticKITTI).
    const fs::path parent = root_clean.parent_path();
    std::optional<LabelPreset> p = preset_for(parent, std::nullopt);
    if (!p && parent.filename() == "sequences") p = LabelPreset::kSemanticKitti;
    if (!p)
      throw std::runtime_error(root_in.string() +
                               ": cannot tell its label preset from the folder names; pass "
                               "--labels semantickitti|nuscenes|rellis3d");
    add(root_clean, *p);
    return found;
  }
  if (fs::is_directory(root_clean / "sequences")) {
    add_children(root_clean / "sequences",
                 preset_for(root_clean, LabelPreset::kSemanticKitti).value());
  }
  if (auto p = preset_for(root_clean, std::nullopt); p && !forced) {
    add_children(root_clean, *p);  // ROOT is a preset folder
  }
  for (const fs::path& d : sorted_subdirs(root_clean)) {
    if (d.filename() == "sequences") continue;
    // Only folders named after a preset (with --labels, after that preset): unlabeled/ and the
    // like hold nothing the evaluator can score.
    const std::optional<LabelPreset> p = preset_named(d.filename().string());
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
  MeanMetrics metrics;
  double ms_sum = 0, points_sum = 0;
  float sensor_height_m = 0.f;

  double ms_per_frame() const { return metrics.frames ? ms_sum / metrics.frames : 0.0; }
  double points_per_frame() const { return metrics.frames ? points_sum / metrics.frames : 0.0; }
};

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

void write_json(const std::string& path, EvaluationRule rule, const std::vector<Result>& results) {
  std::ostringstream out;
  out << "{\"rule\": " << json_string(to_string(rule)) << ", \"results\": [";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    const MeanMetrics& m = r.metrics;
    out << (i ? ",\n  " : "\n  ") << "{\"sequence\": " << json_string(r.sequence)
        << ", \"method\": " << json_string(r.method) << ", \"frames\": " << m.frames
        << ", \"points_per_frame\": " << number(r.points_per_frame())
        << ", \"precision\": " << number(m.precision()) << ", \"recall\": " << number(m.recall())
        << ", \"f1\": " << number(m.f1()) << ", \"accuracy\": " << number(m.accuracy())
        << ", \"ms_per_frame\": " << number(r.ms_per_frame())
        << ", \"sensor_height_m\": " << number(r.sensor_height_m)
        << ", \"precision_sum\": " << number(m.precision_sum)
        << ", \"recall_sum\": " << number(m.recall_sum) << ", \"f1_sum\": " << number(m.f1_sum)
        << ", \"accuracy_sum\": " << number(m.accuracy_sum) << ", \"ms_sum\": " << number(r.ms_sum)
        << ", \"points_sum\": " << number(r.points_sum) << "}";
  }
  out << "\n]}\n";
  write_text(path, out.str());
}

void write_csv(const std::string& path, EvaluationRule rule, const std::vector<Result>& results) {
  std::ostringstream out;
  out << "rule,sequence,method,frames,points_per_frame,precision,recall,f1,accuracy,ms_per_frame,"
         "sensor_height_m,precision_sum,recall_sum,f1_sum,accuracy_sum,ms_sum,points_sum\n";
  for (const Result& r : results) {
    const MeanMetrics& m = r.metrics;
    out << to_string(rule) << ',' << r.sequence << ',' << r.method << ',' << m.frames << ','
        << number(r.points_per_frame()) << ',' << number(m.precision()) << ',' << number(m.recall())
        << ',' << number(m.f1()) << ',' << number(m.accuracy()) << ',' << number(r.ms_per_frame())
        << ',' << number(r.sensor_height_m) << ',' << number(m.precision_sum) << ','
        << number(m.recall_sum) << ',' << number(m.f1_sum) << ',' << number(m.accuracy_sum) << ','
        << number(r.ms_sum) << ',' << number(r.points_sum) << '\n';
  }
  write_text(path, out.str());
}

void print_table(EvaluationRule rule, const std::vector<Result>& results) {
  std::printf("rule: %s\n", to_string(rule));
  std::printf("%-26s %-9s %6s %9s %7s %7s %8s %9s %8s\n", "sequence", "method", "frames",
              "precision", "F1", "recall", "accuracy", "ms/frame", "Hz");
  for (const Result& r : results) {
    const MeanMetrics& m = r.metrics;
    const double ms = r.ms_per_frame();
    std::printf("%-26s %-9s %6zu %9.2f %7.2f %7.2f %8.2f %9.2f %8.1f\n", r.sequence.c_str(),
                r.method.c_str(), m.frames, 100 * m.precision(), 100 * m.f1(), 100 * m.recall(),
                100 * m.accuracy(), ms, ms > 0 ? 1000.0 / ms : 0.0);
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
  const std::string yaml = o.config.empty() ? std::string() : read_text_file(o.config);
  std::vector<std::vector<fs::path>> frames;
  std::size_t total = 0;
  for (const Sequence& s : sequences) {
    frames.push_back(shard_frames(s, o));
    total += frames.back().size();
  }
  Progress progress(total);
  std::vector<Result> results;
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    const Sequence& seq = sequences[q];
    MethodOverrides overrides;
    overrides.default_sensor_height_m = default_sensor_height(seq.preset);
    overrides.sensor_height_m = o.sensor_height_m;
    overrides.num_threads = o.threads;
    // The rule's vegetation height test uses the dataset's sensor height, whatever a method uses.
    const float scoring_height = o.sensor_height_m.value_or(default_sensor_height(seq.preset));
    std::vector<Method> methods;
    std::vector<Result> seq_results;
    for (const std::string& name : o.methods) {
      methods.push_back(make_method(name, yaml, o.config, overrides));
      Result r;
      r.sequence = seq.name;
      r.method = name;
      r.sensor_height_m = methods.back().sensor_height_m;
      seq_results.push_back(r);
    }
    const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<std::uint32_t> labels;
    std::vector<std::uint8_t> predicted;
    pcl::Indices ground;
    for (const fs::path& scan_path : frames[q]) {
      const fs::path label_path = seq.dir / "labels" / (scan_path.stem().string() + ".label");
      if (!fs::exists(label_path)) {
        std::fprintf(stderr, "warning: %s: no label file %s, frame skipped\n",
                     scan_path.string().c_str(), label_path.string().c_str());
        progress.step(seq.name);
        continue;
      }
      const KittiScan scan = read_kitti_bin(scan_path.string());
      const std::vector<std::uint32_t> all_labels =
          read_labels(label_path.string(), label_format(seq.preset));
      if (all_labels.size() != scan.size())
        throw std::runtime_error(label_path.string() + ": " + std::to_string(all_labels.size()) +
                                 " labels for the " + std::to_string(scan.size()) + " points of " +
                                 scan_path.string());
      // (0, 0, 0) is padding for a missing return (RELLIS-3D): not a point to segment.
      cloud->clear();
      labels.clear();
      for (std::size_t i = 0; i < scan.size(); ++i) {
        const float* p = &scan.xyzi[4 * i];
        if (p[0] == 0.f && p[1] == 0.f && p[2] == 0.f) continue;
        cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
        labels.push_back(all_labels[i]);
      }
      const PointView view = cloud->empty()
                                 ? PointView()
                                 : PointView(&(*cloud)[0].x, cloud->size(), sizeof(pcl::PointXYZ));
      for (std::size_t m = 0; m < methods.size(); ++m) {
        methods[m].filter->setInputCloud(cloud);
        const auto start = std::chrono::steady_clock::now();
        methods[m].filter->filter(ground);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        predicted.assign(cloud->size(), 0);
        for (const auto i : ground) predicted[static_cast<std::size_t>(i)] = 1;
        seq_results[m].metrics.add(
            score_frame(view, predicted, labels, seq.preset, o.rule, scoring_height));
        seq_results[m].ms_sum += ms;
        seq_results[m].points_sum += static_cast<double>(cloud->size());
      }
      progress.step(seq.name);
    }
    results.insert(results.end(), seq_results.begin(), seq_results.end());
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

std::vector<Result> merge(const std::vector<std::string>& files, EvaluationRule& rule) {
  std::vector<Result> merged;
  std::map<std::pair<std::string, std::string>, std::size_t> where;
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
      const auto key =
          std::make_pair(entry["sequence"].as<std::string>(), entry["method"].as<std::string>());
      auto it = where.find(key);
      if (it == where.end()) {
        it = where.emplace(key, merged.size()).first;
        Result r;
        r.sequence = key.first;
        r.method = key.second;
        r.sensor_height_m = static_cast<float>(get_number(entry, "sensor_height_m", file));
        merged.push_back(r);
      }
      Result& r = merged[it->second];
      MeanMetrics shard;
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
  rule = parse_rule(rule_name.value_or("patchwork++"));
  // The order of a single run: sequences by name, methods in Table 1 order.
  auto method_rank = [](const std::string& m) {
    const auto& names = method_names();
    return std::find(names.begin(), names.end(), m) - names.begin();
  };
  std::stable_sort(merged.begin(), merged.end(), [&](const Result& a, const Result& b) {
    if (a.sequence != b.sequence) return a.sequence < b.sequence;
    return method_rank(a.method) < method_rank(b.method);
  });
  return merged;
}

int run(const Options& o) {
  EvaluationRule rule = o.rule;
  const std::vector<Result> results = o.merge.empty() ? evaluate(o) : merge(o.merge, rule);
  print_table(rule, results);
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
