#include "methods.h"

#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>
#include <plane_ground/sensor_presets.h>

#include "cli.h"

namespace plane_ground::tools {

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names = {"planefit", "ransac", "gpf", "rgpf"};
  return names;
}

std::string method_list() {
  std::string list;
  for (const std::string& name : method_names()) list += (list.empty() ? "" : "|") + name;
  return list;
}

bool parse_override_option(int argc, char** argv, int& i, MethodOverrides& overrides) {
  const std::string a = argv[i];
  if (a == "--sensor-height") {
    // Any finite value: 0 or negative for a cloud whose origin is not the sensor (planefit; the
    // baselines' validate() still asks for > 0).
    overrides.sensor_height_m = parse_float(a, option_value(argc, argv, i));
  } else if (a == "--sensor-pose") {
    if (i + 6 >= argc)
      throw UsageError("--sensor-pose needs six values: X Y Z (metres) ROLL PITCH YAW (degrees)");
    float v[6];
    for (float& value : v) value = parse_float(a, argv[++i]);
    SensorPose pose;
    pose.x_m = v[0], pose.y_m = v[1], pose.z_m = v[2];
    pose.roll_deg = v[3], pose.pitch_deg = v[4], pose.yaw_deg = v[5];
    overrides.sensor_pose = pose;
  } else if (a == "--mount-estimation") {
    const std::string mode = option_value(argc, argv, i);
    try {
      overrides.mount_estimation = parse_mount_estimation(mode);
    } catch (const std::invalid_argument&) {
      throw UsageError("--mount-estimation: '" + mode + "' (expected estimate or fixed)");
    }
  } else if (a == "--sensor-preset") {
    const std::string name = option_value(argc, argv, i);
    try {
      sensor_preset(name);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--sensor-preset: ") + e.what() + "; see --list-presets");
    }
    overrides.sensor_preset = name;
  } else if (a == "--threads") {
    overrides.num_threads = static_cast<int>(parse_int(a, option_value(argc, argv, i), 0, 4096));
  } else {
    return false;
  }
  return true;
}

std::string preset_listing() {
  std::string out;
  char line[512];
  for (const SensorPreset& p : sensor_presets()) {
    const std::string beams = p.kind == ScanKind::kNonRepetitive
                                  ? std::string("non-repetitive")
                                  : std::to_string(p.beams) + " beams";
    std::snprintf(line, sizeof line, "%-9s %-30s %-14s %5.1f..%5.1f deg x %5.1f deg, %5.0f m, %s\n",
                  p.name.c_str(), p.sensor.c_str(), beams.c_str(), p.elevation_min_deg,
                  p.elevation_max_deg, p.horizontal_fov_deg, p.max_range_m, p.mount.c_str());
    out += line;
    out += "          source: " + p.source + "\n";
  }
  return out;
}

namespace {

// Defaults, then the dataset's height, then the sensor preset, then the file, then the command
// line: the file may change anything, the command line has the last word.
template <typename Params>
Params resolve(Params params, const std::string& yaml_text, const std::string& source,
               const MethodOverrides& overrides) {
  if (overrides.default_sensor_height_m)
    params.sensor_height_m = *overrides.default_sensor_height_m;
  if (overrides.sensor_preset) {
    const SensorPreset& preset = sensor_preset(*overrides.sensor_preset);
    if constexpr (std::is_same_v<Params, PlaneFitParams>) {
      params = preset.params;
    } else {
      params.sensor_height_m = preset.params.sensor_height_m;
    }
  }
  if (!yaml_text.empty()) io::from_yaml(yaml_text, params, source);
  if (overrides.sensor_height_m) params.sensor_height_m = *overrides.sensor_height_m;
  if (overrides.num_threads) params.num_threads = *overrides.num_threads;
  if constexpr (std::is_same_v<Params, PlaneFitParams>) {
    if (overrides.sensor_pose) params.sensor_pose = *overrides.sensor_pose;
    if (overrides.mount_estimation) params.mount_estimation = *overrides.mount_estimation;
  }
  params.validate();
  return params;
}

}  // namespace

Method make_method(const std::string& name, const std::string& yaml_text, const std::string& source,
                   const MethodOverrides& overrides) {
  Method method;
  method.name = name;
  if (name == "planefit") {
    const PlaneFitParams params = resolve(PlaneFitParams{}, yaml_text, source, overrides);
    auto filter = std::make_unique<PlaneFitGroundFilter<pcl::PointXYZ>>(params);
    // A pose on the command line has the last word, over a cloud's VIEWPOINT too.
    if (overrides.sensor_pose) filter->setUseCloudSensorPose(false);
    method.filter = std::move(filter);
    method.params_yaml = io::to_yaml(params);
    method.sensor_height_m = params.sensor_height_m;
    method.layout = params.effective_layout();
  } else if (name == "ransac") {
    const RansacParams params = resolve(RansacParams{}, yaml_text, source, overrides);
    method.filter = std::make_unique<RansacGroundFilter<pcl::PointXYZ>>(params);
    method.params_yaml = io::to_yaml(params);
    method.sensor_height_m = params.sensor_height_m;
  } else if (name == "gpf" || name == "rgpf") {
    const bool regionwise = name == "rgpf";
    GpfParams defaults;
    defaults.regionwise = regionwise;
    const GpfParams params = resolve(defaults, yaml_text, source, overrides);
    // The method name is the switch; a file saying otherwise was meant for the other method.
    if (params.regionwise != regionwise)
      throw std::invalid_argument(source + ": key 'regionwise' is " +
                                  (params.regionwise ? "true" : "false") + " but method " + name +
                                  " needs " + (regionwise ? "true" : "false") + " (use --method " +
                                  (params.regionwise ? "rgpf" : "gpf") + ")");
    method.filter = std::make_unique<GpfGroundFilter<pcl::PointXYZ>>(params);
    method.params_yaml = io::to_yaml(params);
    method.sensor_height_m = params.sensor_height_m;
    if (regionwise) method.layout = params.layout;
  } else {
    throw std::invalid_argument("unknown method '" + name + "' (expected " + method_list() + ")");
  }
  return method;
}

}  // namespace plane_ground::tools
