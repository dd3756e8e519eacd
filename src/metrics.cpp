#include <plane_ground/metrics.h>

#include <stdexcept>

namespace plane_ground {

LabelPreset parse_label_preset(const std::string& name) {
  if (name == "semantickitti") return LabelPreset::kSemanticKitti;
  if (name == "nuscenes") return LabelPreset::kNuScenes;
  if (name == "rellis3d") return LabelPreset::kRellis3d;
  throw std::invalid_argument("unknown label preset '" + name +
                              "' (expected semantickitti, nuscenes or rellis3d)");
}

const char* to_string(LabelPreset preset) {
  switch (preset) {
    case LabelPreset::kSemanticKitti:
      return "semantickitti";
    case LabelPreset::kNuScenes:
      return "nuscenes";
    case LabelPreset::kRellis3d:
      return "rellis3d";
  }
  return "unknown";
}

EvaluationRule parse_rule(const std::string& name) {
  if (name == "patchwork++") return EvaluationRule::kPatchworkPlusPlus;
  if (name == "patchwork") return EvaluationRule::kPatchwork;
  throw std::invalid_argument("unknown evaluation rule '" + name +
                              "' (expected patchwork++ or patchwork)");
}

const char* to_string(EvaluationRule rule) {
  return rule == EvaluationRule::kPatchwork ? "patchwork" : "patchwork++";
}

LabelFormat label_format(LabelPreset preset) {
  return preset == LabelPreset::kNuScenes ? LabelFormat::kUint8 : LabelFormat::kUint32;
}

float default_sensor_height(LabelPreset preset) {
  switch (preset) {
    case LabelPreset::kSemanticKitti:
      return 1.73f;
    case LabelPreset::kNuScenes:
      return 1.84f;
    case LabelPreset::kRellis3d:
      return 1.3f;
  }
  return 1.73f;
}

namespace {

enum class Kind { kGround, kNonGround, kVegetation, kIgnored };

// Class maps of shared/data/README.md.
Kind classify_label(std::uint32_t label, LabelPreset preset) {
  switch (preset) {
    case LabelPreset::kSemanticKitti:
      switch (label) {
        case 40:
        case 44:
        case 48:
        case 49:
        case 60:
        case 72:
          return Kind::kGround;
        case 70:
          return Kind::kVegetation;
        case 0:
        case 1:
          return Kind::kIgnored;
        default:
          return Kind::kNonGround;
      }
    case LabelPreset::kNuScenes:
      switch (label) {
        case 24:
        case 25:
        case 26:
        case 27:
          return Kind::kGround;
        case 30:
          return Kind::kVegetation;
        case 0:
        case 31:
          return Kind::kIgnored;
        default:
          return Kind::kNonGround;
      }
    case LabelPreset::kRellis3d:
      switch (label) {
        case 1:
        case 3:
        case 10:
        case 23:
        case 31:
        case 33:
        case 34:
          return Kind::kGround;
        case 4:
        case 19:
          return Kind::kVegetation;
        case 0:
          return Kind::kIgnored;
        default:
          return Kind::kNonGround;
      }
  }
  return Kind::kIgnored;
}

double ratio(std::uint64_t numerator, std::uint64_t denominator, double if_empty) {
  return denominator == 0 ? if_empty
                          : static_cast<double>(numerator) / static_cast<double>(denominator);
}

}  // namespace

Truth ground_truth(std::uint32_t label, LabelPreset preset, EvaluationRule rule, float z,
                   float sensor_height_m) {
  switch (classify_label(label, preset)) {
    case Kind::kGround:
      return Truth::kGround;
    case Kind::kNonGround:
      return Truth::kNonGround;
    case Kind::kIgnored:
      return Truth::kIgnored;
    case Kind::kVegetation:
      if (rule == EvaluationRule::kPatchworkPlusPlus) return Truth::kIgnored;
      return z < -0.75f * sensor_height_m ? Truth::kGround : Truth::kNonGround;
  }
  return Truth::kIgnored;
}

double Confusion::precision() const {
  // Nothing predicted ground: right only when there was no ground to find.
  const double if_none_predicted = true_positive + false_negative == 0 ? 1.0 : 0.0;
  return ratio(true_positive, true_positive + false_positive, if_none_predicted);
}
double Confusion::recall() const {
  return ratio(true_positive, true_positive + false_negative, 1.0);
}
double Confusion::f1() const {
  const double p = precision(), r = recall();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}
double Confusion::accuracy() const {
  return ratio(true_positive + true_negative, counted(), 1.0);
}
Confusion& Confusion::operator+=(const Confusion& other) {
  true_positive += other.true_positive;
  false_positive += other.false_positive;
  true_negative += other.true_negative;
  false_negative += other.false_negative;
  return *this;
}

Confusion score_frame(const PointView& points, const std::vector<std::uint8_t>& predicted_ground,
                      const std::vector<std::uint32_t>& labels, LabelPreset preset,
                      EvaluationRule rule, float sensor_height_m) {
  if (predicted_ground.size() != points.size() || labels.size() != points.size())
    throw std::invalid_argument("score_frame: " + std::to_string(points.size()) + " points, " +
                                std::to_string(predicted_ground.size()) + " predictions and " +
                                std::to_string(labels.size()) + " labels must match");
  Confusion c;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float* p = points.xyz(i);
    if (p[0] == 0.f && p[1] == 0.f && p[2] == 0.f) continue;  // padding, not a return
    const Truth truth = ground_truth(labels[i], preset, rule, p[2], sensor_height_m);
    if (truth == Truth::kIgnored) continue;
    const bool predicted = predicted_ground[i] != 0;
    if (truth == Truth::kGround) {
      (predicted ? c.true_positive : c.false_negative) += 1;
    } else {
      (predicted ? c.false_positive : c.true_negative) += 1;
    }
  }
  return c;
}

void MeanMetrics::add(const Confusion& frame) {
  precision_sum += frame.precision();
  recall_sum += frame.recall();
  f1_sum += frame.f1();
  accuracy_sum += frame.accuracy();
  ++frames;
}

MeanMetrics& MeanMetrics::operator+=(const MeanMetrics& other) {
  precision_sum += other.precision_sum;
  recall_sum += other.recall_sum;
  f1_sum += other.f1_sum;
  accuracy_sum += other.accuracy_sum;
  frames += other.frames;
  return *this;
}

}  // namespace plane_ground
