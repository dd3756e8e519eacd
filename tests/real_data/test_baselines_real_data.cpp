// The baselines of the paper's comparison set (docs/ARCHITECTURE.md Table 1: RANSAC, GPF, R-GPF) on
// the real labelled scans of ../shared/data, through their PCL filters, with default parameters
// (sensor height per sensor), scored per frame under the Patchwork++ rule and averaged over each
// sequence. The floors sit just under what each baseline reaches, so a regression fails.
#include <algorithm>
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

struct Floors {
  double precision, f1, recall;  // percent
};

struct SequenceCase {
  std::string sequence;  // relative to the data folder
  eval::LabelPreset preset;
  Floors ransac, gpf, rgpf;
};

pcl::PointCloud<pcl::PointXYZI>::Ptr to_cloud(const io::KittiScan& scan) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  cloud->resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    pcl::PointXYZI& p = (*cloud)[i];
    p.x = scan.xyzi[4 * i];
    p.y = scan.xyzi[4 * i + 1];
    p.z = scan.xyzi[4 * i + 2];
    p.intensity = scan.xyzi[4 * i + 3];
  }
  return cloud;
}

// Runs `filter` (any of the baselines) on every scan of a sequence.
template <typename Filter>
eval::MeanMetrics run_sequence(const fs::path& dir, eval::LabelPreset preset, float sensor_height_m,
                               Filter& filter) {
  const std::vector<fs::path> scans = test::sorted_scans(dir);
  eval::MeanMetrics metrics;
  for (const fs::path& scan_path : scans) {
    const io::KittiScan scan = io::read_kitti_bin(scan_path.string());
    const fs::path label_path = dir / "labels" / (scan_path.stem().string() + ".label");
    const auto labels = io::read_labels(label_path.string(), eval::label_format(preset));
    filter.setInputCloud(to_cloud(scan));
    pcl::Indices ground_indices;
    filter.filter(ground_indices);
    std::vector<std::uint8_t> ground(scan.size(), 0);
    for (const pcl::index_t i : ground_indices) ground[static_cast<std::size_t>(i)] = 1;
    metrics.add(eval::score_frame(scan.view(), ground, labels, preset,
                                  eval::EvaluationRule::kPatchworkPlusPlus, sensor_height_m));
  }
  return metrics;
}

void report_and_check(const char* method, const std::string& sequence, const eval::MeanMetrics& m,
                      const Floors& floors) {
  // docs/ARCHITECTURE.md Table 1 column order: precision, F1, recall, accuracy.
  std::printf("| %-6s | %-20s | %6.2f | %6.2f | %6.2f | %6.2f |\n", method, sequence.c_str(),
              100 * m.precision(), 100 * m.f1(), 100 * m.recall(), 100 * m.accuracy());
  ASSERT_GT(m.frames, 0u);
  EXPECT_GE(100 * m.precision(), floors.precision) << method << " on " << sequence;
  EXPECT_GE(100 * m.f1(), floors.f1) << method << " on " << sequence;
  EXPECT_GE(100 * m.recall(), floors.recall) << method << " on " << sequence;
}

class BaselinesRealData : public ::testing::TestWithParam<SequenceCase> {};

TEST_P(BaselinesRealData, MeetFloorsUnderPatchworkPlusPlusRule) {
  const SequenceCase& c = GetParam();
  const fs::path dir = test::data_dir() / c.sequence;
  if (!fs::exists(dir / "velodyne"))
    GTEST_SKIP() << "real scans not found at " << dir
                 << " (set PLANE_GROUND_DATA_DIR to the shared/data folder to run this test)";
  const float height = eval::default_sensor_height(c.preset);

  std::printf("| method | sequence             |  P (%%) | F1 (%%) |  R (%%) | Acc (%%) |\n");
  RansacParams ransac_params;
  ransac_params.sensor_height_m = height;
  RansacGroundFilter<pcl::PointXYZI> ransac(ransac_params);
  report_and_check("RANSAC", c.sequence, run_sequence(dir, c.preset, height, ransac), c.ransac);

  GpfParams gpf_params;
  gpf_params.sensor_height_m = height;
  GpfGroundFilter<pcl::PointXYZI> gpf(gpf_params);
  report_and_check("GPF", c.sequence, run_sequence(dir, c.preset, height, gpf), c.gpf);

  gpf_params.regionwise = true;
  GpfGroundFilter<pcl::PointXYZI> rgpf(gpf_params);
  report_and_check("R-GPF", c.sequence, run_sequence(dir, c.preset, height, rgpf), c.rgpf);
}

INSTANTIATE_TEST_SUITE_P(
    Sequences, BaselinesRealData,
    // Floors (precision, F1, recall in percent) about half a point under what each baseline reaches
    // here (the figures are in the commit that set them).
    ::testing::Values(SequenceCase{"semantickitti/00",
                                   eval::LabelPreset::kSemanticKitti,
                                   {98.6, 97.2, 95.8},
                                   {97.7, 98.0, 98.2},
                                   {85.6, 91.7, 98.8}},
                      SequenceCase{"semantickitti/spvnas",
                                   eval::LabelPreset::kSemanticKitti,
                                   {97.9, 93.2, 89.0},
                                   {98.6, 64.0, 47.3},
                                   {96.1, 95.0, 93.8}},
                      SequenceCase{"nuscenes/1072",
                                   eval::LabelPreset::kNuScenes,
                                   {92.9, 92.7, 92.6},
                                   {91.2, 94.1, 97.1},
                                   {78.2, 87.1, 98.3}}),
    [](const auto& info) {
      std::string name = info.param.sequence;
      for (char& ch : name)
        if (ch == '/' || ch == '-') ch = '_';
      return name;
    });

}  // namespace
