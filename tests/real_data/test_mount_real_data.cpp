// The mount issue's perturbation suite on the real labelled scans of ../shared/data: every scan of
// every labelled sequence is perturbed on the fly (perturb.h: wrong sensor heights, a vehicle
// frame, a raised origin, pitch, roll, yaw, upside down, dropped points; never written to disk),
// segmented with the default parameters told only the sensor's nominal height (plus the case's
// error), and scored under the Patchwork++ rule. Each case must stay within its floor of the
// sequence's unperturbed F1, and no scan may come out with no ground when its labels have some.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval.h>
#include <plane_ground/eval/perturb.h>
#include <plane_ground/io.h>
#include <plane_ground/plane_ground.h>

#include "test_helpers.h"

namespace fs = std::filesystem;
using namespace plane_ground;

namespace {

struct SequenceCase {
  std::string sequence;  // relative to the data folder
  eval::LabelPreset preset;
};

// The largest F1 loss (points of percent) a case may cost against the unperturbed scans.
double allowed_loss(const eval::Perturbation& p) {
  const float tilt = std::max({std::fabs(p.roll_deg), std::fabs(p.pitch_deg)});
  if (tilt > 20.f) return 2.0;
  if (tilt > 0.f || p.upside_down) return 1.0;
  // Not among the floors: a loose one. 90% dropped costs 2.7 on semantickitti/07, and 4.2
  // on nuscenes/scene-0001, whose banks slope following finds only where the cells along a bin
  // keep their returns (93.45 then, against 93.16 unperturbed before slope following).
  if (p.drop_fraction > 0.f || p.yaw_deg != 0.f) return 5.0;
  return 0.5;  // height errors, vehicle frame, raised origin
}

struct CaseResult {
  eval::MeanMetrics metrics;
  std::size_t frames_without_ground = 0;  // scans with labelled ground but none predicted
};

class MountPerturbations : public ::testing::TestWithParam<SequenceCase> {};

TEST_P(MountPerturbations, StayNearTheUnperturbedFigures) {
  const SequenceCase& c = GetParam();
  const fs::path dir = test::data_dir() / c.sequence;
  if (!fs::exists(dir / "velodyne"))
    GTEST_SKIP() << "real scans not found at " << dir
                 << " (set PLANE_GROUND_DATA_DIR to the shared/data folder to run this test)";
  const float nominal = eval::default_sensor_height(c.preset);
  struct Frame {
    io::KittiScan scan;
    std::vector<std::uint32_t> labels;
  };
  std::vector<Frame> frames;
  for (const fs::path& scan_path : test::sorted_scans(dir)) {
    const fs::path label_path = dir / "labels" / (scan_path.stem().string() + ".label");
    frames.push_back({io::read_kitti_bin(scan_path.string()),
                      io::read_labels(label_path.string(), eval::label_format(c.preset))});
  }
  ASSERT_FALSE(frames.empty());
  const std::vector<eval::Perturbation>& suite = eval::standard_perturbations();
  std::vector<CaseResult> results(suite.size());
  Workspace workspace;
  SegmentationResult result;
  for (std::size_t k = 0; k < suite.size(); ++k) {
    const eval::Perturbation& p = suite[k];
    PlaneFitParams params;
    params.sensor_height_m = p.told_height(nominal);
    for (const Frame& frame : frames) {
      io::KittiScan scan = frame.scan;
      std::vector<std::uint32_t> labels = frame.labels;
      eval::apply_perturbation(p, nominal, 4, scan.xyzi, labels);
      segment_ground(scan.view(), {}, params, workspace, result);
      const eval::Confusion confusion =
          eval::score_frame(scan.view(), result.ground, labels, c.preset,
                            eval::EvaluationRule::kPatchworkPlusPlus, nominal);
      results[k].metrics.add(confusion);
      if (confusion.true_positive + confusion.false_positive == 0 && confusion.false_negative > 0)
        ++results[k].frames_without_ground;
    }
  }
  const double reference = 100 * results[0].metrics.f1();
  for (std::size_t k = 0; k < suite.size(); ++k) {
    const double f1 = 100 * results[k].metrics.f1();
    std::printf("%-22s %-18s F1 %6.2f  (%+6.2f)  frames without ground %zu\n", c.sequence.c_str(),
                suite[k].name.c_str(), f1, f1 - reference, results[k].frames_without_ground);
    EXPECT_GE(f1, reference - allowed_loss(suite[k])) << c.sequence << " " << suite[k].name;
    EXPECT_EQ(results[k].frames_without_ground, 0u) << c.sequence << " " << suite[k].name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sequences, MountPerturbations,
    ::testing::Values(SequenceCase{"semantickitti/00", eval::LabelPreset::kSemanticKitti},
                      SequenceCase{"semantickitti/spvnas", eval::LabelPreset::kSemanticKitti},
                      SequenceCase{"semantickitti/07", eval::LabelPreset::kSemanticKitti},
                      SequenceCase{"nuscenes/1072", eval::LabelPreset::kNuScenes},
                      SequenceCase{"nuscenes/scene-0001", eval::LabelPreset::kNuScenes}),
    [](const auto& info) {
      std::string name = info.param.sequence;
      for (char& ch : name)
        if (ch == '/' || ch == '-') ch = '_';
      return name;
    });

}  // namespace
