#include <plane_ground/eval/metrics.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace plane_ground::eval {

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

io::LabelFormat label_format(LabelPreset preset) {
  return preset == LabelPreset::kNuScenes ? io::LabelFormat::kUint8 : io::LabelFormat::kUint32;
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

std::string class_name(std::uint32_t label, LabelPreset preset) {
  // SemanticKITTI's and nuScenes-lidarseg's class names (their own label definitions).
  static const std::map<std::uint32_t, const char*> kitti{{0, "unlabeled"},
                                                          {1, "outlier"},
                                                          {10, "car"},
                                                          {11, "bicycle"},
                                                          {13, "bus"},
                                                          {15, "motorcycle"},
                                                          {16, "on-rails"},
                                                          {18, "truck"},
                                                          {20, "other-vehicle"},
                                                          {30, "person"},
                                                          {31, "bicyclist"},
                                                          {32, "motorcyclist"},
                                                          {40, "road"},
                                                          {44, "parking"},
                                                          {48, "sidewalk"},
                                                          {49, "other-ground"},
                                                          {50, "building"},
                                                          {51, "fence"},
                                                          {52, "other-structure"},
                                                          {60, "lane-marking"},
                                                          {70, "vegetation"},
                                                          {71, "trunk"},
                                                          {72, "terrain"},
                                                          {80, "pole"},
                                                          {81, "traffic-sign"},
                                                          {99, "other-object"},
                                                          {252, "moving-car"},
                                                          {253, "moving-bicyclist"},
                                                          {254, "moving-person"},
                                                          {255, "moving-motorcyclist"},
                                                          {256, "moving-on-rails"},
                                                          {257, "moving-bus"},
                                                          {258, "moving-truck"},
                                                          {259, "moving-other-vehicle"}};
  static const char* const nuscenes[] = {"noise",
                                         "animal",
                                         "adult",
                                         "child",
                                         "construction_worker",
                                         "personal_mobility",
                                         "police_officer",
                                         "stroller",
                                         "wheelchair",
                                         "barrier",
                                         "debris",
                                         "pushable_pullable",
                                         "trafficcone",
                                         "bicycle_rack",
                                         "bicycle",
                                         "bus.bendy",
                                         "bus.rigid",
                                         "car",
                                         "construction",
                                         "emergency.ambulance",
                                         "emergency.police",
                                         "motorcycle",
                                         "trailer",
                                         "truck",
                                         "driveable_surface",
                                         "other_flat",
                                         "sidewalk",
                                         "terrain",
                                         "manmade",
                                         "static_other",
                                         "vegetation",
                                         "ego_vehicle"};
  if (preset == LabelPreset::kSemanticKitti) {
    const auto it = kitti.find(label);
    if (it != kitti.end()) return it->second;
  } else if (preset == LabelPreset::kNuScenes) {
    if (label < sizeof nuscenes / sizeof nuscenes[0]) return nuscenes[label];
  }
  return "class " + std::to_string(label);
}

const std::vector<float>& ErrorBreakdown::range_edges() {
  static const std::vector<float> edges{
      0.f, 5.f, 10.f, 20.f, 30.f, 50.f, std::numeric_limits<float>::infinity()};
  return edges;
}

const std::vector<float>& ErrorBreakdown::height_edges() {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  static const std::vector<float> edges{-kInf, -0.5f, -0.2f, 0.f, 0.1f,
                                        0.2f,  0.3f,  0.5f,  1.f, kInf};
  return edges;
}

ErrorBreakdown::ErrorBreakdown()
    : false_ground_by_range(range_edges().size() - 1),
      missed_by_range(range_edges().size() - 1),
      false_ground_by_height(height_edges().size()),
      missed_by_height(height_edges().size()) {}

namespace {
// The band [edges[i], edges[i + 1]) holding v; edges.size() - 1 (one past the bands) for NaN.
std::size_t band_of(const std::vector<float>& edges, float v) {
  if (!(v == v)) return edges.size() - 1;
  std::size_t band = 0;
  while (band + 2 < edges.size() && v >= edges[band + 1]) ++band;
  return band;
}
}  // namespace

void ErrorBreakdown::add(const PointView& points, const std::vector<std::uint8_t>& predicted_ground,
                         const std::vector<std::uint32_t>& labels, LabelPreset preset,
                         EvaluationRule rule, float sensor_height_m,
                         const std::vector<float>* height_above_plane) {
  if (predicted_ground.size() != points.size() || labels.size() != points.size() ||
      (height_above_plane && height_above_plane->size() != points.size()))
    throw std::invalid_argument("ErrorBreakdown::add: " + std::to_string(points.size()) +
                                " points, " + std::to_string(predicted_ground.size()) +
                                " predictions and " + std::to_string(labels.size()) +
                                " labels must match (and the heights, if given)");
  const float no_height = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float* p = points.xyz(i);
    if (p[0] == 0.f && p[1] == 0.f && p[2] == 0.f) continue;  // padding, as score_frame()
    const Truth truth = ground_truth(labels[i], preset, rule, p[2], sensor_height_m);
    if (truth == Truth::kIgnored) continue;
    const bool predicted = predicted_ground[i] != 0;
    const bool is_ground = truth == Truth::kGround;
    if (predicted == is_ground) continue;
    const std::size_t range = band_of(range_edges(), std::hypot(p[0], p[1]));
    const std::size_t height =
        band_of(height_edges(), height_above_plane ? (*height_above_plane)[i] : no_height);
    if (predicted) {
      ++false_ground, ++false_ground_by_class[labels[i]];
      if (range < false_ground_by_range.size()) ++false_ground_by_range[range];
      ++false_ground_by_height[height];
    } else {
      ++missed, ++missed_by_class[labels[i]];
      if (range < missed_by_range.size()) ++missed_by_range[range];
      ++missed_by_height[height];
    }
  }
}

ErrorBreakdown& ErrorBreakdown::operator+=(const ErrorBreakdown& other) {
  for (const auto& [label, count] : other.false_ground_by_class)
    false_ground_by_class[label] += count;
  for (const auto& [label, count] : other.missed_by_class) missed_by_class[label] += count;
  for (std::size_t b = 0; b < false_ground_by_range.size(); ++b) {
    false_ground_by_range[b] += other.false_ground_by_range[b];
    missed_by_range[b] += other.missed_by_range[b];
  }
  for (std::size_t b = 0; b < false_ground_by_height.size(); ++b) {
    false_ground_by_height[b] += other.false_ground_by_height[b];
    missed_by_height[b] += other.missed_by_height[b];
  }
  false_ground += other.false_ground, missed += other.missed;
  return *this;
}

}  // namespace plane_ground::eval
