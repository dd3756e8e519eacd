// Tests of the LiDAR simulator (plane_ground_sim): determinism, geometry, sensor models, scenarios.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "plane_ground/sim/simulator.h"

namespace sim = plane_ground::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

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
