/// @file eval/metrics.h
/// @brief Ground-segmentation scores under the field's evaluation rules (shared/data/README.md).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <plane_ground/io/scans.h>
#include <plane_ground/point_view.h>

namespace plane_ground::eval {

/// The datasets whose class ids the evaluator knows.
enum class LabelPreset { kSemanticKitti, kNuScenes, kRellis3d };

/// Which points count, and as what.
enum class EvaluationRule {
  kPatchworkPlusPlus,  ///< vegetation, unlabeled and outliers are left out of the counts (default)
  kPatchwork,  ///< vegetation below -0.75 x sensor height counts as ground, above as non-ground
};

/// Ground truth of one labelled point under a rule.
enum class Truth : std::uint8_t { kNonGround = 0, kGround = 1, kIgnored = 2 };

/// Parses "semantickitti", "nuscenes", "rellis3d". @throws std::invalid_argument otherwise.
LabelPreset parse_label_preset(const std::string& name);
const char* to_string(LabelPreset preset);
/// Parses "patchwork++" and "patchwork". @throws std::invalid_argument otherwise.
EvaluationRule parse_rule(const std::string& name);
const char* to_string(EvaluationRule rule);
/// The label file format of a preset.
io::LabelFormat label_format(LabelPreset preset);
/// Default sensor height (metres) of a preset's sensor: 1.73, 1.84, 1.3.
float default_sensor_height(LabelPreset preset);

/// Ground truth of a point with semantic class `label` and height `z` (metres, sensor frame; only
/// the Patchwork rule reads it, for vegetation).
Truth ground_truth(std::uint32_t label, LabelPreset preset, EvaluationRule rule, float z,
                   float sensor_height_m);

/// Confusion counts of ground (positive) against non-ground.
struct Confusion {
  std::uint64_t true_positive = 0, false_positive = 0, true_negative = 0, false_negative = 0;

  /// TP / (TP + FP). When nothing was predicted ground (TP + FP = 0): 1 if the frame has no ground
  /// to find (TP + FN = 0), else 0 (a frame that found none of its ground is not "100% precise";
  /// its F1 is 0 too).
  double precision() const;
  /// TP / (TP + FN); 1 when there is no ground to find.
  double recall() const;
  /// Harmonic mean of precision and recall; 0 when both are 0.
  double f1() const;
  /// (TP + TN) / all counted; 1 when nothing was counted.
  double accuracy() const;
  std::uint64_t counted() const {
    return true_positive + false_positive + true_negative + false_negative;
  }
  Confusion& operator+=(const Confusion& other);
};

/// Scores one frame. `predicted_ground[i]` (non-zero = ground) and `labels[i]` belong to point i.
/// Points at exactly (0, 0, 0) are padding (RELLIS-3D) and are not counted.
/// @throws std::invalid_argument if the three sizes differ.
Confusion score_frame(const PointView& points, const std::vector<std::uint8_t>& predicted_ground,
                      const std::vector<std::uint32_t>& labels, LabelPreset preset,
                      EvaluationRule rule, float sensor_height_m);

/// Per-frame metrics averaged over frames, the way a sequence's figures are reported. Keeps sums,
/// so that means over shards of a sequence merge exactly.
struct MeanMetrics {
  double precision_sum = 0, recall_sum = 0, f1_sum = 0, accuracy_sum = 0;
  std::size_t frames = 0;

  void add(const Confusion& frame);
  MeanMetrics& operator+=(const MeanMetrics& other);
  double precision() const { return frames ? precision_sum / static_cast<double>(frames) : 0.0; }
  double recall() const { return frames ? recall_sum / static_cast<double>(frames) : 0.0; }
  double f1() const { return frames ? f1_sum / static_cast<double>(frames) : 0.0; }
  double accuracy() const { return frames ? accuracy_sum / static_cast<double>(frames) : 0.0; }
};

/// The name of a semantic class of a preset ("fence", "terrain", ...; "class N" when unknown).
std::string class_name(std::uint32_t label, LabelPreset preset);

/// Where a method's errors lie: false ground (non-ground points it called ground) and missed
/// ground (ground points it did not), by class, by horizontal range band and by height above the
/// local ground plane, as plane_ground_eval --errors prints them. Counts points, summed over
/// frames, under the same rule as score_frame() (ignored classes are left out).
struct ErrorBreakdown {
  /// Range bands (m): [0, 5), [5, 10), [10, 20), [20, 30), [30, 50), [50, inf).
  static const std::vector<float>& range_edges();
  /// Height bands above the local plane (m): below -0.5, [-0.5, -0.2), [-0.2, 0), [0, 0.1),
  /// [0.1, 0.2), [0.2, 0.3), [0.3, 0.5), [0.5, 1), 1 and above; then one band for points without
  /// a plane (no heights given, or NaN).
  static const std::vector<float>& height_edges();

  std::map<std::uint32_t, std::uint64_t> false_ground_by_class, missed_by_class;
  std::vector<std::uint64_t> false_ground_by_range, missed_by_range;    ///< one per range band
  std::vector<std::uint64_t> false_ground_by_height, missed_by_height;  ///< one per height band
  std::uint64_t false_ground = 0, missed = 0;

  ErrorBreakdown();
  /// Adds one frame. `height_above_plane` (metres, one per point; may be null) is each point's
  /// signed height above the plane of its area; the range is hypot(x, y) of `points`.
  /// @throws std::invalid_argument if the sizes differ.
  void add(const PointView& points, const std::vector<std::uint8_t>& predicted_ground,
           const std::vector<std::uint32_t>& labels, LabelPreset preset, EvaluationRule rule,
           float sensor_height_m, const std::vector<float>* height_above_plane);
  ErrorBreakdown& operator+=(const ErrorBreakdown& other);
};

}  // namespace plane_ground::eval
