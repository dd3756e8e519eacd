// Test helper for the CLI tests: exits 0 when two plane_ground_eval JSON files hold the same
// results (same sequences, methods and frame counts; metrics within a tolerance). Timings differ
// between runs and are not compared.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace {

using Key = std::pair<std::string, std::string>;

std::map<Key, YAML::Node> results_of(const char* file) {
  std::map<Key, YAML::Node> out;
  const YAML::Node root = YAML::LoadFile(file);
  for (const YAML::Node& r : root["results"])
    out[{r["sequence"].as<std::string>(), r["method"].as<std::string>()}] = r;
  return out;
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
      if (it == b.end()) {
        std::fprintf(stderr, "%s %s missing from %s\n", key.first.c_str(), key.second.c_str(),
                     argv[2]);
        return 1;
      }
      if (ra["frames"].as<long>() != it->second["frames"].as<long>()) {
        std::fprintf(stderr, "%s %s: frames differ\n", key.first.c_str(), key.second.c_str());
        ++bad;
      }
      for (const char* field : {"precision", "recall", "f1", "accuracy", "points_per_frame"}) {
        const double va = ra[field].as<double>(), vb = it->second[field].as<double>();
        if (!(std::fabs(va - vb) <= tolerance)) {
          std::fprintf(stderr, "%s %s: %s %.17g vs %.17g\n", key.first.c_str(), key.second.c_str(),
                       field, va, vb);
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
