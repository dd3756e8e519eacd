// The sensor presets (sensor_presets.h): each is valid and described, the shipped YAML files
// (presets/<name>.yaml) say exactly what the code says, and each preset segments its own sensor's
// simulated scans at an asserted floor.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/sensor_presets.h>
#include <plane_ground/sim/simulator.h>

using namespace plane_ground;

namespace {}  // namespace

TEST(SensorPresets, EveryPresetIsValidAndSaysWhereItsFiguresComeFrom) {
  std::set<std::string> names;
  for (const SensorPreset& p : sensor_presets()) {
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(names.insert(p.name).second) << "two presets named " << p.name;
    EXPECT_NO_THROW(p.params.validate());
    EXPECT_FALSE(p.sensor.empty());
    EXPECT_NE(p.source.find("datasheet"), std::string::npos);
    EXPECT_FALSE(p.mount.empty());
    EXPECT_LT(p.elevation_min_deg, p.elevation_max_deg);
    EXPECT_GT(p.horizontal_fov_deg, 0.f);
    EXPECT_LE(p.horizontal_fov_deg, 360.f);
    EXPECT_GT(p.max_range_m, 0.f);
    EXPECT_EQ(p.kind == ScanKind::kNonRepetitive, p.beams == 0);
    EXPECT_GT(p.params.sensor_height_m, 0.f);
    EXPECT_EQ(&sensor_preset(p.name), &p);
  }
  // The sensors the presets promise (issue: at least these).
  for (const char* wanted : {"hdl64", "hdl32", "vlp16", "vlp32c", "os64", "os128", "os0_128",
                             "pandar64", "xt32", "helios32", "avia", "mid360"})
    EXPECT_TRUE(names.count(wanted)) << wanted;
  EXPECT_EQ(sensor_preset_names().size(), sensor_presets().size());
}

TEST(SensorPresets, UnknownNamesThrowListingTheKnownOnes) {
  try {
    sensor_preset("hdl65");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'hdl65'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mid360"), std::string::npos);
  }
}

TEST(SensorPresets, TheKittiPresetIsTheDefaults) {
  // The defaults are tuned on KITTI's HDL-64E: its preset must not drift from them.
  EXPECT_EQ(io::to_yaml(sensor_preset("hdl64").params), io::to_yaml(PlaneFitParams{}));
}

TEST(SensorPresets, ShippedYamlFilesMatchTheCode) {
  const std::filesystem::path dir = PLANE_GROUND_PRESETS_DIR;
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(entry.path().string());
    const SensorPreset& preset = sensor_preset(name);  // a file for a preset that exists
    PlaneFitParams from_file;
    io::from_yaml(io::read_text_file(entry.path().string()), from_file, entry.path().string());
    EXPECT_EQ(io::to_yaml(from_file), io::to_yaml(preset.params))
        << "presets/" << name << ".yaml differs from the code: run scripts/write_presets.sh";
  }
  EXPECT_EQ(files, sensor_presets().size()) << "a preset without its file in " << dir;
}

namespace {

struct PresetFloor {
  const char* preset;
  const char* scenario;
  double f1;  // percent
};

// planefit F1 with each preset on its own simulated sensor, mounted at the preset's height, seed 1
// (what `plane_ground_segment --simulate-dataset DIR` writes and `plane_ground_eval DIR` scores),
// one point under the figure measured (three under it below 90, where a few points move the
// figure a lot); the measured figure follows each floor. Known gaps, kept visible rather than
// hidden: the Mid-360, whose ground starts 14 m out, on most scenes; far_sparse, where obstacles
// hide the near ground, for the OS0-128. The ditch's floor, behind the slope down to it,
// is lower ground (enable_lower_ground): without it the VLP-32C's figure was 84.70, the VLP-16's
// 94.82, the Mid-360's 68.35.
const PresetFloor kFloors[] = {
    {"hdl64", "urban_flat", 98.2},      // 99.23
    {"hdl64", "hills", 98.2},           // 99.22
    {"hdl64", "wall_close", 98.5},      // 99.47
    {"hdl64", "curbs", 98.4},           // 99.38
    {"hdl64", "tilted_5deg", 98.2},     // 99.24
    {"hdl64", "crowded", 96.1},         // 97.07
    {"hdl64", "far_sparse", 86.6},      // 89.60
    {"hdl64", "embankment", 98.7},      // 99.72
    {"hdl64", "ditch", 98.7},           // 99.73
    {"hdl64", "road_cut", 98.6},        // 99.56
    {"hdl32", "urban_flat", 98.5},      // 99.52
    {"hdl32", "hills", 96.5},           // 97.53
    {"hdl32", "wall_close", 98.4},      // 99.37
    {"hdl32", "curbs", 98.8},           // 99.77
    {"hdl32", "tilted_5deg", 98.2},     // 99.21
    {"hdl32", "crowded", 98.8},         // 99.76
    {"hdl32", "far_sparse", 94.9},      // 95.87
    {"hdl32", "embankment", 98.7},      // 99.74
    {"hdl32", "ditch", 98.3},           // 99.30
    {"hdl32", "road_cut", 98.6},        // 99.55
    {"vlp16", "urban_flat", 97.3},      // 98.31
    {"vlp16", "hills", 93.8},           // 94.84
    {"vlp16", "wall_close", 98.3},      // 99.32
    {"vlp16", "curbs", 98.3},           // 99.32
    {"vlp16", "tilted_5deg", 96.9},     // 97.88
    {"vlp16", "crowded", 97.9},         // 98.93
    {"vlp16", "far_sparse", 90.6},      // 91.63
    {"vlp16", "embankment", 98.5},      // 99.50
    {"vlp16", "ditch", 98.5},           // 99.46
    {"vlp16", "road_cut", 97.4},        // 98.44
    {"vlp32c", "urban_flat", 97.3},     // 98.26
    {"vlp32c", "hills", 95.0},          // 95.96
    {"vlp32c", "wall_close", 98.0},     // 98.95
    {"vlp32c", "curbs", 98.6},          // 99.56
    {"vlp32c", "tilted_5deg", 97.7},    // 98.73
    {"vlp32c", "crowded", 98.5},        // 99.49
    {"vlp32c", "far_sparse", 97.1},     // 98.06
    {"vlp32c", "embankment", 98.8},     // 99.78
    {"vlp32c", "ditch", 98.2},          // 99.22
    {"vlp32c", "road_cut", 98.3},       // 99.30
    {"os64", "urban_flat", 98.3},       // 99.34
    {"os64", "hills", 96.5},            // 97.51
    {"os64", "wall_close", 98.4},       // 99.38
    {"os64", "curbs", 98.5},            // 99.49
    {"os64", "tilted_5deg", 98.1},      // 99.10
    {"os64", "crowded", 97.3},          // 98.33
    {"os64", "far_sparse", 95.5},       // 96.49
    {"os64", "embankment", 98.8},       // 99.85
    {"os64", "ditch", 98.0},            // 99.05
    {"os64", "road_cut", 98.3},         // 99.27
    {"os128", "urban_flat", 98.5},      // 99.48
    {"os128", "hills", 97.3},           // 98.30
    {"os128", "wall_close", 98.6},      // 99.59
    {"os128", "curbs", 98.5},           // 99.46
    {"os128", "tilted_5deg", 98.4},     // 99.37
    {"os128", "crowded", 97.8},         // 98.80
    {"os128", "far_sparse", 96.5},      // 97.54
    {"os128", "embankment", 98.8},      // 99.81
    {"os128", "ditch", 98.8},           // 99.76
    {"os128", "road_cut", 98.5},        // 99.49
    {"os0_128", "urban_flat", 98.7},    // 99.70
    {"os0_128", "hills", 98.6},         // 99.55
    {"os0_128", "wall_close", 98.5},    // 99.53
    {"os0_128", "curbs", 98.8},         // 99.80
    {"os0_128", "tilted_5deg", 98.7},   // 99.67
    {"os0_128", "crowded", 96.6},       // 97.62
    {"os0_128", "far_sparse", 95.3},    // 96.32
    {"os0_128", "embankment", 98.9},    // 99.90
    {"os0_128", "ditch", 98.6},         // 99.62
    {"os0_128", "road_cut", 98.8},      // 99.80
    {"pandar64", "urban_flat", 97.9},   // 98.89
    {"pandar64", "hills", 96.6},        // 97.59
    {"pandar64", "wall_close", 98.2},   // 99.24
    {"pandar64", "curbs", 98.4},        // 99.35
    {"pandar64", "tilted_5deg", 98.0},  // 99.01
    {"pandar64", "crowded", 98.5},      // 99.51
    {"pandar64", "far_sparse", 93.7},   // 94.69
    {"pandar64", "embankment", 98.8},   // 99.79
    {"pandar64", "ditch", 98.4},        // 99.37
    {"pandar64", "road_cut", 98.2},     // 99.23
    {"xt32", "urban_flat", 98.2},       // 99.20
    {"xt32", "hills", 94.5},            // 95.53
    {"xt32", "wall_close", 98.3},       // 99.29
    {"xt32", "curbs", 98.6},            // 99.59
    {"xt32", "tilted_5deg", 98.0},      // 98.95
    {"xt32", "crowded", 98.0},          // 99.03
    {"xt32", "far_sparse", 92.4},       // 93.39
    {"xt32", "embankment", 98.6},       // 99.65
    {"xt32", "ditch", 97.8},            // 98.76
    {"xt32", "road_cut", 97.9},         // 98.87
    {"helios32", "urban_flat", 98.6},   // 99.57
    {"helios32", "hills", 95.8},        // 96.81
    {"helios32", "wall_close", 97.9},   // 98.93
    {"helios32", "curbs", 98.8},        // 99.78
    {"helios32", "tilted_5deg", 98.5},  // 99.53
    {"helios32", "crowded", 97.9},      // 98.92
    {"helios32", "far_sparse", 92.0},   // 93.01
    {"helios32", "embankment", 98.7},   // 99.73
    {"helios32", "ditch", 98.5},        // 99.53
    {"helios32", "road_cut", 98.7},     // 99.68
    {"avia", "urban_flat", 98.3},       // 99.30
    {"avia", "hills", 86.7},            // 89.74
    {"avia", "wall_close", 96.6},       // 97.63
    {"avia", "curbs", 98.3},            // 99.29
    {"avia", "tilted_5deg", 98.3},      // 99.29
    {"avia", "crowded", 99.0},          // 100.00
    {"avia", "far_sparse", 97.8},       // 98.80
    {"avia", "embankment", 98.8},       // 99.82
    {"avia", "ditch", 98.8},            // 99.75
    {"avia", "road_cut", 98.4},         // 99.43
    {"mid360", "urban_flat", 97.8},     // 98.83
    {"mid360", "hills", 85.5},          // 88.46
    {"mid360", "wall_close", 98.0},     // 99.04
    {"mid360", "curbs", 98.4},          // 99.36
    {"mid360", "tilted_5deg", 98.1},    // 99.10
    {"mid360", "crowded", 98.0},        // 99.04
    {"mid360", "far_sparse", 97.9},     // 98.91
    {"mid360", "embankment", 98.8},     // 99.81
    {"mid360", "ditch", 96.4},          // 97.42
    {"mid360", "road_cut", 98.4},       // 99.43
};

}  // namespace

TEST(SensorPresets, EachPresetSegmentsItsSimulatedSensorAboveItsFloor) {
  std::size_t checked = 0;
  for (const PresetFloor& f : kFloors) {
    const SensorPreset& preset = sensor_preset(f.preset);
    sim::Scenario scenario = sim::scenario(f.scenario);
    scenario.sensor = sim::sensor_model(f.preset);
    scenario.sensor.organized = false;
    scenario.mount.height_m = preset.params.sensor_height_m;
    const sim::Scan scan = sim::simulate(scenario, 1);
    const PointView view = PointView::packed(scan.xyz.data(), scan.size());
    GroundSegmenter segmenter(preset.params);
    segmenter.segment(view, IndexSpan{});
    const eval::Confusion c = eval::score_frame(
        view, segmenter.result().ground, scan.labels, eval::LabelPreset::kSemanticKitti,
        eval::EvaluationRule::kPatchworkPlusPlus, preset.params.sensor_height_m);
    std::printf("%-9s %-12s F1 %6.2f (floor %5.1f)\n", f.preset, f.scenario, 100 * c.f1(), f.f1);
    EXPECT_GE(100 * c.f1(), f.f1) << f.preset << " on " << f.scenario;
    // The bar, 98 on urban_flat with each sensor's preset, in a 0.1 s frame for the Livox
    // sensors (1 s frames: LivoxFramesMeetTheBarOnUrbanFlat). The Mid-360's ground starts 14 m
    // out, at the buildings' feet: 96.15 before its preset found feet by distance.
    if (std::string(f.scenario) == "urban_flat") {
      EXPECT_GE(100 * c.f1(), 98.0) << f.preset << " on urban_flat";
    }
    ++checked;
  }
  EXPECT_EQ(checked, sensor_presets().size() * 10) << "a preset x scenario pair without a floor";
}

// The Mid-360's preset keeps a configured height within 0.7 m of its estimate (its estimate is
// extrapolated from 14 m out: up to 0.60 m off on hills and beside a ditch, and it replaced the
// configured height there),
// but a grossly wrong one (0.8 m high, 1.0 m low: a wrong frame or preset) is still replaced by the
// scan's, and the scan still segments. Measured on urban_flat: estimate 1.59 m for 1.70.
TEST(SensorPresets, Mid360PresetStillReplacesAGrosslyWrongHeight) {
  const SensorPreset& preset = sensor_preset("mid360");
  EXPECT_FLOAT_EQ(preset.params.mount_height_tolerance_m, 0.7f);
  sim::Scenario scenario = sim::scenario("urban_flat");
  scenario.sensor = sim::sensor_model("mid360");
  scenario.mount.height_m = preset.params.sensor_height_m;
  const sim::Scan scan = sim::simulate(scenario, 1);
  const PointView view = PointView::packed(scan.xyz.data(), scan.size());
  for (const float offset : {0.8f, -1.0f}) {
    PlaneFitParams params = preset.params;
    params.sensor_height_m += offset;
    GroundSegmenter segmenter(params);
    segmenter.segment(view, IndexSpan{});
    const ScanDiagnosis& d = segmenter.result().diagnosis;
    const eval::Confusion c = eval::score_frame(
        view, segmenter.result().ground, scan.labels, eval::LabelPreset::kSemanticKitti,
        eval::EvaluationRule::kPatchworkPlusPlus, scenario.mount.height_m);
    std::printf("told %+.1f m: estimated %.2f, used %.2f, F1 %.2f\n", offset, d.estimated_height_m,
                d.used_height_m, 100 * c.f1());
    EXPECT_TRUE(d.height_overridden) << offset;
    EXPECT_NEAR(d.used_height_m, scenario.mount.height_m, 0.3) << offset;
    EXPECT_GE(100 * c.f1(), 90.3) << offset;  // the preset's urban_flat floor
  }
}

namespace {

// Frame `frame` of a sensor's simulated scenario as `plane_ground_segment --simulate-dataset DIR
// --seed SEED_BASE --frame-time FRAME_TIME_S` writes it: seed seed_base + frame, the pattern from
// frame x frame_time_s, the sensor at its preset's mount height.
sim::Scan dataset_frame(const char* sensor, const char* scenario_name, float frame_time_s,
                        std::uint64_t seed_base, int frame) {
  sim::Scenario scenario = sim::scenario(scenario_name);
  scenario.sensor = sim::sensor_model(sensor);
  scenario.sensor.organized = false;
  scenario.sensor.frame_time_s = frame_time_s;
  scenario.sensor.frame_start_s = frame * static_cast<double>(frame_time_s);
  scenario.mount.height_m = sensor_preset(sensor).params.sensor_height_m;
  return sim::simulate(scenario, seed_base + static_cast<std::uint64_t>(frame));
}

struct Segmented {
  ScanDiagnosis diagnosis;
  double f1_percent;
};

// The scan segmented with `params`, scored against its labels (Patchwork++'s rule).
Segmented segment_and_score(const PlaneFitParams& params, const sim::Scan& scan) {
  const PointView view = PointView::packed(scan.xyz.data(), scan.size());
  GroundSegmenter segmenter(params);
  segmenter.segment(view, IndexSpan{});
  const eval::Confusion c = eval::score_frame(
      view, segmenter.result().ground, scan.labels, eval::LabelPreset::kSemanticKitti,
      eval::EvaluationRule::kPatchworkPlusPlus, params.sensor_height_m);
  return {segmenter.result().diagnosis, 100 * c.f1()};
}

}  // namespace

// A Mid-360 tilted 5 degrees (pitch 4, roll 3: the tilted_5deg scenario) sees its ground beyond
// 14 m, mostly on the side it leans to. Its mount estimate comes from the lowest points of the
// azimuth sectors; a plane above them that scored better only with their points set aside (the
// lower terrain's test) replaced it, and no ground was found: F1 6.31, 5.20 and 7.47 on these
// frames (as --simulate-dataset --seed S writes them: seed S + frame, the pattern from frame x
// frame time); 95.61, 95.23 and 98.23 since (with the larger sample below).
// And the redone estimate (2048 points) scores the 512 points' plane too: its random triples may
// miss a ground that is a small share of the sample, and a worse plane found among them won. The
// 1 s frames 1 of seeds 31 and 41: the lowest points' plane of the 512 (1.61 m under the sensor for
// 1.70) lost to one 1.22 m under it, tilted 2.4 degrees for 5, through none of the 2048 points'
// triples on the ground: F1 about 6 (500 of 7,800 ground points found); 98.09 and 98.17 since.
TEST(SensorPresets, TiltedMid360FindsItsGroundOnFramesItMissedBefore) {
  struct Frame {
    float frame_time_s;
    std::uint64_t seed_base;
    int frame;
  };
  const PlaneFitParams& params = sensor_preset("mid360").params;
  for (const Frame& f : {Frame{0.1f, 7, 4}, Frame{0.1f, 11, 4}, Frame{1.f, 7, 0}, Frame{1.f, 31, 1},
                         Frame{1.f, 41, 1}}) {
    const Segmented r = segment_and_score(
        params, dataset_frame("mid360", "tilted_5deg", f.frame_time_s, f.seed_base, f.frame));
    const ScanDiagnosis& d = r.diagnosis;
    std::printf("%.1f s frames, seed %llu frame %d: estimated %.2f m, tilt %.1f deg, F1 %.2f\n",
                f.frame_time_s, static_cast<unsigned long long>(f.seed_base), f.frame,
                d.estimated_height_m, d.estimated_tilt_deg, r.f1_percent);
    SCOPED_TRACE(::testing::Message()
                 << f.frame_time_s << " s, seed " << f.seed_base << " frame " << f.frame);
    ASSERT_TRUE(d.estimate_found);
    EXPECT_NEAR(d.estimated_height_m, params.sensor_height_m, 0.3);
    EXPECT_NEAR(d.estimated_tilt_deg, 5.0, 1.0);  // acos(cos 4 cos 3) = 5.0
    EXPECT_TRUE(d.levelled);
    EXPECT_GE(r.f1_percent, 90.0);
  }
}

// The Mid-360's height estimate, extrapolated from 14 m out, came out 0.53-0.60 m off the right
// configured height on unseen seeds, beside the ditch (a plane through its floor and part of the
// road) and on hills, and replaced it under the preset's former 0.5 m tolerance: these frames' F1
// 41.65, 63.56 and 45.72 then. With 0.7 the configured height is kept: 86.64, 99.50, 69.61.
TEST(SensorPresets, Mid360KeepsItsHeightWhereItsEstimateIsLessThan07mOff) {
  struct Frame {
    const char* scenario;
    float frame_time_s;
    std::uint64_t seed_base;
    int frame;
    double floor;
  };
  const PlaneFitParams& params = sensor_preset("mid360").params;
  PlaneFitParams before = params;
  before.mount_height_tolerance_m = 0.5f;
  for (const Frame& f : {Frame{"ditch", 0.1f, 31, 2, 85.0}, Frame{"ditch", 1.f, 31, 0, 99.0},
                         Frame{"hills", 0.1f, 41, 1, 68.0}}) {
    const sim::Scan scan =
        dataset_frame("mid360", f.scenario, f.frame_time_s, f.seed_base, f.frame);
    const Segmented r = segment_and_score(params, scan);
    const Segmented old = segment_and_score(before, scan);
    const ScanDiagnosis& d = r.diagnosis;
    std::printf(
        "%s %.1f s, seed %llu frame %d: estimated %.2f m, used %.2f m, F1 %.2f (before: "
        "used %.2f m, F1 %.2f)\n",
        f.scenario, f.frame_time_s, static_cast<unsigned long long>(f.seed_base), f.frame,
        d.estimated_height_m, d.used_height_m, r.f1_percent, old.diagnosis.used_height_m,
        old.f1_percent);
    EXPECT_TRUE(old.diagnosis.height_overridden);  // the case the tolerance is for
    SCOPED_TRACE(::testing::Message() << f.scenario << " " << f.frame_time_s << " s, seed "
                                      << f.seed_base << " frame " << f.frame);
    ASSERT_TRUE(d.estimate_found);
    EXPECT_GT(std::fabs(d.estimated_height_m - params.sensor_height_m), 0.5f);  // the case
    EXPECT_FALSE(d.height_overridden);
    EXPECT_FLOAT_EQ(d.used_height_m, params.sensor_height_m);
    EXPECT_GE(r.f1_percent, f.floor);
  }
}

// Where a Livox 1 s frame shows its ground to few of the mount estimate's 512 sample points (the
// Mid-360's starts 14 m out, behind cars), a plane of a few dozen of them won: the cars' roofs
// (crowded, 0.24 m under the sensor), a plane 9.72 m under it (hills), the ditch's floor (2.22 m):
// each replaced the configured 1.70 m, F1 28.85, 41.00 and 63.52. The estimate is redone on 2048
// points where the best plane scores an eighth of the sample or less: the roofs no longer score
// enough (no plane found, the configured height used), the hills' and the ditch's ground is found;
// 98.43, 97.13 and 99.59. It is redone too where the configured ground lost to the best plane with
// at least half the share it needed: the Avia's road in front of the crowded street's cars, 24
// points against their roofs' 144 (0.13 m under the sensor, F1 51.01); with 2048 points, 100.00.
TEST(SensorPresets, LivoxOneSecondFramesKeepTheirGroundWhereTheSampleShowsLittleOfIt) {
  struct Frame {
    const char* sensor;
    const char* scenario;
    std::uint64_t seed_base;
    int frame;
  };
  for (const Frame& f : {Frame{"mid360", "crowded", 11, 2}, Frame{"mid360", "hills", 11, 2},
                         Frame{"mid360", "ditch", 21, 2}, Frame{"avia", "crowded", 21, 0}}) {
    const sim::Scan scan = dataset_frame(f.sensor, f.scenario, 1.f, f.seed_base, f.frame);
    for (const int threads : {1, 2}) {
      PlaneFitParams params = sensor_preset(f.sensor).params;
      params.num_threads = threads;
      const Segmented r = segment_and_score(params, scan);
      const ScanDiagnosis& d = r.diagnosis;
      std::printf("%s %s, seed %llu frame %d, %d thread(s): used %.2f m (estimate %.2f), F1 %.2f\n",
                  f.sensor, f.scenario, static_cast<unsigned long long>(f.seed_base), f.frame,
                  threads, d.used_height_m, d.estimated_height_m, r.f1_percent);
      SCOPED_TRACE(::testing::Message() << f.sensor << " " << f.scenario << " seed " << f.seed_base
                                        << " frame " << f.frame << ", " << threads << " thread(s)");
      EXPECT_FALSE(d.height_overridden);
      EXPECT_FLOAT_EQ(d.used_height_m, params.sensor_height_m);
      EXPECT_GE(r.f1_percent, 96.0);
    }
  }
}

// Slope following on a sparse scan (a 0.1 s Mid-360 frame): an object leaves a return or two per
// column cell, so a cell on a car's flank or a wall spanned less than the distance threshold and
// passed for a slope. Counted over six frames of each scenario (as --simulate-dataset --seed 1
// and 2 write them): points called ground with following on and not with it off. On urban_flat,
// 31 ground and 94 non-ground at first; 19 and 34 once the cells beside a cell in the column
// check's window counted too; 1 and 10 since the preset finds feet by distance
// (sparse_surface_m), which also drops what following takes with a return over it within a metre.
// On hills, where the ground rises away from the areas' planes, following still adds 1,009
// ground points for 52 others.
TEST(SensorPresets, SlopeFollowingOnSparseFramesTakesFewObjectsForSlopes) {
  PlaneFitParams on = sensor_preset("mid360").params, off = on;
  off.enable_slope_following = false;
  auto added_by_following = [&](const char* scenario) {
    std::pair<std::size_t, std::size_t> ground_and_not{0, 0};
    for (const std::uint64_t seed_base : {1u, 2u}) {
      for (int frame = 0; frame < 3; ++frame) {
        const sim::Scan scan = dataset_frame("mid360", scenario, 0.1f, seed_base, frame);
        const PointView view = PointView::packed(scan.xyz.data(), scan.size());
        GroundSegmenter with(on), without(off);
        with.segment(view, IndexSpan{});
        without.segment(view, IndexSpan{});
        for (std::size_t i = 0; i < scan.size(); ++i) {
          if (!with.result().ground[i] || without.result().ground[i]) continue;
          (sim::is_ground_label(scan.labels[i]) ? ground_and_not.first : ground_and_not.second) +=
              1;
        }
      }
    }
    std::printf("%s: slope following added %zu ground and %zu non-ground points\n", scenario,
                ground_and_not.first, ground_and_not.second);
    return ground_and_not;
  };
  const auto urban = added_by_following("urban_flat");
  EXPECT_LE(urban.second, 15u);
  const auto [hills_ground, hills_non_ground] = added_by_following("hills");
  EXPECT_GE(hills_ground, 10 * hills_non_ground);
  EXPECT_GE(hills_ground, 800u);
}

// The bar on urban_flat, 98 F1, in the Livox sensors' 0.1 s frames and in frames
// accumulated over 1 s as Livox users make them (frames of --simulate-dataset --seed 1 and 2,
// --frame-time 0.1 and 1). The Mid-360 sees its ground from 14 m out, at the buildings' and the
// parked cars' feet: its 0.1 s frames scored 96.15 to 96.58 before its preset found feet by
// distance (sparse_surface_m); they score 98.22 to 98.92 now. Its 1 s frames score 98.05 to 98.15
// on frames 0 and 1 (their third frames: 98.02 and 98.00, too close to the bar to assert across
// compilers).
TEST(SensorPresets, LivoxFramesMeetTheBarOnUrbanFlat) {
  for (const char* sensor : {"avia", "mid360"}) {
    for (const float frame_time : {0.1f, 1.f}) {
      for (const std::uint64_t seed_base : {1u, 2u}) {
        for (int frame = 0; frame < (frame_time < 1.f ? 3 : 2); ++frame) {
          const sim::Scan scan = dataset_frame(sensor, "urban_flat", frame_time, seed_base, frame);
          const Segmented s = segment_and_score(sensor_preset(sensor).params, scan);
          std::printf("%s %.1f s urban_flat, seed %llu frame %d: F1 %.2f\n", sensor, frame_time,
                      static_cast<unsigned long long>(seed_base), frame, s.f1_percent);
          EXPECT_GE(s.f1_percent, 98.0)
              << sensor << " " << frame_time << " s, seed " << seed_base << " frame " << frame;
        }
      }
    }
  }
}
