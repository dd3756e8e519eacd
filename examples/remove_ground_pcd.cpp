// Removes the ground from a .pcd with the PCL filter: reads IN.pcd (any point type with x, y, z;
// read as pcl::PointXYZ), writes the points that are not ground to OUT.pcd, and says how many
// were ground. One segmentation gives both sides (segment()).
//
//   example_remove_ground_pcd IN.pcd OUT.pcd [SENSOR_HEIGHT_M]
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <pcl/filters/extract_indices.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <plane_ground/plane_fit_ground_filter.h>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s IN.pcd OUT.pcd [SENSOR_HEIGHT_M]\n", argv[0]);
    return 2;
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (pcl::io::loadPCDFile(argv[1], *cloud) != 0) return 1;  // PCL says why

  plane_ground::PlaneFitGroundFilter<pcl::PointXYZ> filter;
  if (argc > 3) filter.setSensorHeight(std::strtof(argv[3], nullptr));  // metres
  filter.setInputCloud(cloud);
  pcl::Indices ground, obstacles;
  filter.segment(ground, obstacles);  // errors: PCL_ERROR, both lists empty

  pcl::PointCloud<pcl::PointXYZ> out;
  pcl::copyPointCloud(*cloud, obstacles, out);
  if (pcl::io::savePCDFileBinary(argv[2], out) != 0) return 1;
  std::printf("%zu points: %zu ground, %zu written to %s\n", cloud->size(), ground.size(),
              obstacles.size(), argv[2]);
  return 0;
}
