// Internal: the library's own .pcd reader (pcd_format.h) as PCL's types, for read_cloud() and the
// tests that compare it with PCL's reader. Not installed.
#pragma once

#include <string>
#include <utility>

#include <pcl/PCLPointCloud2.h>

#include "pcd_format.h"

namespace plane_ground::io::pcd {

constexpr bool same_type(int ours, int pcls) {
  return ours == pcls;
}
static_assert(same_type(Field::INT8, pcl::PCLPointField::INT8) &&
                  same_type(Field::UINT8, pcl::PCLPointField::UINT8) &&
                  same_type(Field::INT16, pcl::PCLPointField::INT16) &&
                  same_type(Field::UINT16, pcl::PCLPointField::UINT16) &&
                  same_type(Field::INT32, pcl::PCLPointField::INT32) &&
                  same_type(Field::UINT32, pcl::PCLPointField::UINT32) &&
                  same_type(Field::FLOAT32, pcl::PCLPointField::FLOAT32) &&
                  same_type(Field::FLOAT64, pcl::PCLPointField::FLOAT64) &&
                  same_type(Field::INT64, pcl::PCLPointField::INT64) &&
                  same_type(Field::UINT64, pcl::PCLPointField::UINT64),
              "pcd::Field's datatypes are PCL's");

/// read_pcd_file() as the pcl::PCLPointCloud2 pcl::PCDReader::read() returns for the same
/// well-formed file, and the file's VIEWPOINT into `viewpoint`.
/// @throws std::runtime_error whose one-line message starts with `path`
inline pcl::PCLPointCloud2 read_pcd(const std::string& path, Viewpoint& viewpoint) {
  Cloud read = read_pcd_file(path, viewpoint);
  pcl::PCLPointCloud2 cloud;
  for (const Field& f : read.fields) {
    pcl::PCLPointField field;
    field.name = f.name;
    field.offset = f.offset;
    field.datatype = f.datatype;
    field.count = f.count;
    cloud.fields.push_back(field);
  }
  cloud.width = read.width, cloud.height = read.height;
  cloud.point_step = read.point_step, cloud.row_step = read.row_step;
  cloud.data = std::move(read.data);
  cloud.is_bigendian = read.is_bigendian;
  cloud.is_dense = read.is_dense;
  return cloud;
}

/// The same, the VIEWPOINT left out.
inline pcl::PCLPointCloud2 read_pcd(const std::string& path) {
  Viewpoint ignored;
  return read_pcd(path, ignored);
}

}  // namespace plane_ground::io::pcd
