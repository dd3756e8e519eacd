// The core without PCL: segments a KITTI .bin scan (float32 x, y, z, intensity per point) with
// plane_ground::segment_ground() and prints how much of it is ground and where the ground lies.
// Links plane_ground::core alone (Eigen and OpenMP).
//
//   example_core_kitti_bin SCAN.bin [SENSOR_HEIGHT_M]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <plane_ground/ground_segmenter.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCAN.bin [SENSOR_HEIGHT_M]\n", argv[0]);
    return 2;
  }
  std::ifstream file(argv[1], std::ios::binary | std::ios::ate);
  if (!file) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 1;
  }
  std::vector<float> xyzi(static_cast<std::size_t>(file.tellg()) / sizeof(float));
  file.seekg(0);
  file.read(reinterpret_cast<char*>(xyzi.data()),
            static_cast<std::streamsize>(xyzi.size() * sizeof(float)));

  // A view of the points where they are: 4 floats a point, x y z first.
  const plane_ground::PointView points(xyzi.data(), xyzi.size() / 4, 4 * sizeof(float));
  plane_ground::PlaneFitParams params;
  if (argc > 2) params.sensor_height_m = std::strtof(argv[2], nullptr);  // metres
  plane_ground::Workspace workspace;  // keep it across scans: the steady state allocates nothing
  plane_ground::SegmentationResult result;
  plane_ground::segment_ground(points, {}, params, workspace, result);

  std::size_t ground = 0;
  for (const std::uint8_t label : result.ground) ground += label;
  std::printf("%zu points, %zu ground; ground %.2f m under the sensor, tilt %.1f deg\n",
              points.size(), ground, result.diagnosis.used_height_m,
              result.diagnosis.estimated_tilt_deg);
  return 0;
}
