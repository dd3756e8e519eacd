// plane_ground::eval from the installed package: the core's labels of the synthetic scan scored
// against its truth (ground: SemanticKITTI road, the box: building). Exit 0 when the F1 is
// plausible; 1 otherwise.
#include <cstdint>
#include <cstdio>
#include <vector>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/ground_segmenter.h>

#include "synthetic_scan.h"

int main() {
  const SyntheticScan scan = synthetic_scan();
  const plane_ground::PointView view(scan.xyz.data(), scan.size(), 3 * sizeof(float));
  const plane_ground::SegmentationResult result =
      plane_ground::segment_ground(view, plane_ground::PlaneFitParams{});
  constexpr std::uint32_t kRoad = 40, kBuilding = 50;  // SemanticKITTI class ids
  std::vector<std::uint32_t> labels(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) labels[i] = i < scan.box_begin ? kRoad : kBuilding;
  const plane_ground::eval::Confusion confusion = plane_ground::eval::score_frame(
      view, result.ground, labels, plane_ground::eval::LabelPreset::kSemanticKitti,
      plane_ground::eval::EvaluationRule::kPatchworkPlusPlus, 1.73f);
  std::printf("plane_ground::eval consumer: F1 %.2f over %llu points\n", 100.0 * confusion.f1(),
              static_cast<unsigned long long>(confusion.counted()));
  return confusion.f1() > 0.9 ? 0 : 1;
}
