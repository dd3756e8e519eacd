#include <plane_ground/sensor_presets.h>

#include <stdexcept>

namespace plane_ground {

namespace {

// A preset's common part: the defaults at the given mount height.
SensorPreset spinning(std::string name, std::string sensor, int beams, float elevation_min_deg,
                      float elevation_max_deg, float max_range_m, float mount_height_m,
                      std::string mount, std::string source) {
  SensorPreset p;
  p.name = std::move(name);
  p.sensor = std::move(sensor);
  p.kind = ScanKind::kSpinning;
  p.beams = beams;
  p.elevation_min_deg = elevation_min_deg;
  p.elevation_max_deg = elevation_max_deg;
  p.max_range_m = max_range_m;
  p.mount = std::move(mount);
  p.source = std::move(source);
  p.params.sensor_height_m = mount_height_m;
  return p;
}

std::vector<SensorPreset> build_presets() {
  const std::string roof = "car roof, 1.8 m (any height: the mount is estimated per scan)";
  std::vector<SensorPreset> presets;
  presets.push_back(spinning(
      "hdl64", "Velodyne HDL-64E S2", 64, -24.8f, 2.0f, 120.f, 1.73f, "car roof, 1.73 m (KITTI)",
      "Velodyne HDL-64E S2 datasheet: 64 lasers, +2.0 to -24.8 deg, 0.08 deg "
      "azimuth, 120 m; KITTI's mount. The project's defaults are tuned on it"));
  presets.push_back(spinning("hdl32", "Velodyne HDL-32E", 32, -30.67f, 10.67f, 100.f, 1.84f,
                             "car roof, 1.84 m (nuScenes)",
                             "Velodyne HDL-32E datasheet: 32 lasers, +10.67 to -30.67 deg at 1.33 "
                             "deg, 100 m; nuScenes' mount"));
  presets.push_back(spinning("vlp16", "Velodyne VLP-16 (Puck)", 16, -15.f, 15.f, 100.f, 1.8f, roof,
                             "Velodyne VLP-16 datasheet: 16 channels, +15 to -15 deg at 2 deg, "
                             "0.1-0.4 deg azimuth, 100 m"));
  SensorPreset vlp32c =
      spinning("vlp32c", "Velodyne VLP-32C (Ultra Puck)", 32, -25.f, 15.f, 200.f, 1.8f, roof,
               "Velodyne VLP-32C datasheet: 32 channels, +15 to -25 deg, densest "
               "(0.33 deg) near the horizon, 200 m");
  // Half its beams sit 0.33 deg apart around the horizon, so the spacing a scan's histogram shows
  // (its median) is 0.33 deg; the beams that see the ground where walls and cars stand, 5-30 m
  // from 1.8 m (-20 to -3 deg), are 0.8 deg apart (the median of their spacings in the datasheet's
  // table), and that is the spacing a wall's returns climb by in the column check.
  vlp32c.params.beam_spacing_deg = 0.8f;
  presets.push_back(vlp32c);
  presets.push_back(spinning("os64", "Ouster OS1-64", 64, -22.5f, 22.5f, 120.f, 1.8f, roof,
                             "Ouster OS1 rev 6 datasheet: 64 channels, 45 deg uniform (+22.5 to "
                             "-22.5), 512-2048 columns, 120 m"));
  presets.push_back(spinning("os128", "Ouster OS1-128", 128, -22.5f, 22.5f, 120.f, 1.8f, roof,
                             "Ouster OS1 rev 6 datasheet: 128 channels, 45 deg uniform (+22.5 to "
                             "-22.5), 512-2048 columns, 120 m"));
  presets.push_back(spinning("os0_128", "Ouster OS0-128", 128, -45.f, 45.f, 50.f, 1.8f, roof,
                             "Ouster OS0 rev 6 datasheet: 128 channels, 90 deg uniform (+45 to "
                             "-45), 512-2048 columns, 50 m"));
  presets.push_back(spinning("pandar64", "Hesai Pandar64", 64, -25.f, 15.f, 200.f, 1.8f, roof,
                             "Hesai Pandar64 datasheet: 64 channels, +15 to -25 deg, 0.167 deg "
                             "finest near the horizon, 0.2 deg azimuth at 10 Hz, 200 m"));
  presets.push_back(spinning("xt32", "Hesai PandarXT-32", 32, -16.f, 15.f, 120.f, 1.8f, roof,
                             "Hesai PandarXT-32 datasheet: 32 channels, +15 to -16 deg at 1 deg, "
                             "0.18 deg azimuth at 10 Hz, 120 m"));
  presets.push_back(spinning("helios32", "RoboSense RS-Helios-5515", 32, -55.f, 15.f, 110.f, 1.8f,
                             roof,
                             "RoboSense RS-Helios-5515 datasheet: 32 channels, +15 to -55 deg, "
                             "non-uniform, 0.2 deg azimuth at 10 Hz, 110 m (150 m at 10% "
                             "reflectivity quoted for the 1615)"));

  SensorPreset avia = spinning("avia", "Livox Avia", 0, -38.6f, 38.6f, 190.f, 1.7f,
                               "vehicle front or roof, 1.7 m, facing forward",
                               "Livox Avia datasheet: non-repetitive (rosette) pattern over 70.4 x "
                               "77.2 deg, 240,000 points/s, 190 m at 80% reflectivity");
  avia.kind = ScanKind::kNonRepetitive;
  avia.horizontal_fov_deg = 70.4f;
  presets.push_back(avia);

  SensorPreset mid360 =
      spinning("mid360", "Livox Mid-360", 0, -7.f, 52.f, 70.f, 1.7f,
               "robot or vehicle top, 1.7 m: no ground is seen nearer than about 14 m",
               "Livox Mid-360 datasheet: non-repetitive pattern over 360 x 59 deg (-7 to +52), "
               "200,000 points/s, 70 m at 80% reflectivity");
  mid360.kind = ScanKind::kNonRepetitive;
  // No beams: the column check's spacing is the pattern's mean angular spacing in a 0.1 s frame,
  // sqrt(360 x 59 deg^2 / 20,000 points) = 1.0 deg. Kept for frames accumulated over longer: a
  // wall's returns in one column are no closer in a 1 s frame (1 s urban_flat F1 97.78 with 1.0,
  // 92.03 with the 1 s mean spacing, 0.32; 97.73 to 97.84 from 1.3 to 2.5).
  mid360.params.beam_spacing_deg = 1.0f;
  // Its ground height under the sensor is extrapolated from 14 m out and more, and is as much as
  // 0.6 m off where the ground rolls or drops beside the road, the configured height being right
  // (simulated hills: 2.18 m for 1.70, which then replaced it: F1 59.10; 75.62 keeping it; over
  // seeds 1-4, 7, 11, 21, 31, 41 and 51, 440 frames: hills and ditch up to 0.60 m off, curbs
  // 0.30). A configured height within 0.7 m of the estimate is kept; a grosser one (a wrong frame
  // or preset: 0.8 m high, 1.0 m low) is still replaced.
  mid360.params.mount_height_tolerance_m = 0.7f;
  // Half the default sectors beyond 22 m (zones 3 and 4: 27 and 16 instead of 54 and 32). Its
  // 200,000 returns a second spread over 59 deg of elevation, most of them above the horizon, leave
  // a 0.1 s frame's areas out there a handful of ground returns each, too few to fit, so they
  // borrow planes from nearer in; twice the area holds twice the returns. Measured over the
  // simulator's ten seeds (170 Mid-360 sequences, 0.1 s and 1 s frames), with the sparse fits'
  // feet rule as first built (points_clear_of_feet(), capped at column_cap_m), means per
  // scenario: 0.1 s hills 73.42 -> 84.94, ditch 85.79 -> 95.76, curbs 92.00 -> 93.77, urban_flat
  // 93.52 -> 93.38, road_cut 98.43 -> 98.25, the rest within 0.1 or up; 1 s hills 97.06 -> 97.68
  // (seed 1: 96.21 -> 98.70, Patchwork++ 97.52), urban_flat 97.81 -> 97.94. Halving the zone from
  // 12 to 22 m as well, where its ground begins, cost urban_flat at 0.1 s (93.52 -> 91.91);
  // halving the rings instead cost embankment (97.99 -> 88.46).
  mid360.params.layout.zones[2].sectors = 27;
  mid360.params.layout.zones[3].sectors = 16;
  // A 0.1 s frame leaves a wall or a car a return every metre or two, so the next return over its
  // foot lies beyond the column check's gap and the foot passes for ground: with the sparse fits'
  // feet found anyway, those within 10 m under a return are not ground either. Means over the ten
  // seeds' 0.1 s frames: urban_flat 94.74 -> 95.24, crowded 97.11 -> 98.87, wall_close 96.05 ->
  // 97.09, curbs 93.81 -> 94.89, road_cut 98.32 -> 98.69, hills 84.92 -> 84.78, tilted_5deg
  // 97.00 -> 96.97 (1 s frames, not sparse, unchanged). A 3 m reach gave half of that; 100 m the
  // same as 10. Off by default: thinned to a tenth, the dev scans' 00 and spvnas lost 0.49 and
  // 0.46 (uncapped), 07 gained 0.65.
  mid360.params.sparse_foot_reach_m = 10.f;
  // Column cells 0.15 m deep instead of 0.2: its ground begins 14 m out, where the returns at a
  // wall's or a car's foot share a 0.2 m cell with the ground just before it, and the column check
  // then takes that ground for the foot (most of its missed urban_flat ground lay within 0.4 m of
  // a wall). Means over all ten scenarios, seeds 1-3, 7 and 11 (0.1 s) and 1-3 (1 s): up on all
  // eight, +0.03 to +0.40; urban_flat +0.10 to +0.51 (1 s: 98.00 -> 98.10, 97.99 -> 98.09, 98.00
  // -> 98.11). 0.12 m was worse than 0.2 at 0.1 s; 0.15 m for the other sensors, -0.02 to +0.08.
  mid360.params.column_radial_m = 0.15f;
  // Feet by distance instead of by columns: a column as wide as a 0.1 s frame's returns lie apart
  // (its window of three bins, 1.5 deg: 0.5 m at 20 m) holds the ground before a wall with its foot
  // (docs/SENSORS.md, "Feet by distance"). urban_flat at 0.1 s, seeds 1, 2, 3, 7 and 11: 96.46 /
  // 96.52 / 96.39 / 96.16 / 96.58 -> 98.52 / 98.50 / 98.25 / 98.21 / 98.32; means over the ten
  // scenarios +0.36 to +1.07; on seeds 13, 17, 19 and 23, never looked at while choosing the
  // radii, urban_flat 98.09 / 98.35 / 97.89 / 98.20 (from 95.99-96.71), means +0.68 to +0.89.
  // 0.03 and 0.05 m gave within 0.2 of 0.04, 0.02 m 0.3-0.7 less. 1 s frames are not sparse.
  mid360.params.sparse_surface_m = 0.04f;
  presets.push_back(mid360);

  // A sensor that reaches beyond the default layout's 80 m gets a fifth zone out to its range (4
  // rings of 16 sectors): beyond the layout the points take the last ring's plane, which on
  // rolling or rising ground lies metres off 100 m further out (the Avia's far_sparse missed most
  // of its ground beyond 100 m). Means over seeds 1-3 (0.1 s) and seed 1 (1 s), 480 sequences:
  // +0.32 F1, the worst sequence -0.07 (XT32 embankment); far_sparse Avia +10.5, VLP-32C +3.3,
  // XT32 +3.2, VLP-16 +2.6, Pandar64 +2.1, OS1-64 +1.7, HDL-32E +1.6; hills +0.3 to +1.6 on every
  // one of them. One zone to 200 m for every sensor gave +0.28; 2 rings instead of 4, +0.31.
  // Not the HDL-64E's, which is the defaults (KITTI's sensor): as a default, a zone to 120 m took
  // nuScenes 1072 and scene-0001 down by 0.01 (HDL-64E far_sparse +0.43 and hills +0.33 as a
  // preset).
  for (SensorPreset& p : presets) {
    if (p.name != "hdl64" && p.max_range_m > p.params.layout.max_range_m())
      p.params.layout.zones.push_back({p.max_range_m, 4, 16});
  }
  return presets;
}

}  // namespace

const std::vector<SensorPreset>& sensor_presets() {
  static const std::vector<SensorPreset> presets = build_presets();
  return presets;
}

std::vector<std::string> sensor_preset_names() {
  std::vector<std::string> names;
  for (const SensorPreset& p : sensor_presets()) names.push_back(p.name);
  return names;
}

const SensorPreset& sensor_preset(const std::string& name) {
  for (const SensorPreset& p : sensor_presets())
    if (p.name == name) return p;
  std::string known;
  for (const SensorPreset& p : sensor_presets()) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown sensor preset '" + name + "' (known: " + known + ")");
}

PlaneFitParams PlaneFitParams::for_sensor(const std::string& preset_name) {
  return sensor_preset(preset_name).params;
}

}  // namespace plane_ground
