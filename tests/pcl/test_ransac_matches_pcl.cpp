// segment_ground_ransac() (the PCL-free RANSAC baseline) against PCL's own RANSAC, run here as
// pcl::SACSegmentation with SACMODEL_PERPENDICULAR_PLANE, SAC_RANSAC, its fixed seed and refined
// coefficients on the same candidates: the core reproduces PCL's draws and steps, so both find the
// same plane and the same ground, on every simulated scenario and on every real scan when
// ../shared/data is present.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <plane_ground/io/scans.h>
#include <plane_ground/ransac_segmenter.h>
#include <plane_ground/sim/simulator.h>

#include "test_helpers.h"

using namespace plane_ground;

namespace {

struct Outcome {
  Plane plane;                       // kEmpty when no plane was found
  std::vector<std::uint8_t> ground;  // per point
};

// The RANSAC baseline's definition carried out with PCL: candidates in RansacParams' band, then
// SACSegmentation, then the same orientation, height check and classification.
Outcome pcl_reference(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const RansacParams& prm) {
  const float band_low = -RansacParams::kReflectionFactor * prm.sensor_height_m;
  const float band_high = -prm.sensor_height_m + RansacParams::kCandidateBandM;
  auto candidates = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::PointXYZ& p = (*cloud)[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && p.z >= band_low && p.z <= band_high)
      candidates->push_back(static_cast<pcl::index_t>(i));
  }
  Outcome out;
  out.plane.area_point_count = static_cast<std::uint32_t>(candidates->size());
  if (candidates->size() >= 3) {
    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setOptimizeCoefficients(true);
    sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setAxis(Eigen::Vector3f::UnitZ());
    sac.setEpsAngle(static_cast<double>(prm.max_angle_deg) * M_PI / 180.0);
    sac.setDistanceThreshold(prm.distance_threshold_m);
    sac.setMaxIterations(prm.max_iterations);
    sac.setInputCloud(cloud);
    sac.setIndices(candidates);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    sac.segment(inliers, coefficients);
    if (coefficients.values.size() == 4 && inliers.indices.size() >= 3) {
      Eigen::Vector4f c(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                        coefficients.values[3]);
      const float norm = c.head<3>().norm();
      c /= c.z() < 0.f ? -norm : norm;
      out.plane.normal = c.head<3>();
      out.plane.d = c.w();
      out.plane.fit_point_count = static_cast<std::uint32_t>(inliers.indices.size());
      out.plane.status = std::fabs(out.plane.height_at(0.f, 0.f) + prm.sensor_height_m) <=
                                 RansacParams::kMaxHeightErrorM
                             ? AreaStatus::kFitted
                             : AreaStatus::kRejectedHeight;
    }
  }
  out.ground.assign(cloud->size(), 0);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::PointXYZ& p = (*cloud)[i];
    out.ground[i] = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                    out.plane.status == AreaStatus::kFitted &&
                    std::fabs(out.plane.signed_distance(p.x, p.y, p.z)) < prm.distance_threshold_m;
  }
  return out;
}

// Differences are only allowed where rounding decides: the refit's covariance is summed in double
// here and in float by PCL, so the refitted planes differ by micrometres (up to 0.2 mm when the
// sampled plane is a poor one: one trial on hills), and a point that close to the threshold may
// fall on either side. Different draws would give planes centimetres apart when the trials are
// few, which the tests with 1 to 25 trials would catch.
void expect_same(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const RansacParams& prm,
                 const std::string& what, std::size_t& labels_differing) {
  const Outcome reference = pcl_reference(cloud, prm);
  const PointView view(reinterpret_cast<const float*>(cloud->points.data()), cloud->size(),
                       sizeof(pcl::PointXYZ));
  const SegmentationResult core = segment_ground_ransac(view, prm);
  ASSERT_EQ(core.planes.size(), 1u) << what;
  const Plane& plane = core.planes[0];
  EXPECT_EQ(plane.status, reference.plane.status) << what;
  EXPECT_EQ(plane.area_point_count, reference.plane.area_point_count) << what;
  if (reference.plane.status != AreaStatus::kEmpty) {
    EXPECT_LT((plane.normal - reference.plane.normal).norm(), 1e-3f) << what;
    EXPECT_NEAR(plane.d, reference.plane.d, 1e-3f) << what;
    EXPECT_NEAR(static_cast<double>(plane.fit_point_count),
                static_cast<double>(reference.plane.fit_point_count),
                1e-3 * reference.plane.fit_point_count + 1)
        << what;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i)
    differing += core.ground[i] != reference.ground[i];
  EXPECT_LE(differing, cloud->size() / 2000 + 1) << what;
  labels_differing += differing;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_cloud(const float* xyz, std::size_t n, std::size_t stride) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i)
    (*cloud)[i].getVector3fMap() =
        Eigen::Vector3f(xyz[stride * i], xyz[stride * i + 1], xyz[stride * i + 2]);
  return cloud;
}

}  // namespace

TEST(RansacMatchesPcl, OnEverySimulatedScenario) {
  std::size_t differing = 0, points = 0;
  for (const std::string& name : sim::scenario_names()) {
    for (std::uint64_t seed : {1u, 2u}) {
      const sim::Scenario scenario = sim::scenario(name);
      const sim::Scan scan = sim::simulate(scenario, seed);
      const auto cloud = to_cloud(scan.xyz.data(), scan.size(), 3);
      RansacParams prm;
      prm.sensor_height_m = scenario.mount.height_m;
      expect_same(cloud, prm, name + " seed " + std::to_string(seed), differing);
      points += cloud->size();
    }
  }
  std::printf("simulated: %zu of %zu labels differ from PCL's\n", differing, points);
  EXPECT_LE(differing, points / 50000) << "more than 2 labels in 100,000 differ from PCL's";
}

TEST(RansacMatchesPcl, WithFewIterationsAndATightAngle) {
  // Short searches stop on the cap, not on the adaptive count: the draws must line up one by one.
  const sim::Scenario scenario = sim::scenario("hills");
  const sim::Scan scan = sim::simulate(scenario, 3);
  const auto cloud = to_cloud(scan.xyz.data(), scan.size(), 3);
  std::size_t differing = 0;
  for (const int iterations : {1, 2, 5, 25}) {
    for (const float angle : {2.f, 10.f, 30.f}) {
      RansacParams prm;
      prm.sensor_height_m = scenario.mount.height_m;
      prm.max_iterations = iterations;
      prm.max_angle_deg = angle;
      expect_same(cloud, prm,
                  "iterations " + std::to_string(iterations) + ", angle " + std::to_string(angle),
                  differing);
    }
  }
}

TEST(RansacMatchesPcl, OnEveryRealScan) {
  const std::filesystem::path data = test::data_dir();
  if (data.empty() || !std::filesystem::is_directory(data))
    GTEST_SKIP() << "PLANE_GROUND_DATA_DIR not set or not a folder: the real scans are absent";
  struct Sequence {
    const char* path;
    float sensor_height_m;
  };
  const Sequence sequences[] = {{"semantickitti/00", 1.73f},
                                {"semantickitti/07", 1.73f},
                                {"semantickitti/spvnas", 1.73f},
                                {"nuscenes/1072", 1.84f},
                                {"nuscenes/scene-0001", 1.84f}};
  std::size_t differing = 0, points = 0, scans = 0;
  for (const Sequence& sequence : sequences) {
    const std::filesystem::path dir = data / sequence.path;
    if (!std::filesystem::is_directory(dir / "velodyne")) continue;
    for (const auto& path : test::sorted_scans(dir)) {
      const io::KittiScan scan = io::read_kitti_bin(path.string());
      const auto cloud = to_cloud(scan.xyzi.data(), scan.size(), 4);
      RansacParams prm;
      prm.sensor_height_m = sequence.sensor_height_m;
      expect_same(cloud, prm, path.string(), differing);
      points += cloud->size();
      ++scans;
    }
  }
  if (scans == 0) GTEST_SKIP() << "no sequence of " << data << " holds velodyne/*.bin scans";
  std::printf("%zu real scans: %zu of %zu labels differ from PCL's\n", scans, differing, points);
  EXPECT_LE(differing, points / 50000) << "more than 2 labels in 100,000 differ from PCL's";
}
