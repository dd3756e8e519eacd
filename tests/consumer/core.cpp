// plane_ground::core from the installed package, with no PCL anywhere: every core header is
// included (so none of them may need PCL: this project has no PCL include path), and
// segment_ground() runs on the synthetic scan as plain floats.
#include <cstdio>

#include <plane_ground/area_grid.h>
#include <plane_ground/baseline_params.h>
#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>

#include "synthetic_scan.h"

int main() {
  const SyntheticScan scan = synthetic_scan();
  const plane_ground::PointView view(scan.xyz.data(), scan.size(), 3 * sizeof(float));
  const plane_ground::SegmentationResult result =
      plane_ground::segment_ground(view, plane_ground::PlaneFitParams{});
  std::size_t ground = 0, box_ground = 0;
  for (std::size_t i = 0; i < result.ground.size(); ++i) {
    ground += result.ground[i] != 0;
    box_ground += result.ground[i] != 0 && i >= scan.box_begin;
  }
  std::printf("plane_ground::core consumer: %zu of %zu points are ground (%zu of the box's %zu)\n",
              ground, scan.size(), box_ground, scan.size() - scan.box_begin);
  return plausible(ground, box_ground, scan) ? 0 : 1;
}
