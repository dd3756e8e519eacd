/// @file io/clouds.h
/// @brief Point-cloud files for the tools: `.pcd` (ascii, binary, binary_compressed), `.ply` and
/// KITTI `.bin` in; labelled binary `.pcd` out, keeping every field of the input.
///
/// Every function throws std::runtime_error whose message names the file and the problem; none
/// prints. `.pcd` files are read by the library's own checked reader; PCL's PLY reader may still
/// log through PCL_ERROR: a tool that wants silence lowers pcl::console's verbosity.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

namespace plane_ground::io {

/// A cloud as read from a file: x, y, z for the filters, and the file's own fields untouched, so a
/// labelled copy can carry them all.
struct LoadedCloud {
  /// x, y, z (metres, as stored; float32 or float64 in the file), point for point in file order;
  /// width and height as in the file (organized clouds stay organized, invalid returns stay NaN).
  /// A `.pcd` file's VIEWPOINT is its `sensor_origin_` (tx, ty, tz, 0) and `sensor_orientation_`
  /// (qw, qx, qy, qz, normalized), which PlaneFitGroundFilter takes as the sensor's pose; PCL's
  /// defaults (0, the identity) without one, and for `.ply` and KITTI `.bin`.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  /// Every field of the file as PCL's readers decode it (KITTI `.bin`: x, y, z, intensity
  /// float32).
  pcl::PCLPointCloud2 fields;
};

/// Reads `.pcd` (any encoding), `.ply` or KITTI `.bin`, chosen by the extension (case-insensitive).
/// @throws std::runtime_error naming the file when it is missing, empty, truncated or malformed,
/// has an unknown extension, or lacks a numeric x, y or z field.
LoadedCloud read_cloud(const std::string& path);

/// Extracts x, y, z from a decoded cloud (fields x, y, z of type float32 or float64, count 1).
/// @param what names the cloud in error messages (usually its file)
/// @throws std::runtime_error if a field is missing, of another type, or the data is too short.
pcl::PointCloud<pcl::PointXYZ> xyz_of(const pcl::PCLPointCloud2& cloud, const std::string& what);

/// x, y, z float32 only, packed 12 bytes a point (no padding field), the cloud's width and height.
pcl::PCLPointCloud2 packed_xyz_fields(const pcl::PointCloud<pcl::PointXYZ>& cloud);

/// Type of the `label` field write_labeled_pcd() adds.
enum class LabelFieldType {
  kUint8,   ///< 1 byte a point (the default)
  kUint32,  ///< 4 bytes a point, as PCL's PointXYZL stores its label
};

/// The cloud with a `label` field appended (values from `labels`, one per point in row-major
/// order). An input field already named `label` is renamed `input_label` so that no information is
/// lost.
/// @throws std::invalid_argument if labels.size() != width * height.
pcl::PCLPointCloud2 with_label_field(const pcl::PCLPointCloud2& cloud,
                                     const std::vector<std::uint32_t>& labels,
                                     LabelFieldType type = LabelFieldType::kUint8);

/// Writes `cloud` as a binary `.pcd`: first to a temporary file beside `path`, then renamed over
/// it, so a reader never sees a half-written file and a failed write leaves no partial output.
/// `origin` and `orientation` are its VIEWPOINT (pass a read cloud's sensor_origin_ and
/// sensor_orientation_ to keep them).
/// @throws std::runtime_error naming the file if it cannot be written.
void write_pcd_binary(const std::string& path, const pcl::PCLPointCloud2& cloud,
                      const Eigen::Vector4f& origin = Eigen::Vector4f::Zero(),
                      const Eigen::Quaternionf& orientation = Eigen::Quaternionf::Identity());

/// with_label_field() then write_pcd_binary(): the tools' labelled output (1 ground, 0 non-ground).
void write_labeled_pcd(const std::string& path, const pcl::PCLPointCloud2& cloud,
                       const std::vector<std::uint32_t>& labels,
                       LabelFieldType type = LabelFieldType::kUint8,
                       const Eigen::Vector4f& origin = Eigen::Vector4f::Zero(),
                       const Eigen::Quaternionf& orientation = Eigen::Quaternionf::Identity());

/// The points `indices` of `cloud` (all fields), unorganized (height 1).
/// @throws std::invalid_argument if an index is out of range.
pcl::PCLPointCloud2 select_points(const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices);

}  // namespace plane_ground::io
