// The mount step of segment_ground(): the ground's height and tilt estimated from the scan, the
// sensor pose, levelling, and the diagnosis with its warnings. Scenes from the LiDAR simulator,
// whose mounts (height, pitch, roll) are real sensor mounts: the beams stay on their cones in the
// sensor frame while the ground tilts.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/sim/simulator.h>

#include "test_helpers.h"

using namespace plane_ground;

namespace {

struct Score {
  double precision = 0, recall = 0, f1 = 0;
};

Score score(const sim::Scan& scan, const std::vector<std::uint8_t>& ground) {
  std::size_t tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.labels[i] == sim::label::kUnlabeled) continue;
    const bool truth = sim::is_ground_label(scan.labels[i]);
    tp += truth && ground[i], fp += !truth && ground[i], fn += truth && !ground[i];
  }
  Score s;
  s.precision = tp + fp ? double(tp) / double(tp + fp) : 0.0;
  s.recall = tp + fn ? double(tp) / double(tp + fn) : 0.0;
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

PointView view_of(const sim::Scan& scan) {
  return PointView::packed(scan.xyz.data(), scan.size());
}

// The scan segmented with the default parameters on one thread and on two.
std::pair<SegmentationResult, SegmentationResult> on_one_and_two_threads(const sim::Scan& scan) {
  PlaneFitParams params;
  params.num_threads = 1;
  SegmentationResult one = segment_ground(view_of(scan), params);
  params.num_threads = 2;
  return {std::move(one), segment_ground(view_of(scan), params)};
}

struct MountCase {
  std::string name, scenario;
  float pitch_deg, roll_deg;
  std::string sensor;   // empty: the scenario's
  float told_offset_m;  // the sensor height the segmenter is told, minus the true one
  double min_f1;
};

class MountCases : public ::testing::TestWithParam<MountCase> {};

TEST_P(MountCases, EstimateFindsHeightAndTiltAndSegments) {
  const MountCase& c = GetParam();
  sim::Scenario s = sim::scenario(c.scenario);
  s.mount.pitch_deg = c.pitch_deg;
  s.mount.roll_deg = c.roll_deg;
  if (!c.sensor.empty()) s.sensor = sim::sensor_model(c.sensor);
  const sim::Scan scan = sim::simulate(s, 7);
  PlaneFitParams params;
  params.sensor_height_m = s.mount.height_m + c.told_offset_m;
  const SegmentationResult r = segment_ground(view_of(scan), params);
  const ScanDiagnosis& d = r.diagnosis;
  const Score sc = score(scan, r.ground);
  std::printf("  %-24s h %.2f (true %.2f) tilt %.1f levelled %d upside down %d F1 %.4f\n",
              c.name.c_str(), d.estimated_height_m, s.mount.height_m, d.estimated_tilt_deg,
              d.levelled, d.upside_down, sc.f1);
  ASSERT_TRUE(d.estimate_found);
  // The terrain under the sensor is at height_m below it; hills slope away from there, and a
  // Mid-360's ground starts 14 m out (its height under the sensor is extrapolated).
  const bool far_or_sloping = c.scenario == "hills" || c.sensor == "mid360";
  EXPECT_NEAR(d.estimated_height_m, s.mount.height_m, far_or_sloping ? 0.3 : 0.15);
  const double tilt =
      std::acos(std::cos(c.pitch_deg * M_PI / 180) * std::cos(c.roll_deg * M_PI / 180)) * 180 /
      M_PI;
  EXPECT_NEAR(d.estimated_tilt_deg, tilt, c.scenario == "hills" ? 3.0 : 1.5);
  EXPECT_EQ(d.upside_down, tilt > 90);
  EXPECT_EQ(d.height_overridden, std::fabs(c.told_offset_m) > params.mount_height_tolerance_m);
  EXPECT_GE(sc.f1, c.min_f1);
  EXPECT_FALSE(d.has(ScanWarning::kNoGround));
}

// Floors a little under what each reaches (printed above); the same scenes level and at the true
// height reach F1 0.99 (urban_flat), 0.99 (wall_close), 0.95 (crowded), 0.98 (hills). The ditch's
// floor, 1.5 m under the road beyond 16 m on one side, lies under the road's plane; seen on that
// side only, it is not taken for the ground under the sensor (it was: h 3.23, F1 0.57 for both).
// Beyond that, the floor behind the slope is lower ground (enable_lower_ground; F1 0.9866 with it,
// 0.8953 without).
// The Avia, which looks forward only, sees the crowded street's and far_sparse's road mostly
// beyond the cars in front of it: the plane of their bonnets and roofs scores better, and was
// taken for the ground (F1 0.01 and 0.25); the configured ground, which the scan shows, is kept
// (far_sparse: tests/core/test_presets.cpp).
// A Mid-360 among far_sparse's parked cars shows the road to a tenth of its returns, 1.0 m under
// their bonnets and roofs, which outscore it about 6 to 1: they were taken for the ground (here
// h 0.65, F1 0.0070); the road, with nothing under it, now wins from a tenth of their score
// (F1 0.9908).
// A Mid-360 pitched 4 and rolled 3 degrees sees its ground only beyond 14 m, 8 % of its points: no
// height peak and too few random triples found it (no plane, the scan used untilted: F1 0.05); the
// lowest points of its azimuth sectors do.
INSTANTIATE_TEST_SUITE_P(
    Simulated, MountCases,
    ::testing::Values(MountCase{"told_0_8_high", "urban_flat", 0.f, 0.f, "", 0.8f, 0.98},
                      MountCase{"told_1_0_low", "urban_flat", 0.f, 0.f, "", -1.0f, 0.98},
                      MountCase{"pitched_20", "urban_flat", 20.f, 0.f, "", 0.f, 0.97},
                      MountCase{"pitched_30", "urban_flat", 30.f, 0.f, "", 0.f, 0.95},
                      MountCase{"rolled_25_pitched_10", "urban_flat", 10.f, 25.f, "", 0.f, 0.95},
                      MountCase{"upside_down_os128", "urban_flat", 0.f, 180.f, "os128", 0.f, 0.97},
                      MountCase{"wall_beside_told_low", "wall_close", 0.f, 0.f, "", -0.5f, 0.98},
                      MountCase{"crowded_told_high", "crowded", 0.f, 0.f, "", 0.8f, 0.93},
                      MountCase{"slope_told_high", "hills", 0.f, 0.f, "", 0.6f, 0.95},
                      MountCase{"ditch_vlp32c", "ditch", 0.f, 0.f, "vlp32c", 0.f, 0.97},
                      MountCase{"ditch_pandar64_told_high", "ditch", 0.f, 0.f, "pandar64", 0.8f,
                                0.94},
                      MountCase{"crowded_avia", "crowded", 0.f, 0.f, "avia", 0.f, 0.95},
                      MountCase{"tilted_mid360", "tilted_5deg", 4.f, 3.f, "mid360", 0.f, 0.9},
                      MountCase{"far_sparse_mid360", "far_sparse", 0.f, 0.f, "mid360", 0.f, 0.9}),
    [](const auto& info) { return info.param.name; });

// The lower terrain's test (a second scoring of the hypotheses, on the threads) gives the same
// estimate and labels on any number of threads.
TEST(Mount, DitchEstimateIsTheSameOnAnyNumberOfThreads) {
  sim::Scenario s = sim::scenario("ditch");
  s.sensor = sim::sensor_model("pandar64");
  const auto [one, two] = on_one_and_two_threads(sim::simulate(s, 3));
  ASSERT_TRUE(one.diagnosis.estimate_found);
  EXPECT_NEAR(one.diagnosis.estimated_height_m, s.mount.height_m, 0.15);
  EXPECT_EQ(one.diagnosis.estimated_height_m, two.diagnosis.estimated_height_m);
  EXPECT_EQ(one.diagnosis.estimated_up, two.diagnosis.estimated_up);
  EXPECT_EQ(one.ground, two.ground);
}

// A scan whose ground starts 20 m out (a tall mount, a near field hidden or cut away): the
// estimate extrapolates the far ground to under the sensor.
TEST(Mount, GroundStarting20MetresOut) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 3);
  sim::Scan far;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float* p = &scan.xyz[3 * i];
    if (std::hypot(p[0], p[1]) < 20.f) continue;
    far.xyz.insert(far.xyz.end(), p, p + 3);
    far.labels.push_back(scan.labels[i]);
  }
  PlaneFitParams params;
  params.sensor_height_m = 1.73f + 0.8f;
  const SegmentationResult r = segment_ground(view_of(far), params);
  ASSERT_TRUE(r.diagnosis.estimate_found);
  EXPECT_NEAR(r.diagnosis.estimated_height_m, 1.73, 0.2);
  EXPECT_TRUE(r.diagnosis.height_overridden);
  params.sensor_height_m = 1.73f;
  const double at_true_height = score(far, segment_ground(view_of(far), params).ground).f1;
  std::printf("  ground from 20 m: F1 %.4f (told the true height: %.4f)\n", score(far, r.ground).f1,
              at_true_height);
  EXPECT_GE(score(far, r.ground).f1, at_true_height - 0.01);
}

// A cloud in a vehicle frame with the sensor's pose given gives the labels of the sensor frame.
TEST(Mount, SensorPoseGivesTheSensorFramesLabels) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 5);
  PlaneFitParams params;
  const SegmentationResult in_sensor_frame = segment_ground(view_of(scan), params);
  SensorPose pose;
  pose.x_m = 1.2f, pose.y_m = -0.3f, pose.z_m = 1.73f;
  pose.roll_deg = 1.f, pose.pitch_deg = -2.f, pose.yaw_deg = 35.f;
  const Eigen::Matrix3f rotation = pose.rotation();
  std::vector<float> moved(scan.xyz.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f p =
        rotation * Eigen::Vector3f(scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2]) +
        pose.translation();
    moved[3 * i] = p.x(), moved[3 * i + 1] = p.y(), moved[3 * i + 2] = p.z();
  }
  params.sensor_pose = pose;
  const SegmentationResult in_vehicle_frame =
      segment_ground(PointView::packed(moved.data(), scan.size()), params);
  EXPECT_NEAR(in_vehicle_frame.beam_spacing_deg, in_sensor_frame.beam_spacing_deg, 0.05f);
  EXPECT_NEAR(in_vehicle_frame.diagnosis.estimated_height_m,
              in_sensor_frame.diagnosis.estimated_height_m, 0.02f);
  std::size_t same = 0;
  for (std::size_t i = 0; i < scan.size(); ++i)
    same += in_vehicle_frame.ground[i] == in_sensor_frame.ground[i];
  // The yaw turns the polar grid, so a few points near area seams change.
  EXPECT_GT(double(same) / double(scan.size()), 0.99);
  EXPECT_GE(score(scan, in_vehicle_frame.ground).f1,
            score(scan, in_sensor_frame.ground).f1 - 0.005);
  // The working frame: the sensor at the origin, the cloud's axes (not levelled: 2.2 degrees).
  EXPECT_FALSE(in_vehicle_frame.diagnosis.levelled);
  EXPECT_TRUE(in_vehicle_frame.working_rotation.isIdentity(1e-6f));
  EXPECT_TRUE(in_vehicle_frame.working_translation.isApprox(-pose.translation(), 1e-6f));
}

// Without the pose, a base_link cloud (z = 0 on the ground) is still segmented: the estimate
// replaces the prior, and the beam spacing is found about the sensor above the ground.
TEST(Mount, BaseLinkCloudWithoutPose) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 5);
  PlaneFitParams params;
  const SegmentationResult in_sensor_frame = segment_ground(view_of(scan), params);
  std::vector<float> shifted = scan.xyz;
  for (std::size_t i = 0; i < scan.size(); ++i) shifted[3 * i + 2] += 1.73f;
  const SegmentationResult r =
      segment_ground(PointView::packed(shifted.data(), scan.size()), params);
  EXPECT_TRUE(r.diagnosis.height_overridden);
  EXPECT_NEAR(r.diagnosis.used_height_m, 0.f, 0.15f);
  EXPECT_TRUE(r.diagnosis.has(ScanWarning::kHeightFarFromConfigured));
  EXPECT_NEAR(r.beam_spacing_deg, in_sensor_frame.beam_spacing_deg, 0.05f);
  EXPECT_GE(score(scan, r.ground).f1, score(scan, in_sensor_frame.ground).f1 - 0.005);
  // Told the right height of that frame (0), nothing is overridden or warned about the height.
  params.sensor_height_m = 0.f;
  const SegmentationResult told =
      segment_ground(PointView::packed(shifted.data(), scan.size()), params);
  EXPECT_FALSE(told.diagnosis.height_overridden);
  EXPECT_FALSE(told.diagnosis.has(ScanWarning::kHeightFarFromConfigured));
}

TEST(Mount, FixedModeKeepsThePriorButWarns) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 2);
  PlaneFitParams params;
  params.sensor_height_m = 1.73f + 0.8f;
  params.mount_estimation = MountEstimation::kFixed;
  const SegmentationResult fixed = segment_ground(view_of(scan), params);
  EXPECT_FALSE(fixed.diagnosis.height_overridden);
  EXPECT_FLOAT_EQ(fixed.diagnosis.used_height_m, 2.53f);
  EXPECT_TRUE(fixed.diagnosis.has(ScanWarning::kHeightFarFromConfigured));
  EXPECT_NE(warning_message(fixed.diagnosis, ScanWarning::kHeightFarFromConfigured).find("2.53"),
            std::string::npos);
  params.mount_estimation = MountEstimation::kEstimate;
  const SegmentationResult estimated = segment_ground(view_of(scan), params);
  EXPECT_TRUE(estimated.diagnosis.height_overridden);
  EXPECT_TRUE(estimated.diagnosis.has(ScanWarning::kHeightFarFromConfigured));
  EXPECT_GT(score(scan, estimated.ground).f1, score(scan, fixed.ground).f1);
}

// A scan where nothing comes out as ground says so: here every point lies beyond the layout's
// range, with classify_out_of_range off.
TEST(Mount, NoGroundIsWarned) {
  std::vector<float> far;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 40; ++j) far.insert(far.end(), {90.f + 0.2f * j, -6.f + 0.2f * i, -1.73f});
  PlaneFitParams params;
  params.classify_out_of_range = false;
  const SegmentationResult r =
      segment_ground(PointView::packed(far.data(), far.size() / 3), params);
  EXPECT_TRUE(r.diagnosis.has(ScanWarning::kNoGroundPlaneFound));
  EXPECT_EQ(r.diagnosis.ground_count, 0u);
  EXPECT_TRUE(r.diagnosis.has(ScanWarning::kNoGround));
  EXPECT_FALSE(r.diagnosis.ok());
  for (const ScanWarning w : all_scan_warnings())
    if (r.diagnosis.has(w)) {
      EXPECT_FALSE(warning_message(r.diagnosis, w).empty());
    }
}

TEST(Mount, AnUnperturbedScanRaisesNoWarning) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 4);
  const SegmentationResult r = segment_ground(view_of(scan), PlaneFitParams{});
  EXPECT_TRUE(r.diagnosis.ok()) << r.diagnosis.warnings;
  EXPECT_FALSE(r.diagnosis.levelled);
  EXPECT_FALSE(r.diagnosis.height_overridden);
  EXPECT_GT(r.diagnosis.fitted_areas, r.diagnosis.borrowed_areas);
  EXPECT_NEAR(r.diagnosis.ground_fraction,
              double(r.diagnosis.ground_count) / double(r.diagnosis.finite_count), 1e-6);
}

// A levelled scan (the transform into the working frame, parallel) gives the same labels on any
// number of threads.
TEST(Mount, LevelledScanIsDeterministicAcrossThreads) {
  sim::Scenario s = sim::scenario("urban_flat");
  s.mount.pitch_deg = 20.f;
  const auto [one, two] = on_one_and_two_threads(sim::simulate(s, 9));
  ASSERT_TRUE(one.diagnosis.levelled);
  EXPECT_EQ(one.ground, two.ground);
  EXPECT_EQ(one.beam_spacing_deg, two.beam_spacing_deg);
}

TEST(Mount, SensorPoseRoundTripsThroughARotation) {
  SensorPose pose;
  pose.roll_deg = 12.f, pose.pitch_deg = -33.f, pose.yaw_deg = 150.f, pose.z_m = 2.f;
  const SensorPose back = SensorPose::from(pose.rotation(), pose.translation());
  EXPECT_NEAR(back.roll_deg, 12.f, 1e-3f);
  EXPECT_NEAR(back.pitch_deg, -33.f, 1e-3f);
  EXPECT_NEAR(back.yaw_deg, 150.f, 1e-3f);
  EXPECT_FLOAT_EQ(back.z_m, 2.f);
  EXPECT_TRUE(SensorPose::from(Eigen::Matrix3f::Identity(), Eigen::Vector3f::Zero()).is_identity());
}

// The filter takes the pose from the cloud (a PCD's VIEWPOINT) unless told not to, and reports
// warnings through PCL_WARN, once per kind per interval.
TEST(Mount, FilterTakesThePoseFromTheCloudAndRateLimitsWarnings) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), 5);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (std::size_t i = 0; i < scan.size(); ++i)
    cloud->push_back({scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2] + 1.73f});
  cloud->sensor_origin_ = Eigen::Vector4f(0.f, 0.f, 1.73f, 0.f);
  PlaneFitGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  pcl::Indices ground;
  testing::internal::CaptureStderr();
  filter.filter(ground);
  EXPECT_EQ(testing::internal::GetCapturedStderr().find("WARN"), std::string::npos);
  EXPECT_FALSE(filter.getDiagnostics().height_overridden);  // the VIEWPOINT's height was used
  EXPECT_TRUE(filter.getDiagnostics().ok());
  // Ignoring the cloud's pose: the origin is on the ground, 1.73 m from sensor_height_m.
  filter.setUseCloudSensorPose(false);
  testing::internal::CaptureStderr();
  filter.filter(ground);
  filter.filter(ground);
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(filter.getDiagnostics().has(ScanWarning::kHeightFarFromConfigured));
  const auto first = log.find("ground far from the configured height");
  ASSERT_NE(first, std::string::npos) << log;
  EXPECT_EQ(log.find("ground far from the configured height", first + 1), std::string::npos)
      << "the second scan's warning within the interval must not be printed: " << log;
  // With no interval, every scan's warning is reported, with the count of those held back.
  filter.setWarningInterval(0.0);
  testing::internal::CaptureStderr();
  filter.filter(ground);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("1 more scans"), std::string::npos);
}

}  // namespace
