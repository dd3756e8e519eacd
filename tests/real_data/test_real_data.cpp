// Real labelled scans of ../shared/data: every scan of every labelled sequence is segmented with
// the default parameters (sensor height per sensor) and scored under the Patchwork++ rule. The
// floors sit just under what the method reaches, so a regression fails.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval.h>
#include <plane_ground/io.h>
#include <plane_ground/plane_ground.h>

#include "test_helpers.h"

namespace fs = std::filesystem;
using namespace plane_ground;

namespace {

struct SequenceCase {
  std::string sequence;  // relative to the data folder
  eval::LabelPreset preset;
  double min_precision, min_recall, min_f1;
};

eval::MeanMetrics run_sequence(const fs::path& dir, eval::LabelPreset preset) {
  PlaneFitParams params;
  params.sensor_height_m = eval::default_sensor_height(preset);
  Workspace workspace;
  SegmentationResult result;
  eval::MeanMetrics metrics;
  const std::vector<fs::path> scans = test::sorted_scans(dir);
  for (const fs::path& scan_path : scans) {
    const io::KittiScan scan = io::read_kitti_bin(scan_path.string());
    const fs::path label_path = dir / "labels" / (scan_path.stem().string() + ".label");
    const auto labels = io::read_labels(label_path.string(), eval::label_format(preset));
    segment_ground(scan.view(), {}, params, workspace, result);
    metrics.add(eval::score_frame(scan.view(), result.ground, labels, preset,
                                  eval::EvaluationRule::kPatchworkPlusPlus,
                                  params.sensor_height_m));
  }
  return metrics;
}

class RealData : public ::testing::TestWithParam<SequenceCase> {};

TEST_P(RealData, MeetsFloorsUnderPatchworkPlusPlusRule) {
  const SequenceCase& c = GetParam();
  const fs::path dir = test::data_dir() / c.sequence;
  if (!fs::exists(dir / "velodyne"))
    GTEST_SKIP() << "real scans not found at " << dir
                 << " (set PLANE_GROUND_DATA_DIR to the shared/data folder to run this test)";
  const eval::MeanMetrics m = run_sequence(dir, c.preset);
  std::printf("%-22s frames %zu  P %.2f  R %.2f  F1 %.2f  accuracy %.2f\n", c.sequence.c_str(),
              m.frames, 100 * m.precision(), 100 * m.recall(), 100 * m.f1(), 100 * m.accuracy());
  ASSERT_GT(m.frames, 0u);
  EXPECT_GE(100 * m.precision(), c.min_precision);
  EXPECT_GE(100 * m.recall(), c.min_recall);
  EXPECT_GE(100 * m.f1(), c.min_f1);
}

INSTANTIATE_TEST_SUITE_P(
    Sequences, RealData,
    // Floors in percent, a little under what the defaults reach (P 99.18 R 99.55 F1 99.36 on
    // semantickitti/00, P 99.11 R 97.89 F1 98.50 on spvnas, P 97.47 R 97.27 F1 97.36 on
    // nuscenes/1072, P 92.94 R 98.90 F1 95.82 on semantickitti/07, P 98.57 R 96.53 F1 97.53 on
    // nuscenes/scene-0001). Patchwork++ / PatchWork / linefit reach F1 99.01, 98.42, 95.92, 95.66
    // and 96.12 at best on the same scans: the F1 floors are above those (issue #15).
    ::testing::Values(
        SequenceCase{"semantickitti/00", eval::LabelPreset::kSemanticKitti, 98.9, 99.5, 99.25},
        SequenceCase{"semantickitti/spvnas", eval::LabelPreset::kSemanticKitti, 98.9, 97.7, 98.45},
        SequenceCase{"nuscenes/1072", eval::LabelPreset::kNuScenes, 97.1, 97.2, 97.2},
        SequenceCase{"semantickitti/07", eval::LabelPreset::kSemanticKitti, 92.5, 98.7, 95.7},
        SequenceCase{"nuscenes/scene-0001", eval::LabelPreset::kNuScenes, 98.3, 96.4, 97.3}),
    [](const auto& info) {
      std::string name = info.param.sequence;
      for (char& ch : name)
        if (ch == '/' || ch == '-') ch = '_';
      return name;
    });

}  // namespace
