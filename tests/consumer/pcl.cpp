// plane_ground::pcl from the installed package: PlaneFitGroundFilter<pcl::PointXYZ> on the
// synthetic scan, one filter() call. Exit 0 when ground was found and the box was not all called
// ground; 1 otherwise.
#include <cstdio>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <plane_ground/plane_fit_ground_filter.h>

#include "synthetic_scan.h"

int main() {
  const SyntheticScan scan = synthetic_scan();
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (std::size_t i = 0; i < scan.size(); ++i)
    cloud->push_back(pcl::PointXYZ(scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2]));
  plane_ground::PlaneFitGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  pcl::Indices ground;
  filter.filter(ground);
  std::size_t box_ground = 0;
  for (const auto index : ground) box_ground += static_cast<std::size_t>(index) >= scan.box_begin;
  std::printf("plane_ground::pcl consumer: %zu of %zu points are ground (%zu of the box's %zu)\n",
              ground.size(), scan.size(), box_ground, scan.size() - scan.box_begin);
  return plausible(ground.size(), box_ground, scan) ? 0 : 1;
}
