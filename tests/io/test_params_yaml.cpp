// Parameter files: print -> read is the identity for every struct, every field is written with a
// comment, and unknown keys and bad values are errors that name the key.
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <plane_ground/io/params_yaml.h>

namespace {

using plane_ground::AreaLayout;
using plane_ground::GpfParams;
using plane_ground::MountEstimation;
using plane_ground::PlaneFitParams;
using plane_ground::RansacParams;

bool same_layout(const AreaLayout& a, const AreaLayout& b) {
  if (a.min_range_m != b.min_range_m || a.zones.size() != b.zones.size()) return false;
  for (std::size_t i = 0; i < a.zones.size(); ++i)
    if (a.zones[i].outer_radius_m != b.zones[i].outer_radius_m ||
        a.zones[i].rings != b.zones[i].rings || a.zones[i].sectors != b.zones[i].sectors)
      return false;
  return true;
}

// Writing, reading back into a struct that starts elsewhere, and writing again gives the same
// text: every field made the trip (the text shows each with 9 significant digits at most, exact).
template <typename Params>
void expect_round_trip(const Params& original) {
  const std::string yaml = plane_ground::io::to_yaml(original);
  Params read_back{};
  // Start from different values so that a field the reader skips cannot pass by luck.
  read_back.sensor_height_m = original.sensor_height_m + 1.f;
  plane_ground::io::from_yaml(yaml, read_back, "round-trip");
  EXPECT_EQ(plane_ground::io::to_yaml(read_back), yaml);
}

// The number of "key: value" lines the writer emits must match the fields of the struct. A field
// added to a struct without a YAML line fails here (update src/io/params_yaml.cpp and this count).
std::size_t field_lines(const std::string& yaml) {
  std::istringstream in(yaml);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.find("- {") != std::string::npos) continue;
    EXPECT_NE(line.find("  # "), std::string::npos) << "field without a comment: " << line;
    ++n;
  }
  return n;
}

TEST(ParamsYaml, PlaneFitRoundTripsDefaultsAndChangedValues) {
  PlaneFitParams p;
  expect_round_trip(p);
  p.sensor_height_m = 1.84f;
  p.distance_threshold_m = 0.1234567f;
  p.enable_normal_screening = false;
  p.fit_iterations = 7;
  p.num_threads = 0;
  p.layout.min_range_m = 1.5f;
  p.layout.zones = {{10.f, 3, 8}, {33.3f, 2, 24}};
  expect_round_trip(p);
  PlaneFitParams q;
  plane_ground::io::from_yaml(plane_ground::io::to_yaml(p), q);
  EXPECT_EQ(q.sensor_height_m, 1.84f);
  EXPECT_EQ(q.distance_threshold_m, 0.1234567f);
  EXPECT_FALSE(q.enable_normal_screening);
  EXPECT_EQ(q.fit_iterations, 7u);
  EXPECT_EQ(q.num_threads, 0);
  EXPECT_TRUE(same_layout(q.layout, p.layout));
}

TEST(ParamsYaml, MountFieldsRoundTrip) {
  PlaneFitParams p;
  p.sensor_height_m = -0.25f;  // any finite value: a base_link cloud's origin under the sensor
  p.sensor_pose.x_m = 0.94f;
  p.sensor_pose.y_m = -0.1f;
  p.sensor_pose.z_m = 1.7300001f;
  p.sensor_pose.roll_deg = 0.5f;
  p.sensor_pose.pitch_deg = -3.25f;
  p.sensor_pose.yaw_deg = 179.9f;
  p.mount_estimation = MountEstimation::kFixed;
  p.mount_height_tolerance_m = 0.45f;
  p.mount_level_tilt_deg = 1.5f;
  expect_round_trip(p);
  const std::string yaml = plane_ground::io::to_yaml(p);
  EXPECT_NE(yaml.find("\nsensor_pose:  # "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\n  pitch_deg: -3.25  # deg"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\nmount_estimation: fixed  # "), std::string::npos) << yaml;
  PlaneFitParams q;
  plane_ground::io::from_yaml(yaml, q);
  EXPECT_EQ(q.sensor_height_m, -0.25f);
  EXPECT_EQ(q.sensor_pose.x_m, 0.94f);
  EXPECT_EQ(q.sensor_pose.y_m, -0.1f);
  EXPECT_EQ(q.sensor_pose.z_m, 1.7300001f);
  EXPECT_EQ(q.sensor_pose.roll_deg, 0.5f);
  EXPECT_EQ(q.sensor_pose.pitch_deg, -3.25f);
  EXPECT_EQ(q.sensor_pose.yaw_deg, 179.9f);
  EXPECT_EQ(q.mount_estimation, MountEstimation::kFixed);
  EXPECT_EQ(q.mount_height_tolerance_m, 0.45f);
  EXPECT_EQ(q.mount_level_tilt_deg, 1.5f);

  // A partial pose keeps the other fields; a height of 0 is a valid value.
  PlaneFitParams r = p;
  plane_ground::io::from_yaml(
      "sensor_height_m: 0\nsensor_pose:\n  z_m: 2.0\nmount_estimation: estimate\n", r);
  EXPECT_EQ(r.sensor_height_m, 0.f);
  EXPECT_EQ(r.sensor_pose.z_m, 2.f);
  EXPECT_EQ(r.sensor_pose.pitch_deg, -3.25f);
  EXPECT_EQ(r.mount_estimation, MountEstimation::kEstimate);
}

TEST(ParamsYaml, BaselinesRoundTrip) {
  RansacParams r;
  r.max_iterations = 77;
  r.max_angle_deg = 7.5f;
  expect_round_trip(r);
  RansacParams r2;
  plane_ground::io::from_yaml(plane_ground::io::to_yaml(r), r2);
  EXPECT_EQ(r2.max_iterations, 77);
  EXPECT_EQ(r2.max_angle_deg, 7.5f);

  GpfParams g;
  g.regionwise = true;
  g.segments_along_x = 3;
  g.layout.zones = {{50.f, 5, 12}};
  expect_round_trip(g);
  GpfParams g2;
  plane_ground::io::from_yaml(plane_ground::io::to_yaml(g), g2);
  EXPECT_TRUE(g2.regionwise);
  EXPECT_EQ(g2.segments_along_x, 3u);
  EXPECT_TRUE(same_layout(g2.layout, g.layout));
}

TEST(ParamsYaml, StructsHaveTheFieldsTheYamlKnows) {
  // A field added to a struct changes its size: then add it to src/io/params_yaml.cpp (visit()) and
  // update these sizes and the counts below. (x86-64 with libstdc++.)
  EXPECT_EQ(sizeof(PlaneFitParams), 184u)
      << "PlaneFitParams changed: update src/io/params_yaml.cpp";
  EXPECT_EQ(sizeof(RansacParams), 20u) << "RansacParams changed: update src/io/params_yaml.cpp";
  EXPECT_EQ(sizeof(GpfParams), 72u) << "GpfParams changed: update src/io/params_yaml.cpp";
}

TEST(ParamsYaml, EveryFieldIsWrittenWithAComment) {
  // Field counts of the structs (layout counts as layout + min_range_m + zones, sensor_pose as
  // sensor_pose + its six fields): when a struct gains a field, add it to src/io/params_yaml.cpp
  // and here.
  EXPECT_EQ(field_lines(plane_ground::io::to_yaml(PlaneFitParams{})), 3u + 7u + 34u);
  EXPECT_EQ(field_lines(plane_ground::io::to_yaml(RansacParams{})), 5u);
  EXPECT_EQ(field_lines(plane_ground::io::to_yaml(GpfParams{})), 3u + 8u);
}

TEST(ParamsYaml, PartialFileKeepsOtherFields) {
  PlaneFitParams p;
  p.max_height_step_m = 0.7f;
  plane_ground::io::from_yaml("distance_threshold_m: 0.25\nlayout:\n  min_range_m: 2.0\n", p);
  EXPECT_EQ(p.distance_threshold_m, 0.25f);
  EXPECT_EQ(p.layout.min_range_m, 2.0f);
  EXPECT_EQ(p.max_height_step_m, 0.7f);
  EXPECT_EQ(p.layout.zones.size(), AreaLayout{}.zones.size());
  plane_ground::io::from_yaml("", p);  // an empty file changes nothing
  EXPECT_EQ(p.distance_threshold_m, 0.25f);
}

std::string error_of(const std::string& yaml) {
  PlaneFitParams p;
  const PlaneFitParams before = p;
  try {
    plane_ground::io::from_yaml(yaml, p, "cfg.yaml");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(p.sensor_height_m, before.sensor_height_m) << "params changed by a failed read";
    EXPECT_EQ(p.distance_threshold_m, before.distance_threshold_m);
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << yaml;
  return {};
}

TEST(ParamsYaml, UnknownKeysAreErrorsNamingTheKey) {
  std::string e = error_of("distance_threshold_m: 0.2\ndistance_treshold_m: 0.3\n");
  EXPECT_NE(e.find("cfg.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'distance_treshold_m'"), std::string::npos) << e;
  EXPECT_NE(e.find(":2:"), std::string::npos) << "line number missing: " << e;
  e = error_of("layout:\n  max_range_m: 70\n");
  EXPECT_NE(e.find("'layout.max_range_m'"), std::string::npos) << e;
  e = error_of("layout:\n  zones:\n    - {outer_radius_m: 20, rings: 2, sectors: 8, tilt: 1}\n");
  EXPECT_NE(e.find("'layout.zones[0].tilt'"), std::string::npos) << e;
  e = error_of("sensor_pose:\n  z_m: 1.7\n  heading_deg: 3\n");
  EXPECT_NE(e.find("'sensor_pose.heading_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << "line number missing: " << e;
}

TEST(ParamsYaml, BadValuesAreErrorsNamingTheKey) {
  std::string e = error_of("sensor_height_m: tall\n");
  EXPECT_NE(e.find("'sensor_height_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("tall"), std::string::npos) << e;
  e = error_of("fit_iterations: -3\n");
  EXPECT_NE(e.find("'fit_iterations'"), std::string::npos) << e;
  e = error_of("fit_iterations: 2.5\n");
  EXPECT_NE(e.find("'fit_iterations'"), std::string::npos) << e;
  e = error_of("enable_normal_screening: maybe\n");
  EXPECT_NE(e.find("'enable_normal_screening'"), std::string::npos) << e;
  e = error_of("num_threads: [1, 2]\n");
  EXPECT_NE(e.find("'num_threads'"), std::string::npos) << e;
  e = error_of("distance_threshold_m:\n");
  EXPECT_NE(e.find("'distance_threshold_m'"), std::string::npos) << e;
  e = error_of("layout:\n  zones:\n    - {outer_radius_m: 20, rings: 2}\n");
  EXPECT_NE(e.find("'layout.zones[0].sectors'"), std::string::npos) << e;
  e = error_of("layout:\n  zones:\n    - {outer_radius_m: 20, rings: x, sectors: 2}\n");
  EXPECT_NE(e.find("'layout.zones[0].rings'"), std::string::npos) << e;
  e = error_of("distance_threshold_m: 0.2\nmount_estimation: guess\n");
  EXPECT_NE(e.find("cfg.yaml:2: key 'mount_estimation': expected estimate or fixed, got 'guess'"),
            std::string::npos)
      << e;
  e = error_of("mount_estimation: [estimate]\n");
  EXPECT_NE(e.find("'mount_estimation'"), std::string::npos) << e;
  e = error_of("sensor_pose: 1.73\n");
  EXPECT_NE(e.find("'sensor_pose'"), std::string::npos) << e;
  e = error_of("sensor_pose:\n  pitch_deg: steep\n");
  EXPECT_NE(e.find("'sensor_pose.pitch_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find("steep"), std::string::npos) << e;
  e = error_of("sensor_pose:\n  z_m: .inf\n");  // well-typed, but validate() rejects it
  EXPECT_NE(e.find("sensor_pose"), std::string::npos) << e;
  // Well-typed but unusable: validate() names the field.
  e = error_of("max_normal_angle_deg: 120\n");
  EXPECT_NE(e.find("max_normal_angle_deg"), std::string::npos) << e;
  e = error_of("sensor_height_m: .nan\n");
  EXPECT_NE(e.find("sensor_height_m"), std::string::npos) << e;
}

TEST(ParamsYaml, MalformedYamlIsAnErrorNamingTheSource) {
  std::string e = error_of("a: [1, 2\n");
  EXPECT_NE(e.find("cfg.yaml"), std::string::npos) << e;
  e = error_of("- 1\n- 2\n");
  EXPECT_NE(e.find("mapping"), std::string::npos) << e;
}

TEST(ParamsYaml, BaselineErrorsNameTheirKeys) {
  GpfParams g;
  try {
    plane_ground::io::from_yaml("iterations: 0\n", g, "g.yaml");
    ADD_FAILURE() << "iterations 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("iterations"), std::string::npos) << e.what();
  }
  RansacParams r;
  try {
    plane_ground::io::from_yaml("max_iteration: 5\n", r, "r.yaml");
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'max_iteration'"), std::string::npos) << e.what();
  }
}

TEST(ParamsYaml, MissingFileIsAnErrorNamingIt) {
  try {
    plane_ground::io::read_text_file("/nonexistent/params.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/params.yaml"), std::string::npos);
  }
}

}  // namespace
