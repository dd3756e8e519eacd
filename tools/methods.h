/// @file methods.h
/// @brief The one place the tools turn a method name and a parameter file into a ground filter, so
/// plane_ground_segment and plane_ground_eval run exactly the same configurations.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pcl/filters/filter_indices.h>
#include <pcl/point_types.h>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane_fit_params.h>

namespace plane_ground::tools {

/// Method names in the paper's Table 1 order: planefit, ransac, gpf, rgpf.
const std::vector<std::string>& method_names();

/// "planefit|ransac|gpf|rgpf", for usage text.
std::string method_list();

/// Values the command line sets around a parameter file.
struct MethodOverrides {
  /// Sensor height (m) used unless the file sets one (the dataset preset's height).
  std::optional<float> default_sensor_height_m;
  /// Sensor height (m) that wins over the file (--sensor-height).
  std::optional<float> sensor_height_m;
  /// OpenMP threads that win over the file (--threads).
  std::optional<int> num_threads;
  /// The sensor's pose in the cloud's frame that wins over the file (--sensor-pose; planefit only,
  /// the baselines have none). It also wins over a cloud's own pose (a .pcd VIEWPOINT): the filter
  /// is told not to read the cloud's.
  std::optional<SensorPose> sensor_pose;
  /// How the mount is found, winning over the file (--mount-estimation; planefit only).
  std::optional<MountEstimation> mount_estimation;
  /// A sensor preset (--sensor-preset; sensor_presets.h): planefit starts from its parameters, the
  /// baselines take its mount height; the file and the options above still win over it, and it
  /// wins over default_sensor_height_m.
  std::optional<std::string> sensor_preset;
};

/// The presets as --list-presets prints them: one line each (name, sensor, beams, fields, mount),
/// then its source.
std::string preset_listing();

/// Parses the options both tools share that set MethodOverrides: `--sensor-height H` (metres, any
/// finite value), `--sensor-pose X Y Z ROLL PITCH YAW` (metres, degrees), `--mount-estimation
/// estimate|fixed`, `--sensor-preset NAME` (checked against sensor_preset_names()) and
/// `--threads N`. Advances i past the option's values.
/// @return false (i unchanged) when argv[i] is none of them
/// @throws UsageError (cli.h) for a missing or malformed value
bool parse_override_option(int argc, char** argv, int& i, MethodOverrides& overrides);

/// A ready filter and what the tools report about it.
struct Method {
  std::string name;
  std::unique_ptr<pcl::FilterIndices<pcl::PointXYZ>> filter;
  std::string params_yaml;           ///< the parameters in effect, as --print-config writes them
  float sensor_height_m = 0.f;       ///< the sensor height in effect (m)
  std::optional<AreaLayout> layout;  ///< the area grid, for methods that have one (BEV picture)
};

/// Builds method `name` from its defaults, the overrides' default sensor height, the sensor preset,
/// `yaml_text` (may be empty), then the other overrides (sensor_pose and mount_estimation only
/// where the method has them: planefit).
/// @param source names the YAML in error messages (the --config file)
/// @throws std::invalid_argument naming the method, key or field that is wrong.
Method make_method(const std::string& name, const std::string& yaml_text, const std::string& source,
                   const MethodOverrides& overrides = {});

}  // namespace plane_ground::tools
