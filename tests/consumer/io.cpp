// plane_ground::io from the installed package: the synthetic scan written as a labelled binary
// .pcd and read back, and the plane-fit parameters through YAML and back. Exit 0 when both round
// trips keep what went in; 1 otherwise.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <plane_ground/io/clouds.h>
#include <plane_ground/io/params_yaml.h>
#include <plane_ground/plane_fit_params.h>

#include "synthetic_scan.h"

int main(int argc, char** argv) {
  const std::string path = std::string(argc > 1 ? argv[1] : ".") + "/consumer_io.pcd";
  const SyntheticScan scan = synthetic_scan();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (std::size_t i = 0; i < scan.size(); ++i)
    cloud.push_back(pcl::PointXYZ(scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2]));
  std::vector<std::uint32_t> labels(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) labels[i] = i < scan.box_begin;
  plane_ground::io::write_labeled_pcd(path, plane_ground::io::packed_xyz_fields(cloud), labels);
  const plane_ground::io::LoadedCloud read = plane_ground::io::read_cloud(path);
  bool same = read.xyz.size() == cloud.size();
  for (std::size_t i = 0; same && i < cloud.size(); ++i)
    same =
        read.xyz[i].x == cloud[i].x && read.xyz[i].y == cloud[i].y && read.xyz[i].z == cloud[i].z;

  plane_ground::PlaneFitParams params;
  params.distance_threshold_m = 0.25f;
  plane_ground::PlaneFitParams back;
  plane_ground::io::from_yaml(plane_ground::io::to_yaml(params), back);
  same = same && back.distance_threshold_m == 0.25f;
  std::printf("plane_ground::io consumer: %zu points written and read back %s\n", cloud.size(),
              same ? "unchanged" : "CHANGED");
  return same ? 0 : 1;
}
