// Clouds merged from several sensors on one vehicle (sim::simulate_merged, a base_link cloud with
// the ground at z = 0): the simulator puts every sensor's returns where they belong, and the
// method segments such clouds with the settings docs/SENSORS.md gives, at floors under what was
// measured (the figure follows each floor).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/sim/simulator.h>

using namespace plane_ground;

namespace {

double f1_of(const sim::Scan& scan, const PlaneFitParams& params) {
  const PointView view = PointView::packed(scan.xyz.data(), scan.size());
  GroundSegmenter segmenter(params);
  segmenter.segment(view, IndexSpan{});
  return 100 * eval::score_frame(view, segmenter.result().ground, scan.labels,
                                 eval::LabelPreset::kSemanticKitti,
                                 eval::EvaluationRule::kPatchworkPlusPlus, 1.9f)
                   .f1();
}

// The main (roof) sensor's pose in the base_link frame: what the method is told.
PlaneFitParams roof_pose(const sim::MergedScenario& s) {
  PlaneFitParams params;
  params.sensor_height_m = s.sensors[0].mount.height_m;
  params.sensor_pose.z_m = s.sensors[0].mount.height_m;
  return params;
}

}  // namespace

TEST(MergedClouds, EverySensorsGroundLandsAtZeroInTheVehicleFrame) {
  // Flat ground, sensors turned and moved about: in the vehicle frame every ground return lies at
  // z = 0 (within the range noise), whichever sensor saw it.
  sim::Scene flat;
  flat.flat_ground();
  sim::MountedSensor ahead{sim::sensor_model("vlp16"), sim::Mount{}};
  ahead.mount.height_m = 0.8f, ahead.mount.x_m = 2.f, ahead.mount.yaw_deg = 90.f;
  ahead.mount.pitch_deg = 10.f;
  sim::MountedSensor roof{sim::sensor_model("hdl32"), sim::Mount{}};
  roof.mount.height_m = 1.9f;
  const sim::Scan merged = sim::simulate_merged(flat, {roof, ahead}, 1);
  const sim::Scan roof_alone = sim::simulate(flat, roof.sensor, roof.mount, 1);
  ASSERT_GT(merged.size(), roof_alone.size() + 1000);
  std::size_t off_ground = 0;
  for (std::size_t i = 0; i < merged.size(); ++i)
    if (merged.labels[i] != sim::label::kOutlier && std::fabs(merged.xyz[3 * i + 2]) > 0.1f)
      ++off_ground;
  EXPECT_EQ(off_ground, 0u);
  // The first sensor's part is its own scan, moved up by its height.
  for (std::size_t i = 0; i < roof_alone.size(); i += 97) {
    EXPECT_FLOAT_EQ(merged.xyz[3 * i], roof_alone.xyz[3 * i]);
    EXPECT_NEAR(merged.xyz[3 * i + 2], roof_alone.xyz[3 * i + 2] + 1.9f, 1e-5f);
  }
  EXPECT_THROW(sim::simulate_merged(flat, {}, 1), std::invalid_argument);
  ahead.mount.yaw_deg = NAN;
  EXPECT_THROW(sim::simulate_merged(flat, {roof, ahead}, 1), std::invalid_argument);
}

TEST(MergedClouds, SegmentWithTheMainSensorsPose) {
  const sim::MergedScenario s = sim::merged_scenario("merged_roof_sides");
  ASSERT_EQ(s.sensors.size(), 3u);
  const sim::Scan merged = sim::simulate(s, 1);
  const sim::Scan roof_only = sim::simulate_merged(s.scene, {s.sensors[0]}, 1);
  const PlaneFitParams told_roof = roof_pose(s);
  // The roof sensor's own spacing: the side sensors' beams would blur the estimate.
  PlaneFitParams told_roof_and_spacing = told_roof;
  told_roof_and_spacing.beam_spacing_deg = 1.33f;
  // Or only that the cloud is in a base_link frame (origin on the ground).
  PlaneFitParams base_link;
  base_link.sensor_height_m = 0.f;

  const double roof_alone = f1_of(roof_only, told_roof);
  const double with_pose = f1_of(merged, told_roof);
  const double with_pose_and_spacing = f1_of(merged, told_roof_and_spacing);
  const double in_base_link = f1_of(merged, base_link);
  std::printf(
      "F1: roof sensor alone %.2f; merged, roof pose %.2f, with its spacing %.2f, "
      "base_link %.2f\n",
      roof_alone, with_pose, with_pose_and_spacing, in_base_link);
  EXPECT_GE(roof_alone, 98.5);             // 99.45
  EXPECT_GE(with_pose_and_spacing, 98.5);  // 99.49
  EXPECT_GE(with_pose, 97.6);              // 98.60
  EXPECT_GE(in_base_link, 97.8);           // 98.77
  EXPECT_GT(merged.size(), 2 * roof_only.size());
  EXPECT_THROW(sim::merged_scenario("merged_nothing"), std::invalid_argument);
}
