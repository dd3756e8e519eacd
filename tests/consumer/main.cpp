// Filters a small synthetic scan (flat ground 1.73 m below the sensor and a box) through
// PlaneFitGroundFilter<pcl::PointXYZ> from the installed package. Exit 0 when ground was found and
// the box was not all called ground; 1 otherwise.
#include <cmath>
#include <cstdio>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <plane_ground/plane_ground.h>

int main() {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  // Ground: rings every 0.5 m from 3 m to 30 m, a point every 2 degrees, with a deterministic
  // ripple.
  for (int ring = 0; ring < 55; ++ring) {
    const float r = 3.f + 0.5f * static_cast<float>(ring);
    for (int step = 0; step < 180; ++step) {
      const float a = static_cast<float>(step) * 3.14159265f / 90.f;
      const float ripple = 0.01f * std::sin(7.f * a + static_cast<float>(ring));
      cloud->push_back(pcl::PointXYZ(r * std::cos(a), r * std::sin(a), -1.73f + ripple));
    }
  }
  // A 2 m box face 8 m ahead.
  const std::size_t box_begin = cloud->size();
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 15; ++j)
      cloud->push_back(pcl::PointXYZ(8.f, -1.f + 0.1f * static_cast<float>(i),
                                     -1.4f + 0.1f * static_cast<float>(j)));

  plane_ground::PlaneFitGroundFilter<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  pcl::Indices ground;
  filter.filter(ground);
  std::size_t box_ground = 0;
  for (const auto index : ground) box_ground += static_cast<std::size_t>(index) >= box_begin;
  std::printf("plane_ground consumer: %zu of %zu points are ground (%zu of the box's %zu)\n",
              ground.size(), cloud->size(), box_ground, cloud->size() - box_begin);
  const bool ok = ground.size() > box_begin / 2 && box_ground < (cloud->size() - box_begin) / 2;
  return ok ? 0 : 1;
}
