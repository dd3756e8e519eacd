// Tests of the LiDAR simulator (plane_ground_sim): determinism, geometry, sensor models (spinning
// and non-repetitive patterns), scenarios.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "plane_ground/sim/simulator.h"

namespace sim = plane_ground::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

sim::Scene flat_scene() {
  sim::Scene s;
  s.flat_ground();
  return s;
}

std::size_t count_label(const sim::Scan& scan, std::uint32_t l) {
  return static_cast<std::size_t>(std::count(scan.labels.begin(), scan.labels.end(), l));
}

bool same_bytes(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Direction of point i in the sensor frame, degrees (azimuth from +x towards +y, elevation up).
// Range noise acts along the ray, so these are the ray's angles up to float rounding.
double azimuth_deg(const sim::Scan& scan, std::size_t i) {
  return std::atan2(scan.xyz[3 * i + 1], scan.xyz[3 * i]) * 180.0 / kPi;
}
double elevation_deg(const sim::Scan& scan, std::size_t i) {
  const double x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1], z = scan.xyz[3 * i + 2];
  return std::atan2(z, std::hypot(x, y)) * 180.0 / kPi;
}

// Angle between the directions of point k of scans a and b, degrees.
double angle_between_deg(const sim::Scan& a, const sim::Scan& b, std::size_t k) {
  const float* p = &a.xyz[3 * k];
  const float* q = &b.xyz[3 * k];
  const double cross = std::hypot(std::hypot(p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2]),
                                  p[0] * q[1] - p[1] * q[0]);
  const double dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
  return std::atan2(cross, dot) * 180.0 / kPi;
}

// Returns of a scan (organized scans hold NaN for the rays without one).
std::size_t count_returns(const sim::Scan& scan) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) n += !std::isnan(scan.xyz[3 * i]);
  return n;
}

// Distinct 0.25 x 0.25 deg (azimuth x elevation) cells holding a return: how much of the field a
// scan covers.
std::size_t occupied_cells(const sim::Scan& scan) {
  std::set<long> cells;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const long a = static_cast<long>(std::floor((azimuth_deg(scan, i) + 180.0) / 0.25));
    const long e = static_cast<long>(std::floor((elevation_deg(scan, i) + 90.0) / 0.25));
    cells.insert(a * 1000 + e);
  }
  return cells.size();
}

// The sensor inside a box of 100 m tall walls half_side_m away in x and y: every ray of a field up
// to ~60 deg above the horizon hits something, so a scan shows the whole field.
sim::Scene walled_scene(float half_side_m) {
  sim::Scene s;
  s.flat_ground();
  const float h = half_side_m;
  s.wall(h, -h, h, h, 100.f).wall(-h, -h, -h, h, 100.f);
  s.wall(-h, h, h, h, 100.f).wall(-h, -h, h, -h, 100.f);
  return s;
}

sim::SensorModel noiseless(sim::SensorModel s) {
  s.range_noise_m = 0.f;
  s.dropout_probability = 0.f;
  return s;
}

}  // namespace

TEST(Simulator, SameSeedGivesByteIdenticalScans) {
  const auto sc = sim::scenario("urban_flat");
  const sim::Scan a = sim::simulate(sc, 42), b = sim::simulate(sc, 42);
  ASSERT_GT(a.size(), 0u);
  EXPECT_TRUE(same_bytes(a.xyz, b.xyz));  // memcmp: NaNs and -0 included
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.width, b.width);
}

TEST(Simulator, DifferentSeedsGiveDifferentNoise) {
  const auto sc = sim::scenario("urban_flat");
  const sim::Scan a = sim::simulate(sc, 1), b = sim::simulate(sc, 2);
  EXPECT_FALSE(same_bytes(a.xyz, b.xyz));
  // Same scene, so the counts differ only by dropout noise (a few %).
  EXPECT_NEAR(static_cast<double>(a.size()), static_cast<double>(b.size()), 0.01 * a.size());
}

TEST(Simulator, FlatGroundIsAtMinusMountHeightWithinNoise) {
  auto sensor = sim::sensor_model("hdl64");
  sim::Mount mount;
  mount.height_m = 1.73f;
  sim::Scene scene = flat_scene();  // no reflections: every point is ground
  const sim::Scan scan = sim::simulate(scene, sensor, mount, 7);
  ASSERT_GT(scan.size(), 100000u);
  // Noise is along the ray (1.5 cm sigma), so |dz| <= |noise|: 6 sigma bounds every point.
  double sum = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(scan.labels[i], sim::label::kRoad);
    ASSERT_NEAR(scan.xyz[3 * i + 2], -1.73f, 6 * sensor.range_noise_m) << "point " << i;
    sum += scan.xyz[3 * i + 2];
  }
  EXPECT_NEAR(sum / scan.size(), -1.73, 1e-3);
}

TEST(Simulator, NoiselessFlatGroundMatchesTheBeamGeometry) {
  auto sensor = sim::sensor_model("vlp16");
  sensor.range_noise_m = 0.f;
  sensor.dropout_probability = 0.f;
  const sim::Scan scan = sim::simulate(flat_scene(), sensor, sim::Mount{}, 3);
  // VLP-16 beams below the horizon: -1, -3, ..., -15 deg; -1 deg lands at 99.1 m < 100 m.
  EXPECT_EQ(scan.size(), 8u * 1800u);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1], z = scan.xyz[3 * i + 2];
    ASSERT_NEAR(z, -1.73f, 1e-4f);
    const double el = std::atan2(-z, std::hypot(x, y)) * 180.0 / kPi;
    ASSERT_NEAR(std::fmod(el, 2.0), 1.0, 1e-3) << "elevation " << el;  // odd degrees only
  }
}

TEST(Simulator, PointCountsArePlausiblePerSensor) {
  const sim::Scene street = sim::scenario("urban_flat").scene;
  const sim::Mount mount;
  const auto n = [&](const char* name) {
    return sim::simulate(street, sim::sensor_model(name), mount, 1).size();
  };
  const std::size_t hdl64 = n("hdl64"), vlp16 = n("vlp16");
  EXPECT_GT(hdl64, 100000u);
  EXPECT_LT(hdl64, 128000u);  // 64 x 2000 rays
  EXPECT_GT(vlp16, 20000u);
  EXPECT_LT(vlp16, 30000u);
  EXPECT_GT(n("hdl32"), 20000u);
  // Flat ground alone: 56 of 64 HDL-64 beams reach the ground within 120 m.
  EXPECT_GT(sim::simulate(flat_scene(), sim::sensor_model("hdl64"), mount, 1).size(), 100000u);
}

TEST(Simulator, OrganizedOusterHasNanForMisses) {
  const auto sc = sim::scenario("ouster128_organized");
  const sim::Scan scan = sim::simulate(sc, 5);
  EXPECT_EQ(scan.height, 128u);
  EXPECT_EQ(scan.width, static_cast<std::uint32_t>(sc.sensor.azimuth_steps));
  ASSERT_EQ(static_cast<std::size_t>(scan.width) * scan.height, scan.size());
  ASSERT_EQ(scan.xyz.size(), 3 * scan.size());
  std::size_t nan = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const bool miss = std::isnan(scan.xyz[3 * i]);
    EXPECT_EQ(miss, std::isnan(scan.xyz[3 * i + 2]));
    if (miss) {
      ++nan;
      EXPECT_EQ(scan.labels[i], sim::label::kUnlabeled);
    } else {
      EXPECT_NE(scan.labels[i], sim::label::kUnlabeled);
    }
  }
  // The sky (the top beams) gives no return; the ground does.
  EXPECT_GT(nan, scan.size() / 10);
  EXPECT_LT(nan, scan.size() / 2);
  // Row 0 is the top beam: the last row (-22.5 deg) sees the road everywhere except where blocked.
  std::size_t last_row_valid = 0;
  for (std::uint32_t c = 0; c < scan.width; ++c)
    last_row_valid += !std::isnan(scan.xyz[3 * ((scan.height - 1) * scan.width + c)]);
  EXPECT_GT(last_row_valid, scan.width * 9 / 10);
}

TEST(Simulator, OrganizedColumnsFollowTheDocumentedAzimuth) {
  auto sensor = sim::sensor_model("os128");
  sensor.dropout_probability = 0.f;
  const sim::Scan scan = sim::simulate(flat_scene(), sensor, sim::Mount{}, 1);
  const std::uint32_t row = scan.height - 1, w = scan.width;
  const float* back = &scan.xyz[3 * (row * w + 0)];
  const float* fwd = &scan.xyz[3 * (row * w + w / 2)];
  const float* left = &scan.xyz[3 * (row * w + 3 * w / 4)];  // azimuth 180 - 270 = -90 deg
  EXPECT_LT(back[0], 0.f);
  EXPECT_GT(fwd[0], 0.f);
  EXPECT_LT(left[1], 0.f);
  EXPECT_NEAR(fwd[1], 0.f, 1e-3f);
}

TEST(Simulator, WallCloseHasBuildingPointsOneMetreAway) {
  const sim::Scan scan = sim::simulate(sim::scenario("wall_close"), 3);
  std::size_t on_wall = 0;
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (scan.labels[i] == sim::label::kBuilding && std::fabs(scan.xyz[3 * i + 1] - 1.0f) < 0.05f)
      ++on_wall;
  EXPECT_GT(on_wall, 10000u);
}

TEST(Simulator, TerrainHeightMatchesSlopeAngle) {
  sim::Scene s;
  s.flat_ground(sim::label::kTerrain).slope(10.f, 5.f, 90.f);  // rising along +y beyond y = 5 m
  EXPECT_FLOAT_EQ(s.terrain_height(30.f, 4.f), 0.f);
  EXPECT_NEAR(s.terrain_height(-7.f, 25.f), 20.f * std::tan(10.f * kPi / 180.f), 1e-5);
  EXPECT_NEAR(s.terrain_height(0.f, 15.f) - s.terrain_height(0.f, 14.f), std::tan(10 * kPi / 180),
              1e-5);
  // The simulated points lie on that slope.
  auto sensor = sim::sensor_model("hdl64");
  sensor.range_noise_m = 0.f;
  const sim::Scan scan = sim::simulate(s, sensor, sim::Mount{}, 1);
  std::size_t on_slope = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1], z = scan.xyz[3 * i + 2] + 1.73f;
    ASSERT_NEAR(z, s.terrain_height(x, y), 5e-3f) << x << " " << y;
    on_slope += y > 6.f;
  }
  EXPECT_GT(on_slope, 10000u);
}

TEST(Simulator, TerrainPiecesAddUp) {
  sim::Scene s;
  s.flat_ground().curb(4.f, 0.15f).pothole(10.f, 0.f, 1.f, 0.2f).ramp(20.f, 30.f, 1.f);
  EXPECT_FLOAT_EQ(s.terrain_height(0.f, 0.f), 0.f);
  EXPECT_FLOAT_EQ(s.terrain_height(0.f, 5.f), 0.15f);
  EXPECT_FLOAT_EQ(s.terrain_height(10.f, 0.f), -0.2f);
  EXPECT_FLOAT_EQ(s.terrain_height(25.f, 5.f), 0.5f + 0.15f);
  EXPECT_FLOAT_EQ(s.terrain_height(50.f, 0.f), 1.f);
  EXPECT_EQ(s.ground_label(0.f, 5.f), sim::label::kSidewalk);
  EXPECT_EQ(s.ground_label(0.f, -5.f), sim::label::kRoad);
  s.ground_patch(-1.f, -1.f, 1.f, 1.f, sim::label::kParking);
  EXPECT_EQ(s.ground_label(0.f, 0.f), sim::label::kParking);
}

TEST(Simulator, CurbFacesAreSidewalkAndTheRoadStopsAtTheCurb) {
  sim::Scene s;
  s.flat_ground().curb(-4.f, 0.2f);
  auto sensor = sim::sensor_model("hdl64");
  sensor.range_noise_m = 0.f;
  const sim::Scan scan = sim::simulate(s, sensor, sim::Mount{}, 1);
  std::size_t face = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float y = scan.xyz[3 * i + 1], z = scan.xyz[3 * i + 2] + 1.73f;
    if (scan.labels[i] == sim::label::kRoad) {
      ASSERT_GE(y, -4.001f);
      ASSERT_NEAR(z, 0.f, 1e-3f);
    } else {
      ASSERT_EQ(scan.labels[i], sim::label::kSidewalk);
      ASSERT_LE(y, -3.999f);
      face += z < 0.199f;  // on the vertical face, below the sidewalk top
    }
  }
  EXPECT_GT(face, 100u);
}

TEST(Simulator, RollingHillsStayWithinAmplitude) {
  sim::Scene s;
  s.rolling_hills(1.5f, 30.f, 9);
  float lo = 1e9f, hi = -1e9f;
  for (float x = -100; x <= 100; x += 1.7f)
    for (float y = -100; y <= 100; y += 1.3f) {
      lo = std::min(lo, s.terrain_height(x, y));
      hi = std::max(hi, s.terrain_height(x, y));
    }
  EXPECT_LE(hi, 1.5f);
  EXPECT_GE(lo, -1.5f);
  EXPECT_GT(hi - lo, 1.5f);  // genuinely hilly
}

TEST(Simulator, HillsPointsLieOnTheTerrain) {
  const auto sc = sim::scenario("hills");
  auto sensor = sc.sensor;
  sensor.range_noise_m = 0.f;
  sim::Scene scene = sc.scene;
  scene.reflections(0.f);
  const sim::Scan scan = sim::simulate(scene, sensor, sc.mount, 1);
  const float z0 = scene.terrain_height(0.f, 0.f) + sc.mount.height_m;
  std::size_t ground = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!sim::is_ground_label(scan.labels[i])) continue;
    const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1];
    ASSERT_NEAR(scan.xyz[3 * i + 2] + z0, scene.terrain_height(x, y), 5e-3f);
    ++ground;
  }
  EXPECT_GT(ground, 50000u);
}

TEST(Simulator, ReflectionsAreBelowTheGround) {
  sim::Scene s = flat_scene();
  s.reflections(0.05f);
  auto sensor = sim::sensor_model("hdl64");
  const sim::Scan scan = sim::simulate(s, sensor, sim::Mount{}, 11);
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.labels[i] != sim::label::kOutlier) continue;
    ++outliers;
    ASSERT_LT(scan.xyz[3 * i + 2], -1.73f - 0.45f);
    ASSERT_GT(scan.xyz[3 * i + 2], -1.73f - 3.1f);
  }
  EXPECT_NEAR(static_cast<double>(outliers) / scan.size(), 0.05, 0.01);
}

TEST(Simulator, TiltedMountTiltsTheGroundInTheSensorFrame) {
  const auto sc = sim::scenario("tilted_5deg");
  sim::Scene scene = flat_scene();
  auto sensor = sc.sensor;
  sensor.range_noise_m = 0.f;
  const sim::Scan scan = sim::simulate(scene, sensor, sc.mount, 1);
  // Ground points satisfy n . p = -h with n = world up in the sensor frame.
  const double p = sc.mount.pitch_deg * kPi / 180, r = sc.mount.roll_deg * kPi / 180;
  const double nx = -std::sin(p), ny = std::cos(p) * std::sin(r), nz = std::cos(p) * std::cos(r);
  ASSERT_GT(std::acos(nz) * 180 / kPi, 4.9);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double d = nx * scan.xyz[3 * i] + ny * scan.xyz[3 * i + 1] + nz * scan.xyz[3 * i + 2];
    ASSERT_NEAR(d, -1.73, 2e-3);
  }
  // A positive pitch tips +x down: ground ahead is higher in the sensor frame than behind.
  double ahead = 0, behind = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (std::hypot(scan.xyz[3 * i], scan.xyz[3 * i + 1]) > 10) continue;
    (scan.xyz[3 * i] > 0 ? ahead : behind) += scan.xyz[3 * i + 2] > -1.73f ? 1 : 0;
  }
  EXPECT_GT(ahead, behind);
}

TEST(Simulator, ObjectsAreHitAnalytically) {
  sim::Scene s;
  s.flat_ground().box(10.f, 0.f, 2.f, 2.f, 3.f, 0.f, sim::label::kCar);
  s.pole(0.f, 8.f, 0.2f, 5.f);
  auto sensor = sim::sensor_model("hdl64");
  sensor.range_noise_m = 0.f;
  const sim::Scan scan = sim::simulate(s, sensor, sim::Mount{}, 1);
  std::size_t car = 0, pole = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1];
    if (scan.labels[i] == sim::label::kCar) {
      ++car;
      ASSERT_NEAR(x, 9.f, 1e-3f);  // the face towards the sensor
    } else if (scan.labels[i] == sim::label::kPole) {
      ++pole;
      ASSERT_NEAR(std::hypot(x, y - 8.f), 0.2f, 1e-3f);
    }
  }
  EXPECT_GT(car, 500u);
  EXPECT_GT(pole, 20u);
  // Nothing behind the box on the ground: it casts a shadow.
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (scan.labels[i] == sim::label::kRoad) {
      const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1];
      ASSERT_FALSE(x > 11.f && x < 20.f && std::fabs(y) < 0.5f) << x << " " << y;
    }
}

TEST(Simulator, EveryScenarioSimulates) {
  for (const auto& name : sim::scenario_names()) {
    const auto sc = sim::scenario(name);
    EXPECT_EQ(sc.name, name);
    EXPECT_FALSE(sc.description.empty());
    const sim::Scan scan = sim::simulate(sc, 1);
    EXPECT_GT(scan.size(), 10000u) << name;
    EXPECT_EQ(scan.xyz.size(), 3 * scan.size()) << name;
    EXPECT_EQ(static_cast<std::size_t>(scan.width) * scan.height, scan.size()) << name;
    std::size_t ground = 0;
    for (auto l : scan.labels) ground += sim::is_ground_label(l);
    EXPECT_GT(ground, 2000u) << name;
  }
}

TEST(Simulator, CrowdedAndFarSparseHideTheNearGround) {
  const auto near_ground = [](const sim::Scan& scan, float r) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < scan.size(); ++i)
      n += sim::is_ground_label(scan.labels[i]) &&
           std::hypot(scan.xyz[3 * i], scan.xyz[3 * i + 1]) < r;
    return n;
  };
  const std::size_t urban = near_ground(sim::simulate(sim::scenario("urban_flat"), 1), 20.f);
  EXPECT_LT(near_ground(sim::simulate(sim::scenario("crowded"), 1), 20.f), urban / 10);
  EXPECT_LT(near_ground(sim::simulate(sim::scenario("far_sparse"), 1), 20.f), urban / 10);
  EXPECT_GT(count_label(sim::simulate(sim::scenario("crowded"), 1), sim::label::kCar), 20000u);
}

TEST(Simulator, UnknownNamesThrowNamingThem) {
  try {
    sim::scenario("no_such_scene");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene"), std::string::npos);
  }
  try {
    sim::sensor_model("hdl65");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hdl65"), std::string::npos);
  }
  for (const auto& name : sim::sensor_names()) EXPECT_NO_THROW(sim::sensor_model(name));
}

TEST(Simulator, InvalidSensorsAndMountsThrow) {
  auto sensor = sim::sensor_model("vlp16");
  sensor.azimuth_steps = 0;
  EXPECT_THROW(sim::simulate(flat_scene(), sensor, sim::Mount{}, 1), std::invalid_argument);
  sensor = sim::sensor_model("vlp16");
  sensor.beam_elevations_deg.clear();
  EXPECT_THROW(sim::simulate(flat_scene(), sensor, sim::Mount{}, 1), std::invalid_argument);
  sim::Mount m;
  m.height_m = 0.f;
  EXPECT_THROW(sim::simulate(flat_scene(), sim::sensor_model("vlp16"), m, 1),
               std::invalid_argument);
  EXPECT_THROW(sim::Scene().pole(0, 0, -1.f, 2.f), std::invalid_argument);
}

TEST(Simulator, DenseSensorGivesMillionsOfPoints) {
  auto sensor = sim::sensor_model("os128");
  sensor.azimuth_steps = 16384;
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat").scene, sensor, sim::Mount{}, 1);
  ASSERT_EQ(scan.size(), 128u * 16384u);  // organized: every ray has a slot
  std::size_t returns = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) returns += !std::isnan(scan.xyz[3 * i]);
  EXPECT_GT(returns, 1500000u);
}

// ---- sensor models: the newer spinning ones, partial fields, non-repetitive patterns ----------

TEST(SensorModels, NamesAreStableAndTheUnknownNameErrorListsThem) {
  const std::vector<std::string> expected = {"hdl64",  "hdl32",    "vlp16",   "os128",
                                             "vlp32c", "os64",     "os0_128", "pandar64",
                                             "xt32",   "helios32", "avia",    "mid360"};
  EXPECT_EQ(sim::sensor_names(), expected);
  try {
    sim::sensor_model("mid70");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const auto& name : expected) EXPECT_NE(what.find(name), std::string::npos) << name;
  }
  for (const auto& name : expected) EXPECT_EQ(sim::sensor_model(name).name, name);
}

TEST(SensorModels, SpinningTablesMatchTheirDatasheetFields) {
  struct Expect {
    const char* name;
    std::size_t beams;
    float top_deg, bottom_deg;
    int steps;
  };
  for (const Expect& e :
       {Expect{"vlp32c", 32, 15.f, -25.f, 1800}, Expect{"os64", 64, 22.5f, -22.5f, 1024},
        Expect{"os0_128", 128, 45.f, -45.f, 2048}, Expect{"pandar64", 64, 15.f, -25.f, 1800},
        Expect{"xt32", 32, 15.f, -16.f, 2000}, Expect{"helios32", 32, 15.f, -55.f, 1800}}) {
    const auto s = sim::sensor_model(e.name);
    ASSERT_EQ(s.beam_elevations_deg.size(), e.beams) << e.name;
    EXPECT_FLOAT_EQ(s.beam_elevations_deg.front(), e.top_deg) << e.name;
    EXPECT_FLOAT_EQ(s.beam_elevations_deg.back(), e.bottom_deg) << e.name;
    EXPECT_EQ(s.azimuth_steps, e.steps) << e.name;
    EXPECT_TRUE(std::is_sorted(s.beam_elevations_deg.rbegin(), s.beam_elevations_deg.rend()))
        << e.name << ": beams are listed from the top down";
    EXPECT_NO_THROW(s.validate()) << e.name;
  }
  // The non-uniform tables are densest around the horizon.
  const auto min_gap_near = [](const char* name, float lo, float hi) {
    const auto b = sim::sensor_model(name).beam_elevations_deg;
    double gap = 1e9;
    for (std::size_t i = 1; i < b.size(); ++i)
      if (b[i] >= lo && b[i - 1] <= hi) gap = std::min(gap, double(b[i - 1] - b[i]));
    return gap;
  };
  EXPECT_NEAR(min_gap_near("vlp32c", -4.f, 1.7f), 0.333, 0.01);
  EXPECT_NEAR(min_gap_near("pandar64", -6.f, 2.f), 1.0 / 6.0, 0.01);
  EXPECT_GT(min_gap_near("pandar64", -25.f, -14.f), 0.99);  // 1 deg and coarser further down
  EXPECT_GT(min_gap_near("helios32", -55.f, -20.f), 3.0);   // coarse far below the horizon
  EXPECT_LT(min_gap_near("helios32", -8.f, 4.f), 1.4);
  EXPECT_TRUE(sim::sensor_model("os64").organized);
  EXPECT_TRUE(sim::sensor_model("os0_128").organized);
  EXPECT_FLOAT_EQ(sim::sensor_model("os0_128").max_range_m, 50.f);
}

TEST(SensorModels, EverySensorSimulatesFlatGround) {
  const sim::Scene ground = flat_scene();
  const sim::Mount mount;  // 1.73 m
  for (const auto& name : sim::sensor_names()) {
    const sim::SensorModel sensor = sim::sensor_model(name);
    const sim::Scan exact = sim::simulate(ground, noiseless(sensor), mount, 1);
    const std::size_t returns = count_returns(exact);
    if (sensor.pattern == sim::ScanPattern::kSpinning) {
      // Without noise or dropout, every beam whose ground hit lies within range returns at every
      // azimuth step, and no other does.
      std::size_t beams = 0;
      for (float el : sensor.beam_elevations_deg) {
        if (el >= 0.f) continue;
        const double range = mount.height_m / std::sin(-el * kPi / 180.0);
        beams += range >= sensor.min_range_m && range <= sensor.max_range_m;
      }
      EXPECT_EQ(returns, beams * sensor.azimuth_steps) << name;
    } else {
      // Only the part of the field that sees the ground within max range (1.73 / sin(el) <= max):
      // for the rosette, symmetric about the horizon, half its rays less the dense band within
      // 0.52 deg below the horizon; for the Mid-360's uniform elevation sweep, (7 - 1.42) / 59.
      const double rays = static_cast<double>(sensor.ray_count());
      const double fraction =
          sensor.pattern == sim::ScanPattern::kRosette ? 0.48 : (7.0 - 1.42) / 59.0;
      EXPECT_NEAR(returns, fraction * rays, 0.05 * fraction * rays) << name;
    }
    EXPECT_GT(returns, 1500u) << name;
    for (std::size_t i = 0; i < exact.size(); ++i) {
      if (std::isnan(exact.xyz[3 * i])) continue;
      ASSERT_EQ(exact.labels[i], sim::label::kRoad) << name;
      ASSERT_NEAR(exact.xyz[3 * i + 2], -mount.height_m, 1e-3f) << name << " point " << i;
    }
    // With the model's own noise and dropout: the same geometry, a dropout's worth fewer points.
    const sim::Scan noisy = sim::simulate(ground, sensor, mount, 1);
    EXPECT_NEAR(count_returns(noisy), returns * (1.0 - sensor.dropout_probability),
                0.01 * returns + 20)
        << name;
  }
}

TEST(SensorModels, EverySensorGivesAPlausibleStreetScan) {
  const sim::Scene street = sim::scenario("urban_flat").scene;
  for (const auto& name : sim::sensor_names()) {
    const sim::SensorModel sensor = sim::sensor_model(name);
    const sim::Scan scan = sim::simulate(street, sensor, sim::Mount{}, 1);
    const double rays = static_cast<double>(sensor.ray_count());
    const std::size_t returns = count_returns(scan);
    // Buildings, cars and the road catch most rays; the sky and the far road beyond range do not.
    EXPECT_GT(returns, 0.4 * rays) << name;
    EXPECT_LT(returns, (1.0 - 0.5 * sensor.dropout_probability) * rays) << name;
    if (sensor.organized) {
      EXPECT_EQ(scan.width, static_cast<std::uint32_t>(sensor.azimuth_steps)) << name;
      EXPECT_EQ(scan.height, sensor.beam_elevations_deg.size()) << name;
    } else {
      EXPECT_EQ(scan.width, scan.size()) << name;
      EXPECT_EQ(scan.height, 1u) << name;
    }
    std::size_t ground = 0;
    for (auto l : scan.labels) ground += sim::is_ground_label(l);
    // Some of it is road, even for the Mid-360, whose ground starts 14 m out where the buildings
    // 10-16 m away hide most of it (~3 % of its rays).
    EXPECT_GT(ground, 0.02 * rays) << name;
    const sim::Scan again = sim::simulate(street, sensor, sim::Mount{}, 1);
    EXPECT_TRUE(same_bytes(scan.xyz, again.xyz)) << name;
    EXPECT_EQ(scan.labels, again.labels) << name;
  }
}

TEST(SensorModels, SpinningForwardFieldKeepsOnlyThoseAzimuths) {
  auto sensor = noiseless(sim::sensor_model("vlp16"));
  sensor.horizontal_fov_deg = 90.f;
  sensor.azimuth_steps = 450;  // 0.2 deg over the 90 deg field
  const sim::Scan scan = sim::simulate(flat_scene(), sensor, sim::Mount{}, 3);
  EXPECT_EQ(scan.size(), 8u * 450u);  // the 8 beams below the horizon, as over 360 deg
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double az = azimuth_deg(scan, i);
    ASSERT_GT(scan.xyz[3 * i], 0.f);
    lo = std::min(lo, az);
    hi = std::max(hi, az);
  }
  EXPECT_NEAR(hi, 45.0, 1e-3);         // column 0: the left edge
  EXPECT_NEAR(lo, -45.0 + 0.2, 1e-3);  // the right edge is not reached (half-open field)

  // Organized: a forward half of an OS1-64 has its columns sweeping from +90 (left) to -90 deg.
  auto ouster = noiseless(sim::sensor_model("os64"));
  ouster.horizontal_fov_deg = 180.f;
  const sim::Scan half = sim::simulate(flat_scene(), ouster, sim::Mount{}, 1);
  ASSERT_EQ(half.width, 1024u);
  ASSERT_EQ(half.height, 64u);
  const std::size_t row = 63 * 1024;  // the lowest beam, which sees the road everywhere
  const auto az_of_column = [&](std::size_t c) { return azimuth_deg(half, row + c); };
  EXPECT_NEAR(az_of_column(0), 90.0, 1e-3);
  EXPECT_NEAR(az_of_column(512), 0.0, 1e-3);
  EXPECT_NEAR(az_of_column(768), -45.0, 1e-3);
  EXPECT_NEAR(az_of_column(1) - az_of_column(0), -180.0 / 1024, 1e-3);
}

TEST(SensorModels, AviaRaysStayInItsForwardRosette) {
  const auto sensor = sim::sensor_model("avia");
  ASSERT_EQ(sensor.ray_count(), 24000u);  // 240,000 points/s x 0.1 s
  const sim::Scan scan = sim::simulate(walled_scene(20.f), sensor, sim::Mount{}, 5);
  // Every ray hits a wall or the ground: all of them but the dropouts return.
  EXPECT_NEAR(scan.size(), 24000 * (1 - sensor.dropout_probability), 200);
  constexpr double kHalfAzimuth = 35.2, kHalfElevation = 38.6, kTol = 1e-3;
  double az_lo = 1e9, az_hi = -1e9, el_lo = 1e9, el_hi = -1e9;
  std::size_t centre = 0, mid_ring = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_GT(scan.xyz[3 * i], 0.f) << "the Avia looks forward";
    const double az = azimuth_deg(scan, i), el = elevation_deg(scan, i);
    ASSERT_LE(std::fabs(az), kHalfAzimuth + kTol);
    ASSERT_LE(std::fabs(el), kHalfElevation + kTol);
    // The rosette fills the ellipse inscribed in the field.
    const double r = std::hypot(az / kHalfAzimuth, el / kHalfElevation);
    ASSERT_LE(r, 1.0 + kTol);
    centre += r < 0.1;
    mid_ring += r >= 0.45 && r < 0.55;
    az_lo = std::min(az_lo, az);
    az_hi = std::max(az_hi, az);
    el_lo = std::min(el_lo, el);
    el_hi = std::max(el_hi, el);
  }
  // One 0.1 s frame already spans the field...
  EXPECT_GT(az_hi, 34.0);
  EXPECT_LT(az_lo, -34.0);
  EXPECT_GT(el_hi, 37.5);
  EXPECT_LT(el_lo, -37.5);
  // ... and, as a rosette does, is densest at its centre: per unit area (the disc r < 0.1 has
  // 0.01 pi, the ring 0.45-0.55 has 0.1 pi), the centre holds several times the mid-field density.
  EXPECT_GT(centre / 0.01, 3.0 * mid_ring / 0.1);
}

TEST(SensorModels, Mid360RaysSpanItsElevationBand) {
  const auto sensor = sim::sensor_model("mid360");
  ASSERT_EQ(sensor.ray_count(), 20000u);  // 200,000 points/s x 0.1 s
  const sim::Scan scan = sim::simulate(walled_scene(20.f), sensor, sim::Mount{}, 5);
  EXPECT_NEAR(scan.size(), 20000 * (1 - sensor.dropout_probability), 200);
  double el_lo = 1e9, el_hi = -1e9;
  std::size_t per_octant[8] = {};
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double el = elevation_deg(scan, i);
    ASSERT_GE(el, -7.0 - 1e-3);
    ASSERT_LE(el, 52.0 + 1e-3);
    el_lo = std::min(el_lo, el);
    el_hi = std::max(el_hi, el);
    ++per_octant[std::min(7, static_cast<int>((azimuth_deg(scan, i) + 180.0) / 45.0))];
  }
  EXPECT_LT(el_lo, -6.9);
  EXPECT_GT(el_hi, 51.9);
  // The azimuth sweeps the full circle steadily: each 45 deg octant gets an eighth of the rays.
  for (std::size_t n : per_octant) EXPECT_NEAR(n, scan.size() / 8.0, scan.size() / 80.0);
}

TEST(SensorModels, Mid360SeesNoGroundNearerThanFourteenMetres) {
  auto sensor = sim::sensor_model("mid360");
  sensor.frame_time_s = 1.f;  // 200k rays: the lowest elevations are sampled many times over
  sim::Mount mount;
  mount.height_m = 1.7f;
  const sim::Scan scan = sim::simulate(flat_scene(), sensor, mount, 2);
  ASSERT_GT(scan.size(), 10000u);
  // The lowest ray is 7 deg down: the ground starts at 1.7 / tan(7 deg) = 13.85 m.
  double nearest = 1e9;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(scan.labels[i], sim::label::kRoad);
    nearest = std::min<double>(nearest, std::hypot(scan.xyz[3 * i], scan.xyz[3 * i + 1]));
  }
  EXPECT_GE(nearest, 13.5);
  EXPECT_LT(nearest, 14.0);  // and the band's lower edge is really reached
}

TEST(SensorModels, LongerIntegrationFillsInThePattern) {
  for (const char* name : {"avia", "mid360"}) {
    auto frame = sim::sensor_model(name);
    auto second = frame;
    second.frame_time_s = 1.f;
    EXPECT_EQ(second.ray_count(), 10 * frame.ray_count()) << name;
    const sim::Scan a = sim::simulate(flat_scene(), frame, sim::Mount{}, 4);
    const sim::Scan b = sim::simulate(flat_scene(), second, sim::Mount{}, 4);
    EXPECT_NEAR(static_cast<double>(b.size()) / a.size(), 10.0, 0.3) << name;
    // A pattern that repeated every frame would give 10x the points on the same cells; a
    // non-repetitive one puts them on new directions.
    EXPECT_GT(occupied_cells(b), 2 * occupied_cells(a)) << name;
  }
}

TEST(SensorModels, ConsecutivePatternFramesContinueThePattern) {
  for (const char* name : {"avia", "mid360"}) {
    const auto first = sim::sensor_model(name);  // frame_start_s = 0, frame_time_s = 0.1
    auto next = first;
    next.frame_start_s = 0.1;
    const sim::Scene street = sim::scenario("urban_flat").scene;
    const sim::Scan a = sim::simulate(street, first, sim::Mount{}, 9);
    const sim::Scan a_again = sim::simulate(street, first, sim::Mount{}, 9);
    const sim::Scan b = sim::simulate(street, next, sim::Mount{}, 9);
    EXPECT_TRUE(same_bytes(a.xyz, a_again.xyz)) << name;
    EXPECT_EQ(a.labels, a_again.labels) << name;
    EXPECT_FALSE(same_bytes(a.xyz, b.xyz)) << name;
    // Not just other noise: without any, the next frame looks in other directions. Inside walls
    // every ray returns, so point k of both scans is ray k of its frame.
    const sim::Scene walls = walled_scene(20.f);
    const sim::Scan qa = sim::simulate(walls, noiseless(first), sim::Mount{}, 9);
    const sim::Scan qb = sim::simulate(walls, noiseless(next), sim::Mount{}, 9);
    ASSERT_EQ(qa.size(), first.ray_count()) << name;
    ASSERT_EQ(qb.size(), qa.size()) << name;
    std::size_t moved = 0;
    for (std::size_t k = 0; k < qa.size(); ++k) moved += angle_between_deg(qa, qb, k) > 0.05;
    EXPECT_GT(moved, qa.size() * 9 / 10) << name;
    // One 0.2 s scan is the two 0.1 s frames end to end, noise and dropouts included: the draws
    // follow the firing, not the frame it falls in.
    auto both = first;
    both.frame_time_s = 0.2f;
    const sim::Scan ab = sim::simulate(street, both, sim::Mount{}, 9);
    std::vector<float> xyz = a.xyz;
    xyz.insert(xyz.end(), b.xyz.begin(), b.xyz.end());
    std::vector<std::uint32_t> labels = a.labels;
    labels.insert(labels.end(), b.labels.begin(), b.labels.end());
    EXPECT_TRUE(same_bytes(ab.xyz, xyz)) << name;
    EXPECT_EQ(ab.labels, labels) << name;
    // And another seed draws other noise on the same pattern.
    const sim::Scan other_seed = sim::simulate(street, first, sim::Mount{}, 10);
    EXPECT_FALSE(same_bytes(a.xyz, other_seed.xyz)) << name;
  }
}

TEST(SensorModels, ValidateRejectsBadPatternFieldsNamingThem) {
  struct Case {
    const char* field;  // must appear in the message
    void (*spoil)(sim::SensorModel&);
  };
  const Case cases[] = {
      {"organized", [](sim::SensorModel& s) { s.organized = true; }},
      {"points_per_second", [](sim::SensorModel& s) { s.points_per_second = 0.f; }},
      {"points_per_second", [](sim::SensorModel& s) { s.points_per_second = -5.f; }},
      {"points_per_second", [](sim::SensorModel& s) { s.points_per_second = kNaN; }},
      {"frame_time_s", [](sim::SensorModel& s) { s.frame_time_s = 0.f; }},
      {"frame_time_s",
       [](sim::SensorModel& s) { s.frame_time_s = std::numeric_limits<float>::infinity(); }},
      {"frame_time_s", [](sim::SensorModel& s) { s.frame_time_s = 1e-9f; }},  // < one ray
      {"frame_start_s", [](sim::SensorModel& s) { s.frame_start_s = -0.1; }},
      {"frame_start_s", [](sim::SensorModel& s) { s.frame_start_s = kNaN; }},
      {"horizontal_fov_deg", [](sim::SensorModel& s) { s.horizontal_fov_deg = 0.f; }},
      {"horizontal_fov_deg", [](sim::SensorModel& s) { s.horizontal_fov_deg = 400.f; }},
      {"elevation_min_deg", [](sim::SensorModel& s) { s.elevation_min_deg = -95.f; }},
      {"elevation_max_deg", [](sim::SensorModel& s) { s.elevation_max_deg = 91.f; }},
      {"elevation_min_deg", [](sim::SensorModel& s) { s.elevation_min_deg = s.elevation_max_deg; }},
  };
  for (const char* name : {"avia", "mid360"}) {
    EXPECT_NO_THROW(sim::sensor_model(name).validate()) << name;
    for (const Case& c : cases) {
      auto sensor = sim::sensor_model(name);
      c.spoil(sensor);
      try {
        sensor.validate();
        ADD_FAILURE() << name << ": no exception for " << c.field;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      }
      EXPECT_THROW(sim::simulate(flat_scene(), sensor, sim::Mount{}, 1), std::invalid_argument);
    }
  }
  // A rosette looks forward: at most 180 deg wide. The Mid-360's sweep may take the full circle.
  auto avia = sim::sensor_model("avia");
  avia.horizontal_fov_deg = 200.f;
  EXPECT_THROW(avia.validate(), std::invalid_argument);
  // A pattern needs no beams; a spinning sensor's field is checked too.
  EXPECT_TRUE(sim::sensor_model("avia").beam_elevations_deg.empty());
  auto vlp = sim::sensor_model("vlp16");
  vlp.horizontal_fov_deg = 0.f;
  EXPECT_THROW(vlp.validate(), std::invalid_argument);
  vlp.horizontal_fov_deg = 360.5f;
  EXPECT_THROW(vlp.validate(), std::invalid_argument);
}
