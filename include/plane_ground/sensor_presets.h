/// @file sensor_presets.h
/// @brief Parameters per LiDAR model: a PlaneFitParams set for each common sensor, with the
/// datasheet figures it rests on. The same presets ship as YAML files in the tools' --config
/// format (presets/<name>.yaml, installed under share/plane_ground/presets) and are chosen in the
/// tools with --sensor-preset NAME (listed by --list-presets).
///
/// Each preset is the project's defaults (tuned on a roof-mounted HDL-64E) with the fields that
/// depend on the sensor set for it: the mount height, the area layout's reach (a fifth zone of 4
/// rings x 16 sectors from 80 m to the sensor's range, metres, where it reaches further; not for
/// the HDL-64E, whose preset is the defaults), and for sensors without beams (Livox's
/// non-repetitive patterns) the angular spacing the column check uses instead of a beam spacing
/// estimated from the scan. The mount is still estimated per scan (MountEstimation::kEstimate), so
/// a sensor mounted a little higher or lower than the preset says needs no change.
#pragma once

#include <string>
#include <vector>

#include <plane_ground/plane_fit_params.h>

namespace plane_ground {

/// How a sensor samples the scene.
enum class ScanKind : std::uint8_t {
  kSpinning = 0,   ///< beams at fixed elevations swept in azimuth (Velodyne, Ouster, Hesai, ...)
  kNonRepetitive,  ///< a pattern that never repeats, no beams (Livox)
};

/// One sensor's preset.
struct SensorPreset {
  std::string name;    ///< short name, as --sensor-preset takes it ("vlp16")
  std::string sensor;  ///< the product ("Velodyne VLP-16")
  ScanKind kind = ScanKind::kSpinning;
  int beams = 0;                     ///< laser channels (0 for a non-repetitive pattern)
  float elevation_min_deg = 0.f;     ///< vertical field, lowest elevation (degrees)
  float elevation_max_deg = 0.f;     ///< vertical field, highest elevation (degrees)
  float horizontal_fov_deg = 360.f;  ///< horizontal field (degrees; centred on +x when < 360)
  float max_range_m = 0.f;           ///< datasheet range used for the layout (m)
  std::string mount;   ///< the mount the preset assumes, e.g. "car roof, 1.73 m (KITTI)"
  std::string source;  ///< where the figures come from
  PlaneFitParams params;
};

/// Every preset, in a stable order: hdl64, hdl32, vlp16, vlp32c, os64, os128, os0_128, pandar64,
/// xt32, helios32, avia, mid360.
const std::vector<SensorPreset>& sensor_presets();

/// The preset named `name`.
/// @throws std::invalid_argument naming `name` and listing the known names
const SensorPreset& sensor_preset(const std::string& name);

/// The names of sensor_presets(), in order.
std::vector<std::string> sensor_preset_names();

}  // namespace plane_ground
