// A point type of your own through the PCL filter: a sensor's x, y, z plus its ring and time.
// The filter is precompiled only for PCL's common types; including its impl header compiles it
// for this one here (no PCL_NO_PRECOMPILE needed).
//
//   example_custom_point_type
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include <pcl/point_types.h>
#include <plane_ground/plane_fit_ground_filter.h>
#include <plane_ground/impl/plane_fit_ground_filter.hpp>

struct EIGEN_ALIGN16 LidarPoint {
  PCL_ADD_POINT4D;     // x, y, z (metres) and padding
  float time_s;        // seconds since the start of the sweep
  std::uint16_t ring;  // beam number
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(LidarPoint, (float, x, x)(float, y, y)(float, z, z)(
                                                  float, time_s, time_s)(std::uint16_t, ring, ring))

int main() {
  // Flat ground 1.73 m below the sensor (16 rings) and a 1.5 m post 6 m ahead.
  auto cloud = std::make_shared<pcl::PointCloud<LidarPoint>>();
  for (std::uint16_t ring = 0; ring < 16; ++ring) {
    const float range = 4.f + 1.5f * ring;
    for (int step = 0; step < 360; ++step) {
      LidarPoint p;
      const float azimuth = static_cast<float>(step) * 3.14159265f / 180.f;
      p.x = range * std::cos(azimuth), p.y = range * std::sin(azimuth), p.z = -1.73f;
      p.time_s = 0.1f * static_cast<float>(step) / 360.f, p.ring = ring;
      cloud->push_back(p);
    }
  }
  const std::size_t post_begin = cloud->size();
  for (int k = 0; k < 30; ++k) {
    LidarPoint p;
    p.x = 6.f, p.y = 0.f, p.z = -1.6f + 0.05f * static_cast<float>(k), p.time_s = 0.f, p.ring = 0;
    cloud->push_back(p);
  }

  plane_ground::PlaneFitGroundFilter<LidarPoint> filter;
  filter.setInputCloud(cloud);
  pcl::Indices ground;
  filter.filter(ground);
  std::size_t post_ground = 0;
  for (const auto index : ground) post_ground += static_cast<std::size_t>(index) >= post_begin;
  std::printf("%zu of %zu points are ground (%zu of the post's %zu)\n", ground.size(),
              cloud->size(), post_ground, cloud->size() - post_begin);
  return ground.size() > post_begin / 2 && post_ground < 10 ? 0 : 1;
}
