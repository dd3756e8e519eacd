// The named test worlds. Each scene is fixed (placement seeds are constants here); the seed of
// simulate() drives only the sensor noise.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "plane_ground/sim/simulator.h"
#include "sim_internal.h"

namespace plane_ground::sim {
namespace {

// Below-ground returns (multipath) as a fraction of the ground returns. Measured on the project's
// real scans: SemanticKITTI 00 frames 0-2 label 4-14 points a scan as outliers (0.006-0.02 percent
// of the ~67k ground points), most of them at or above the road, a few 8-12 m under it. With the
// 0.2-0.3 percent used before, ~200 returns a scan lay 0.5-3 m under a flat road, the lowest points
// of the scan: GPF seeded its one plane on them and found no ground on urban_flat (F1 0.15 percent,
// against 98 on the real KITTI scans), a failure the real data does not show.
constexpr float kReflectionFraction = 0.0002f;

// A straight street along x: a 10 m road with 12 cm curbs, 4 m sidewalks, terrain behind them,
// buildings with gaps 10-16 m away, parked and moving cars, poles, trees and pedestrians.
Scene urban_street() {
  Scene s;
  s.flat_ground(label::kRoad)
      .curb(5.f, 0.12f)
      .curb(-5.f, 0.12f)
      .ground_patch(-200.f, 9.f, 200.f, 200.f, label::kTerrain)
      .ground_patch(-200.f, -200.f, 200.f, -9.f, label::kTerrain)
      .ground_patch(-45.f, -5.f, 40.f, -2.8f, label::kParking)
      .pothole(9.f, 1.2f, 0.5f, 0.08f)
      .reflections(kReflectionFraction);
  // Buildings: {x start, x end, facade distance, height} per side; 12 m deep.
  struct Block {
    float x0, x1, facade, height;
  };
  for (const Block& b : {Block{-75, -46, 12, 14}, Block{-41, -16, 10, 9}, Block{-9, 19, 14, 18},
                         Block{26, 50, 11, 11}, Block{56, 85, 15, 20}})
    s.box(0.5f * (b.x0 + b.x1), b.facade + 6.f, b.x1 - b.x0, 12.f, b.height, 0.f, label::kBuilding);
  for (const Block& b : {Block{-70, -38, 13, 16}, Block{-32, -3, 11, 12}, Block{4, 30, 16, 8},
                         Block{37, 80, 10, 15}})
    s.box(0.5f * (b.x0 + b.x1), -(b.facade + 6.f), b.x1 - b.x0, 12.f, b.height, 0.f,
          label::kBuilding);
  // A fence closes one gap, a bush grows in another.
  s.wall(-16.f, 11.f, -9.f, 11.f, 1.8f, 0.1f, label::kFence).bush(22.5f, 11.f, 1.2f);
  // Parked cars in the parking lane, traffic in both lanes, a delivery truck.
  for (float x : {-38.f, -27.f, -21.f, -12.f, 8.f, 15.f, 29.f}) s.car(x, -3.9f, 0.f);
  s.car(13.f, -0.2f, 0.f).car(-16.f, 0.3f, 0.f).car(24.f, 2.6f, 180.f).car(-33.f, 2.4f, 178.f);
  s.truck(-19.f, 2.7f, 180.f);
  for (float x : {-45.f, -30.f, -15.f, 0.5f, 15.f, 30.f, 45.f}) {
    s.pole(x, 5.6f, 0.12f, 6.f);
    s.pole(x + 7.f, -5.6f, 0.1f, 3.5f);
  }
  for (float x : {-37.f, -22.f, -7.f, 8.f, 23.f, 38.f}) {
    s.tree(x, 7.6f, 0.18f, 2.6f, 2.0f);
    s.tree(x + 4.f, -7.6f, 0.15f, 2.2f, 1.6f);
  }
  s.person(6.f, 6.4f).person(6.8f, 6.9f, 30.f).person(-12.f, -6.3f).person(20.f, -7.1f, 80.f);
  s.person(-4.f, 7.3f).person(3.f, -6.f, 45.f);
  return s;
}

Scene hills() {
  Scene s;
  s.flat_ground(label::kTerrain)
      .rolling_hills(1.2f, 35.f, 11)
      .slope(15.f, 30.f, 20.f)   // a 15 deg hillside ahead-left
      .slope(10.f, 20.f, 250.f)  // a 10 deg rise behind-right
      .slope(-6.f, 25.f, 130.f)  // falling away behind-left
      .ground_patch(-200.f, -2.5f, 200.f, 2.5f, label::kOtherGround)  // a dirt track
      .reflections(kReflectionFraction);
  detail::CounterRng rng(0x68696c6c7331ull);
  for (int i = 0; i < 120; ++i) {
    const double r = 7.0 + 60.0 * rng.uniform(), a = 6.283185307179586 * rng.uniform();
    const float x = static_cast<float>(r * std::cos(a)), y = static_cast<float>(r * std::sin(a));
    if (std::fabs(y) < 4.f) continue;  // keep the track clear
    if (i % 3 == 0) {
      s.tree(x, y, 0.15f + 0.15f * static_cast<float>(rng.uniform()),
             2.f + 2.f * static_cast<float>(rng.uniform()),
             1.5f + 1.5f * static_cast<float>(rng.uniform()));
    } else {
      s.bush(x, y, 0.5f + 1.f * static_cast<float>(rng.uniform()));
    }
  }
  return s;
}

Scene wall_close() {
  Scene s;
  s.flat_ground(label::kRoad).curb(-5.f, 0.12f).reflections(kReflectionFraction);
  s.wall(-60.f, 1.15f, 60.f, 1.15f, 3.f, 0.3f);  // face at y = +1.0 m
  for (float x : {-25.f, -14.f, 6.f, 19.f}) s.car(x, -3.2f, 0.f);
  for (float x : {-70.f, -35.f, 10.f, 45.f})
    s.box(x + 15.f, -19.f, 28.f, 12.f, 12.f, 0.f, label::kBuilding);
  for (float x : {-30.f, -10.f, 12.f, 32.f}) s.pole(x, -5.6f, 0.12f, 6.f);
  return s;
}

Scene curbs() {
  Scene s;
  s.flat_ground(label::kRoad)
      .curb(4.f, 0.20f)                         // 20 cm curb on the left
      .curb(9.f, 0.15f, label::kTerrain)        // a raised planter behind the sidewalk
      .curb(-3.5f, 0.10f)                       // 10 cm curb on the right
      .curb(-7.5f, 0.15f, label::kOtherGround)  // a second, raised walkway
      .reflections(kReflectionFraction);
  s.box(0.f, 20.f, 80.f, 10.f, 10.f, 0.f, label::kBuilding);
  s.box(5.f, -18.f, 70.f, 8.f, 7.f, 0.f, label::kBuilding);
  for (float x : {-20.f, 11.f, 24.f}) s.car(x, -2.4f, 0.f);
  for (float x : {-25.f, 0.f, 25.f}) s.pole(x, 4.5f, 0.1f, 5.f);
  s.person(7.f, 6.f).person(-9.f, -5.5f);
  return s;
}

Scene crowded() {
  Scene s;
  s.flat_ground(label::kRoad)
      .ground_patch(-200.f, -200.f, 200.f, -5.f, label::kParking)
      .reflections(kReflectionFraction)
      .ego_vehicle(4.5f, 1.8f, 1.5f);
  s.car(4.8f, 0.f, 0.f).car(-5.0f, 0.1f, 0.f).car(0.3f, 3.1f, 0.f).car(5.6f, 3.2f, 2.f);
  s.car(-5.2f, 3.0f, -3.f).car(0.f, -3.2f, 180.f).car(5.8f, -3.3f, 180.f).car(-6.f, -3.4f, 178.f);
  s.car(3.5f, 6.6f, 90.f).car(-2.8f, 6.7f, 92.f).car(10.5f, 0.2f, 0.f).car(-11.f, -0.2f, 0.f);
  s.truck(1.f, -7.3f, 0.f);
  s.person(2.3f, 5.f).person(-1.2f, -5.4f).person(8.5f, -5.8f, 40.f).person(8.8f, 5.3f);
  s.box(0.f, 17.f, 60.f, 10.f, 12.f, 0.f, label::kBuilding);
  s.box(0.f, -18.f, 60.f, 10.f, 9.f, 0.f, label::kBuilding);
  return s;
}

Scene far_sparse() {
  Scene s;
  s.flat_ground(label::kTerrain)
      .rolling_hills(0.4f, 80.f, 5)
      .ground_patch(-50.f, -16.f, 50.f, 16.f, label::kParking)
      .reflections(kReflectionFraction)
      .ego_vehicle(4.5f, 1.8f, 1.5f);
  // Perpendicular parking rows 6 m to both sides and cars 6 m ahead and behind across the aisle:
  // the rays that clear their roofs land beyond ~45 m, the ego vehicle hides the steeper ones.
  for (float x = -45.f; x <= 45.f; x += 2.6f) {
    s.car(x, 8.3f, 90.f).car(x + 0.4f, -8.3f, 270.f);
  }
  for (float y : {-4.6f, -2.3f, 0.f, 2.3f, 4.6f}) s.car(8.3f, y, 0.f).car(-8.5f, y + 0.1f, 180.f);
  s.tree(30.f, 20.f, 0.3f, 3.f, 3.f).tree(-40.f, -25.f, 0.3f, 3.f, 3.f);
  return s;
}

// A road along x with a shoulder, then terrain beside it rising or falling steadily: `rise_m`
// over `run_m` beyond y = `start_m` on the left (negative: a ditch), flat again after. A slope is
// two opposite slopes added, so the bank has a crest (or the ditch a floor).
Scene bank_beside_road(float start_m, float run_m, float rise_m) {
  Scene s;
  const float angle_deg = std::atan(rise_m / run_m) * 57.29578f;
  s.flat_ground(label::kRoad)
      .slope(angle_deg, start_m, 90.f)
      .slope(-angle_deg, start_m + run_m, 90.f)
      .ground_patch(-200.f, 5.f, 200.f, 200.f, label::kTerrain)
      .reflections(kReflectionFraction);
  for (float x : {-30.f, -12.f, 9.f, 26.f}) s.car(x, -3.f, 0.f);
  for (float x : {-40.f, -20.f, 0.f, 20.f, 40.f}) s.pole(x, 4.5f, 0.1f, 5.f);
  s.box(0.f, -22.f, 80.f, 10.f, 9.f, 0.f, label::kBuilding);
  return s;
}

// A road cut: a 2.5 m retaining wall 7 m to the left with terrain on top of it, the road and a
// sidewalk on the right.
Scene road_cut() {
  Scene s;
  s.flat_ground(label::kRoad)
      .curb(-4.5f, 0.12f)
      .curb(7.f, 2.5f, label::kTerrain)
      .reflections(kReflectionFraction);
  s.wall(-200.f, 6.85f, 200.f, 6.85f, 2.5f, 0.3f, label::kBuilding);
  for (float x : {-25.f, -8.f, 14.f}) s.car(x, -2.5f, 0.f);
  for (float x : {-30.f, 0.f, 30.f}) s.pole(x, -5.f, 0.1f, 5.f);
  return s;
}

Scenario make(const char* name, const char* description, Scene scene, const char* sensor,
              Mount mount = {}) {
  return Scenario{name, description, std::move(scene), sensor_model(sensor), mount};
}

}  // namespace

std::vector<std::string> scenario_names() {
  return {
      "urban_flat",          "hills",   "wall_close", "curbs",      "tilted_5deg", "sparse_vlp16",
      "ouster128_organized", "crowded", "far_sparse", "embankment", "ditch",       "road_cut"};
}

Scenario scenario(const std::string& name) {
  if (name == "urban_flat")
    return make("urban_flat",
                "Flat street with curbs and sidewalks, buildings 10-16 m away, cars, poles, trees, "
                "pedestrians.",
                urban_street(), "hdl64");
  if (name == "hills")
    return make("hills",
                "Rolling terrain with slopes up to 15 deg, a dirt track, trees and bushes.",
                hills(), "hdl64");
  if (name == "wall_close")
    return make("wall_close", "A long 3 m wall 1 m beside the sensor: the over-segmentation case.",
                wall_close(), "hdl64");
  if (name == "curbs")
    return make("curbs", "10-20 cm curbs and raised sidewalks on both sides, a second step beyond.",
                curbs(), "hdl64");
  if (name == "tilted_5deg") {
    Mount m;
    m.pitch_deg = 4.f;
    m.roll_deg = 3.f;
    return make("tilted_5deg", "urban_flat with the sensor pitched 4 deg and rolled 3 deg.",
                urban_street(), "hdl64", m);
  }
  if (name == "sparse_vlp16")
    return make("sparse_vlp16", "urban_flat seen by a 16-beam VLP-16.", urban_street(), "vlp16");
  if (name == "ouster128_organized")
    return make("ouster128_organized",
                "urban_flat seen by an organized OS1-128 (128 x 2048, NaN for no return).",
                urban_street(), "os128");
  if (name == "crowded")
    return make("crowded",
                "Cars, a truck and pedestrians all around within 3-8 m: little ground is visible.",
                crowded(), "hdl64");
  if (name == "far_sparse")
    return make(
        "far_sparse",
        "A parking lot: the ego vehicle and the cars 6 m around hide most of the near ground; "
        "the few ground points lie mostly 20-120 m away.",
        far_sparse(), "hdl64");
  if (name == "embankment")
    return make("embankment",
                "A road with a 2 m terrain bank rising beside it from 10 to 30 m to the left.",
                bank_beside_road(10.f, 20.f, 2.f), "hdl32");
  if (name == "ditch")
    return make("ditch", "A road with a 1.5 m deep ditch falling beside it from 8 to 16 m.",
                bank_beside_road(8.f, 8.f, -1.5f), "hdl32");
  if (name == "road_cut")
    return make("road_cut",
                "A road cut: a 2.5 m retaining wall 7 m to the left with terrain on top, a "
                "sidewalk on the right.",
                road_cut(), "hdl64");
  std::string known;
  for (const auto& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("plane_ground::sim::scenario: unknown scenario '" + name +
                              "' (known: " + known + ")");
}

std::vector<std::string> merged_scenario_names() {
  return {"merged_roof_sides"};
}

MergedScenario merged_scenario(const std::string& name) {
  if (name != "merged_roof_sides")
    throw std::invalid_argument("plane_ground::sim::merged_scenario: unknown scenario '" + name +
                                "' (known: merged_roof_sides)");
  MergedScenario s;
  s.name = name;
  s.description =
      "urban_flat's street from a roof HDL-32E at 1.9 m and two side VLP-16 at 1.2 m rolled 15 deg "
      "outwards, merged into one base_link cloud (origin on the ground under the vehicle).";
  s.scene = urban_street();
  MountedSensor roof{sensor_model("hdl32"), Mount{}};
  roof.mount.height_m = 1.9f;
  MountedSensor left{sensor_model("vlp16"), Mount{}};
  left.mount.height_m = 1.2f, left.mount.x_m = 0.5f, left.mount.y_m = 0.9f;
  left.mount.roll_deg = -15.f;  // its +y axis (outwards, to the left) tipped down
  MountedSensor right = left;
  right.mount.y_m = -0.9f, right.mount.roll_deg = 15.f;
  s.sensors = {roof, left, right};
  return s;
}

}  // namespace plane_ground::sim
