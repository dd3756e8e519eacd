// Metrics against confusion counts worked out by hand, for every preset and both rules.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval/metrics.h>

namespace {

using plane_ground::PointView;
using plane_ground::eval::Confusion;
using plane_ground::eval::EvaluationRule;
using plane_ground::eval::LabelPreset;
using plane_ground::eval::MeanMetrics;
using plane_ground::eval::Truth;

// Class ids of one preset, picked to exercise every branch of its class map.
struct PresetCase {
  plane_ground::eval::LabelPreset preset;
  std::uint32_t ground_a, ground_b;       // ground classes
  std::uint32_t other_a, other_b;         // non-ground classes
  std::uint32_t vegetation;               // vegetation: rule-dependent
  std::uint32_t ignored_a, ignored_b;     // left out under both rules
  std::vector<std::uint32_t> all_ground;  // every ground class of the README
  float sensor_height_m;
};

class MetricsByPreset : public ::testing::TestWithParam<PresetCase> {};

// The hand-made frame, one point per line:
//   point  class       z        predicted   patchwork++   patchwork
//   0      ground_a    -h       ground      TP            TP
//   1      ground_b    -h       non-ground  FN            FN
//   2      other_a     0        ground      FP            FP
//   3      other_b     0        non-ground  TN            TN
//   4      vegetation  -0.8 h   ground      ignored       TP (below -0.75 h)
//   5      vegetation  -0.7 h   ground      ignored       FP (above -0.75 h)
//   6      vegetation  -0.9 h   non-ground  ignored       FN
//   7      ignored_a   -h       ground      ignored       ignored
//   8      ignored_b   0        non-ground  ignored       ignored
//   9      ground_a    (0,0,0)  non-ground  padding       padding
//   10     ground_b    -h       ground      TP            TP
TEST_P(MetricsByPreset, ConfusionMatchesHandCountsUnderBothRules) {
  const PresetCase& c = GetParam();
  const float h = c.sensor_height_m;
  const std::vector<float> xyz = {5, 0,  -h, 6,         0,  -h, 7,         0,  0,  8,         0,
                                  0, 9,  0,  -0.8f * h, 10, 0,  -0.7f * h, 11, 0,  -0.9f * h, 12,
                                  0, -h, 13, 0,         0,  0,  0,         0,  14, 0,         -h};
  const std::vector<std::uint32_t> labels = {c.ground_a,   c.ground_b,   c.other_a,    c.other_b,
                                             c.vegetation, c.vegetation, c.vegetation, c.ignored_a,
                                             c.ignored_b,  c.ground_a,   c.ground_b};
  const std::vector<std::uint8_t> predicted = {1, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1};
  const PointView view = PointView::packed(xyz.data(), labels.size());

  const plane_ground::eval::Confusion pp = plane_ground::eval::score_frame(
      view, predicted, labels, c.preset, plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, h);
  EXPECT_EQ(pp.true_positive, 2u);
  EXPECT_EQ(pp.false_negative, 1u);
  EXPECT_EQ(pp.false_positive, 1u);
  EXPECT_EQ(pp.true_negative, 1u);
  EXPECT_DOUBLE_EQ(pp.precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pp.recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pp.f1(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(pp.accuracy(), 3.0 / 5.0);

  const plane_ground::eval::Confusion pw = plane_ground::eval::score_frame(
      view, predicted, labels, c.preset, plane_ground::eval::EvaluationRule::kPatchwork, h);
  EXPECT_EQ(pw.true_positive, 3u);
  EXPECT_EQ(pw.false_negative, 2u);
  EXPECT_EQ(pw.false_positive, 2u);
  EXPECT_EQ(pw.true_negative, 1u);
  EXPECT_DOUBLE_EQ(pw.precision(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(pw.recall(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(pw.f1(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(pw.accuracy(), 4.0 / 8.0);
}

TEST_P(MetricsByPreset, EveryGroundClassIsGroundUnderBothRules) {
  const PresetCase& c = GetParam();
  for (const std::uint32_t label : c.all_ground) {
    for (const plane_ground::eval::EvaluationRule rule :
         {plane_ground::eval::EvaluationRule::kPatchworkPlusPlus,
          plane_ground::eval::EvaluationRule::kPatchwork})
      EXPECT_EQ(plane_ground::eval::ground_truth(label, c.preset, rule, 0.f, c.sensor_height_m),
                plane_ground::eval::Truth::kGround)
          << "class " << label << " of " << plane_ground::eval::to_string(c.preset);
  }
  EXPECT_FLOAT_EQ(plane_ground::eval::default_sensor_height(c.preset), c.sensor_height_m);
}

INSTANTIATE_TEST_SUITE_P(
    Presets, MetricsByPreset,
    ::testing::Values(
        // SemanticKITTI: ground 40 44 48 49 60 72; vegetation 70; left out 0 unlabeled, 1 outlier.
        PresetCase{plane_ground::eval::LabelPreset::kSemanticKitti,
                   40,
                   48,
                   10,
                   50,
                   70,
                   0,
                   1,
                   {40, 44, 48, 49, 60, 72},
                   1.73f},
        // nuScenes-lidarseg: ground 24-27; vegetation 30; left out 0 noise, 31 ego vehicle.
        PresetCase{plane_ground::eval::LabelPreset::kNuScenes,
                   24,
                   27,
                   17,
                   28,
                   30,
                   0,
                   31,
                   {24, 25, 26, 27},
                   1.84f},
        // RELLIS-3D: ground 1 3 10 23 31 33 34; vegetation 4 tree (and 19 bush); left out 0 void.
        PresetCase{plane_ground::eval::LabelPreset::kRellis3d,
                   3,
                   34,
                   8,
                   17,
                   4,
                   0,
                   0,
                   {1, 3, 10, 23, 31, 33, 34},
                   1.3f}),
    [](const auto& info) { return std::string(plane_ground::eval::to_string(info.param.preset)); });

TEST(Metrics, RellisBushIsVegetationLikeTree) {
  EXPECT_EQ(plane_ground::eval::ground_truth(19, plane_ground::eval::LabelPreset::kRellis3d,
                                             plane_ground::eval::EvaluationRule::kPatchworkPlusPlus,
                                             -2.f, 1.3f),
            plane_ground::eval::Truth::kIgnored);
  EXPECT_EQ(
      plane_ground::eval::ground_truth(19, plane_ground::eval::LabelPreset::kRellis3d,
                                       plane_ground::eval::EvaluationRule::kPatchwork, -2.f, 1.3f),
      plane_ground::eval::Truth::kGround);
  EXPECT_EQ(
      plane_ground::eval::ground_truth(19, plane_ground::eval::LabelPreset::kRellis3d,
                                       plane_ground::eval::EvaluationRule::kPatchwork, 0.f, 1.3f),
      plane_ground::eval::Truth::kNonGround);
}

TEST(Metrics, EmptyCountsHaveDocumentedValues) {
  const plane_ground::eval::Confusion none;
  EXPECT_DOUBLE_EQ(none.precision(), 1.0);
  EXPECT_DOUBLE_EQ(none.recall(), 1.0);
  EXPECT_DOUBLE_EQ(none.accuracy(), 1.0);
  plane_ground::eval::Confusion all_wrong;
  all_wrong.false_positive = 3;
  all_wrong.false_negative = 2;
  EXPECT_DOUBLE_EQ(all_wrong.precision(), 0.0);
  EXPECT_DOUBLE_EQ(all_wrong.recall(), 0.0);
  EXPECT_DOUBLE_EQ(all_wrong.f1(), 0.0);
  EXPECT_DOUBLE_EQ(all_wrong.accuracy(), 0.0);
}

TEST(Metrics, NothingPredictedGroundIsPreciseOnlyWithoutGround) {
  // Ground to find, none predicted: not "100% precise".
  plane_ground::eval::Confusion missed;
  missed.false_negative = 5;
  missed.true_negative = 7;
  EXPECT_DOUBLE_EQ(missed.precision(), 0.0);
  EXPECT_DOUBLE_EQ(missed.recall(), 0.0);
  EXPECT_DOUBLE_EQ(missed.f1(), 0.0);
  EXPECT_DOUBLE_EQ(missed.accuracy(), 7.0 / 12.0);
  // No ground to find and none predicted: every claim (none) was right.
  plane_ground::eval::Confusion no_ground;
  no_ground.true_negative = 4;
  EXPECT_DOUBLE_EQ(no_ground.precision(), 1.0);
  EXPECT_DOUBLE_EQ(no_ground.recall(), 1.0);
  EXPECT_DOUBLE_EQ(no_ground.f1(), 1.0);
  // A frame mean counts a missed frame as 0 precision.
  plane_ground::eval::MeanMetrics mean;
  plane_ground::eval::Confusion found;
  found.true_positive = 3;
  mean.add(found);
  mean.add(missed);
  EXPECT_DOUBLE_EQ(mean.precision(), 0.5);
  EXPECT_DOUBLE_EQ(mean.f1(), 0.5);
}

TEST(Metrics, ScoredFrameWithoutGroundPredictions) {
  // Two road points, one car point, nothing predicted ground.
  const std::vector<float> xyz = {5, 0, -1.7f, 6, 0, -1.7f, 4, 1, -0.5f};
  const plane_ground::eval::Confusion c = plane_ground::eval::score_frame(
      PointView::packed(xyz.data(), 3), {0, 0, 0}, {40, 40, 10},
      plane_ground::eval::LabelPreset::kSemanticKitti,
      plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f);
  EXPECT_EQ(c.false_negative, 2u);
  EXPECT_EQ(c.true_negative, 1u);
  EXPECT_DOUBLE_EQ(c.precision(), 0.0);
}

TEST(Metrics, MeanIsOverFramesAndMergesExactly) {
  plane_ground::eval::Confusion a;  // P 1/2, R 1, accuracy 1/2
  a.true_positive = 1;
  a.false_positive = 1;
  plane_ground::eval::Confusion b;  // P 1, R 1/3, accuracy 1/3 (TP 1, FN 2)
  b.true_positive = 1;
  b.false_negative = 2;
  plane_ground::eval::MeanMetrics whole;
  whole.add(a);
  whole.add(b);
  EXPECT_EQ(whole.frames, 2u);
  EXPECT_DOUBLE_EQ(whole.precision(), (0.5 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(whole.recall(), (1.0 + 1.0 / 3) / 2);
  EXPECT_DOUBLE_EQ(whole.accuracy(), (0.5 + 1.0 / 3) / 2);
  EXPECT_DOUBLE_EQ(whole.f1(), (2 * 0.5 / 1.5 + 2 * (1.0 / 3) / (4.0 / 3)) / 2);
  // The mean of frame means, not the metric of summed counts (which would give P 2/3).
  EXPECT_NE(whole.precision(), 2.0 / 3.0);

  plane_ground::eval::MeanMetrics first, second;
  first.add(a);
  second.add(b);
  first += second;
  EXPECT_EQ(first.frames, whole.frames);
  EXPECT_DOUBLE_EQ(first.f1(), whole.f1());
  EXPECT_DOUBLE_EQ(first.precision(), whole.precision());
}

TEST(Metrics, MismatchedSizesAreAnError) {
  const std::vector<float> xyz = {1, 0, 0, 2, 0, 0};
  EXPECT_THROW(plane_ground::eval::score_frame(
                   PointView::packed(xyz.data(), 2), {1}, {40, 40},
                   plane_ground::eval::LabelPreset::kSemanticKitti,
                   plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f),
               std::invalid_argument);
}

}  // namespace

// --errors' breakdown: false and missed ground by class, range band and height band, ignored
// classes and padding left out as score_frame() leaves them.
TEST(ErrorBreakdown, CountsEachErrorInItsClassRangeAndHeightBand) {
  using plane_ground::eval::ErrorBreakdown;
  // x, y, z: ranges 3, 7, 15, 60 m, a padding point, an ignored (vegetation) point.
  const std::vector<float> xyz{3.f,  0.f, -1.f, 0.f, 7.f, -1.f, 15.f, 0.f, -1.f,
                               60.f, 0.f, -1.f, 0.f, 0.f, 0.f,  8.f,  0.f, -1.f};
  const plane_ground::PointView view = plane_ground::PointView::packed(xyz.data(), 6);
  // fence called ground (false ground), road missed, car right, terrain missed, padding,
  // vegetation.
  const std::vector<std::uint32_t> labels{51, 40, 10, 72, 51, 70};
  const std::vector<std::uint8_t> predicted{1, 0, 0, 0, 1, 1};
  const std::vector<float> heights{0.05f, 0.25f, 2.f, std::numeric_limits<float>::quiet_NaN(),
                                   0.f,   0.f};
  plane_ground::eval::ErrorBreakdown e;
  e.add(view, predicted, labels, plane_ground::eval::LabelPreset::kSemanticKitti,
        plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f, &heights);
  EXPECT_EQ(e.false_ground, 1u);
  EXPECT_EQ(e.missed, 2u);
  EXPECT_EQ(e.false_ground_by_class.at(51), 1u);
  EXPECT_EQ(e.missed_by_class.at(40), 1u);
  EXPECT_EQ(e.missed_by_class.at(72), 1u);
  EXPECT_EQ(e.false_ground_by_range[0], 1u);   // 3 m: [0, 5)
  EXPECT_EQ(e.missed_by_range[1], 1u);         // 7 m: [5, 10)
  EXPECT_EQ(e.missed_by_range[5], 1u);         // 60 m: [50, inf)
  EXPECT_EQ(e.false_ground_by_height[3], 1u);  // 0.05 m: [0, 0.1)
  EXPECT_EQ(e.missed_by_height[5], 1u);        // 0.25 m: [0.2, 0.3)
  EXPECT_EQ(e.missed_by_height.back(), 1u);    // NaN: no plane
  // Without heights every error lands in the last ("no plane") band; += adds up.
  plane_ground::eval::ErrorBreakdown without;
  without.add(view, predicted, labels, plane_ground::eval::LabelPreset::kSemanticKitti,
              plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f, nullptr);
  EXPECT_EQ(without.false_ground_by_height.back(), 1u);
  e += without;
  EXPECT_EQ(e.false_ground, 2u);
  EXPECT_EQ(e.missed_by_class.at(72), 2u);
  const std::vector<float> short_heights(2, 0.f);
  EXPECT_THROW(e.add(view, predicted, labels, plane_ground::eval::LabelPreset::kSemanticKitti,
                     plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f, &short_heights),
               std::invalid_argument);
}

TEST(ErrorBreakdown, ClassNames) {
  using plane_ground::eval::class_name;
  EXPECT_EQ(plane_ground::eval::class_name(51, plane_ground::eval::LabelPreset::kSemanticKitti),
            "fence");
  EXPECT_EQ(plane_ground::eval::class_name(72, plane_ground::eval::LabelPreset::kSemanticKitti),
            "terrain");
  EXPECT_EQ(plane_ground::eval::class_name(27, plane_ground::eval::LabelPreset::kNuScenes),
            "terrain");
  EXPECT_EQ(plane_ground::eval::class_name(30, plane_ground::eval::LabelPreset::kNuScenes),
            "vegetation");
  EXPECT_EQ(plane_ground::eval::class_name(31, plane_ground::eval::LabelPreset::kNuScenes),
            "ego_vehicle");
  EXPECT_EQ(plane_ground::eval::class_name(37, plane_ground::eval::LabelPreset::kNuScenes),
            "class 37");
}
