// Simulated scenes and scoring shared by the baseline filters' tests (test_ransac_ground_filter,
// test_gpf_ground_filter): a KITTI-like organized HDL-64 scan from the simulator, with truth.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <plane_ground/sim/simulator.h>

namespace plane_ground::test {

namespace sim = plane_ground::sim;

constexpr float kHeight = 1.73f;

// Scenes come from the project's one scene generator, the LiDAR simulator: a KITTI-like HDL-64 at
// kHeight over a flat road, with a parked van (a 3 m x 3 m box, 2.73 m tall, its top 1 m above the
// sensor) at (8, -4) unless a test builds its own scene.
inline sim::Scene road_with_van() {
  sim::Scene scene;
  scene.flat_ground().box(8.f, -4.f, 3.f, 3.f, kHeight + 1.f, 0.f, sim::label::kCar);
  return scene;
}

struct LabelledScan {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  // organized 64 x azimuths, NaN where no return
  std::vector<std::uint8_t> ground;           // truth per point: sim::is_ground_label
};

// Organized, so that row / column indices below name a beam and an azimuth step, and the sky rays
// are NaN entries as in a real organized scan.
inline LabelledScan simulate(const sim::Scene& scene, std::uint64_t seed, int azimuths = 720) {
  sim::SensorModel sensor = sim::sensor_model("hdl64");
  sensor.azimuth_steps = azimuths;
  sensor.organized = true;
  sim::Mount mount;
  mount.height_m = kHeight;
  const sim::Scan scan = sim::simulate(scene, sensor, mount, seed);
  LabelledScan out;
  out.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(scan.width, scan.height);
  out.ground.resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    pcl::PointXYZ& p = (*out.cloud)[i];
    p.x = scan.xyz[3 * i], p.y = scan.xyz[3 * i + 1], p.z = scan.xyz[3 * i + 2];
    out.ground[i] = sim::is_ground_label(scan.labels[i]) ? 1 : 0;
  }
  out.cloud->is_dense = false;
  return out;
}

inline std::set<pcl::index_t> as_set(const pcl::Indices& v) {
  return {v.begin(), v.end()};
}

struct Rates {
  double precision, recall;
};
// Precision and recall of `kept` (ground predictions) against truth, over points where `select`
// holds.
template <typename Select>
Rates score(const LabelledScan& scan, const pcl::Indices& kept, Select select) {
  std::vector<std::uint8_t> predicted(scan.ground.size(), 0);
  for (pcl::index_t i : kept) predicted[i] = 1;
  double tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (!select((*scan.cloud)[i])) continue;
    tp += predicted[i] && scan.ground[i];
    fp += predicted[i] && !scan.ground[i];
    fn += !predicted[i] && scan.ground[i];
  }
  return {tp + fp > 0 ? tp / (tp + fp) : 1.0, tp + fn > 0 ? tp / (tp + fn) : 1.0};
}

}  // namespace plane_ground::test
