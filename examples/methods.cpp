#include "methods.h"

#include <stdexcept>

#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_ground_filter.h>
#include <plane_ground/params_yaml.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/ransac_ground_filter.h>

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

namespace {

// Defaults, then the preset's height, then the file, then the command line: the file may change
// anything, the command line has the last word.
template <typename Params>
Params resolve(Params params, const std::string& yaml_text, const std::string& source,
               const MethodOverrides& overrides) {
  if (overrides.default_sensor_height_m)
    params.sensor_height_m = *overrides.default_sensor_height_m;
  if (!yaml_text.empty()) from_yaml(yaml_text, params, source);
  if (overrides.sensor_height_m) params.sensor_height_m = *overrides.sensor_height_m;
  if (overrides.num_threads) params.num_threads = *overrides.num_threads;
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
    method.filter = std::make_unique<PlaneFitGroundFilter<pcl::PointXYZ>>(params);
    method.params_yaml = to_yaml(params);
    method.sensor_height_m = params.sensor_height_m;
    method.layout = params.effective_layout();
  } else if (name == "ransac") {
    const RansacParams params = resolve(RansacParams{}, yaml_text, source, overrides);
    method.filter = std::make_unique<RansacGroundFilter<pcl::PointXYZ>>(params);
    method.params_yaml = to_yaml(params);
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
    method.params_yaml = to_yaml(params);
    method.sensor_height_m = params.sensor_height_m;
    if (regionwise) method.layout = params.layout;
  } else {
    throw std::invalid_argument("unknown method '" + name + "' (expected " + method_list() + ")");
  }
  return method;
}

}  // namespace plane_ground::tools
