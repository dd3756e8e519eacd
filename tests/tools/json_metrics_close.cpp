// Test helper for the CLI tests: exits 0 when two plane_ground_eval JSON files hold the same
// results (same sequences, methods, perturbation cases and frame counts; metrics within a
// tolerance; the no-ground and warning frame counts equal where both files have them). Timings
// differ between runs and are not compared.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>

#include <yaml-cpp/yaml.h>

namespace {

// sequence, method, perturbation case ("" in files without one).
using Key = std::tuple<std::string, std::string, std::string>;

std::map<Key, YAML::Node> results_of(const char* file) {
  std::map<Key, YAML::Node> out;
  const YAML::Node root = YAML::LoadFile(file);
  for (const YAML::Node& r : root["results"])
    out[{r["sequence"].as<std::string>(), r["method"].as<std::string>(),
         r["perturbation"] ? r["perturbation"].as<std::string>() : std::string()}] = r;
  return out;
}

std::string name_of(const Key& key) {
  const std::string& c = std::get<2>(key);
  return std::get<0>(key) + " " + std::get<1>(key) + (c.empty() ? "" : " " + c);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: json_metrics_close A.json B.json TOLERANCE\n");
    return 2;
  }
  try {
    const double tolerance = std::atof(argv[3]);
    const auto a = results_of(argv[1]);
    const auto b = results_of(argv[2]);
    if (a.size() != b.size() || a.empty()) {
      std::fprintf(stderr, "%zu results against %zu\n", a.size(), b.size());
      return 1;
    }
    int bad = 0;
    for (const auto& [key, ra] : a) {
      const auto it = b.find(key);
      const std::string name = name_of(key);
      if (it == b.end()) {
        std::fprintf(stderr, "%s missing from %s\n", name.c_str(), argv[2]);
        return 1;
      }
      const YAML::Node& rb = it->second;
      if (ra["frames"].as<long>() != rb["frames"].as<long>()) {
        std::fprintf(stderr, "%s: frames differ\n", name.c_str());
        ++bad;
      }
      if (ra["no_ground_frames"] && rb["no_ground_frames"] &&
          ra["no_ground_frames"].as<long>() != rb["no_ground_frames"].as<long>()) {
        std::fprintf(stderr, "%s: no_ground_frames differ\n", name.c_str());
        ++bad;
      }
      if (ra["warning_frames"] && rb["warning_frames"]) {
        std::map<std::string, long> wa, wb;
        for (const auto& w : ra["warning_frames"])
          wa[w.first.as<std::string>()] = w.second.as<long>();
        for (const auto& w : rb["warning_frames"])
          wb[w.first.as<std::string>()] = w.second.as<long>();
        if (wa != wb) {
          std::fprintf(stderr, "%s: warning_frames differ\n", name.c_str());
          ++bad;
        }
      }
      for (const char* field : {"precision", "recall", "f1", "accuracy", "points_per_frame"}) {
        const double va = ra[field].as<double>(), vb = rb[field].as<double>();
        if (!(std::fabs(va - vb) <= tolerance)) {
          std::fprintf(stderr, "%s: %s %.17g vs %.17g\n", name.c_str(), field, va, vb);
          ++bad;
        }
      }
    }
    return bad ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "json_metrics_close: %s\n", e.what());
    return 1;
  }
}
