#include <plane_ground/io/clouds.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <pcl/PCLPointField.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <unistd.h>

#include <plane_ground/io/scans.h>

#include "pcd_reader.h"

namespace plane_ground::io {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The checks PCL's readers do not make with a clear message: the file is there, is a file, has
// bytes.
void require_nonempty_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw std::runtime_error(path + ": no such file");
  if (fs::is_directory(status)) throw std::runtime_error(path + ": is a directory, not a file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot read its size (" + ec.message() + ")");
  if (size == 0) throw std::runtime_error(path + ": file is empty");
}

std::size_t point_count(const pcl::PCLPointCloud2& cloud) {
  return static_cast<std::size_t>(cloud.width) * cloud.height;
}

// Points are packed point_step apart in every cloud PCL's readers produce; a cloud that claims more
// points than its bytes hold would be read out of bounds.
void require_data_size(const pcl::PCLPointCloud2& cloud, const std::string& what) {
  const std::size_t needed = point_count(cloud) * cloud.point_step;
  if (cloud.data.size() < needed)
    throw std::runtime_error(what + ": " + std::to_string(point_count(cloud)) + " points of " +
                             std::to_string(cloud.point_step) + " bytes need " +
                             std::to_string(needed) + " bytes of data, found " +
                             std::to_string(cloud.data.size()));
}

// .pcd files go through our own reader (src/io/pcd_reader.h): PCL 1.13's PCDReader corrupts memory
// on lying headers (fuzz_pcd). PLY stays with PCL's PLYReader.
pcl::PCLPointCloud2 read_ply_file(const std::string& path) {
  pcl::PCLPointCloud2 cloud;
  int status = 0;
  try {
    pcl::PLYReader reader;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    status = reader.read(path, cloud, origin, orientation, version);
  } catch (const pcl::PCLException& e) {
    throw std::runtime_error(path + ": " + e.detailedMessage());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (status < 0)
    throw std::runtime_error(path +
                             ": not a valid PLY file (truncated or malformed; PCL's reader "
                             "returned " +
                             std::to_string(status) + ")");
  return cloud;
}

// Fields named `names`, float32 each, packed: the layout of a KITTI .bin (x y z intensity).
pcl::PCLPointCloud2 packed_float_cloud(const std::vector<std::string>& names, const float* values,
                                       std::size_t n, std::uint32_t width, std::uint32_t height) {
  pcl::PCLPointCloud2 out;
  for (std::size_t f = 0; f < names.size(); ++f) {
    pcl::PCLPointField field;
    field.name = names[f];
    field.offset = static_cast<std::uint32_t>(4 * f);
    field.datatype = pcl::PCLPointField::FLOAT32;
    field.count = 1;
    out.fields.push_back(field);
  }
  out.width = width;
  out.height = height;
  out.point_step = static_cast<std::uint32_t>(4 * names.size());
  out.row_step = out.point_step * width;
  out.is_dense = false;
  out.data.resize(n * out.point_step);
  if (!out.data.empty()) std::memcpy(out.data.data(), values, out.data.size());
  return out;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> xyz_of(const pcl::PCLPointCloud2& cloud, const std::string& what) {
  require_data_size(cloud, what);
  const pcl::PCLPointField* axes[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    for (const pcl::PCLPointField& f : cloud.fields)
      if (f.name == names[a]) axes[a] = &f;
    if (!axes[a]) throw std::runtime_error(what + ": has no '" + names[a] + "' field");
    const pcl::PCLPointField& f = *axes[a];
    if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64)
      throw std::runtime_error(what + ": field '" + names[a] +
                               "' must be float32 or float64 (PCD type F, size 4 or 8)");
    const std::size_t size = f.datatype == pcl::PCLPointField::FLOAT32 ? 4 : 8;
    if (f.count != 1 || f.offset + size > cloud.point_step)
      throw std::runtime_error(what + ": field '" + names[a] + "' has count " +
                               std::to_string(f.count) + " or lies outside the point");
  }
  pcl::PointCloud<pcl::PointXYZ> out;
  const std::size_t n = point_count(cloud);
  out.resize(n);
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = cloud.data.data() + i * cloud.point_step;
    float v[3];
    for (int a = 0; a < 3; ++a) {
      if (axes[a]->datatype == pcl::PCLPointField::FLOAT32) {
        std::memcpy(&v[a], point + axes[a]->offset, sizeof(float));
      } else {
        double d;
        std::memcpy(&d, point + axes[a]->offset, sizeof(double));
        v[a] = static_cast<float>(d);
      }
    }
    out[i].x = v[0];
    out[i].y = v[1];
    out[i].z = v[2];
    dense = dense && std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
  }
  // resize() made the cloud unorganized; restore the file's shape.
  out.width = cloud.width;
  out.height = cloud.height;
  out.is_dense = dense;
  return out;
}

LoadedCloud read_cloud(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".pcd" && ext != ".ply" && ext != ".bin")
    throw std::runtime_error(path + ": unknown file type '" + ext +
                             "' (expected .pcd, .ply or KITTI .bin)");
  require_nonempty_file(path);
  LoadedCloud loaded;
  pcd::Viewpoint viewpoint;
  if (ext == ".bin") {
    const KittiScan scan = read_kitti_bin(path);
    loaded.fields = packed_float_cloud({"x", "y", "z", "intensity"}, scan.xyzi.data(), scan.size(),
                                       static_cast<std::uint32_t>(scan.size()), 1);
  } else {
    loaded.fields = ext == ".ply" ? read_ply_file(path) : pcd::read_pcd(path, viewpoint);
  }
  if (point_count(loaded.fields) == 0) throw std::runtime_error(path + ": holds no points");
  loaded.xyz = xyz_of(loaded.fields, path);
  loaded.xyz.sensor_origin_ = viewpoint.origin;
  loaded.xyz.sensor_orientation_ = viewpoint.orientation;
  return loaded;
}

pcl::PCLPointCloud2 packed_xyz_fields(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<float> xyz(3 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    xyz[3 * i] = cloud[i].x;
    xyz[3 * i + 1] = cloud[i].y;
    xyz[3 * i + 2] = cloud[i].z;
  }
  pcl::PCLPointCloud2 out =
      packed_float_cloud({"x", "y", "z"}, xyz.data(), cloud.size(), cloud.width, cloud.height);
  out.is_dense = cloud.is_dense;
  return out;
}

pcl::PCLPointCloud2 with_label_field(const pcl::PCLPointCloud2& cloud,
                                     const std::vector<std::uint32_t>& labels,
                                     LabelFieldType type) {
  const std::size_t n = point_count(cloud);
  if (labels.size() != n)
    throw std::invalid_argument("with_label_field: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(n) + " points");
  require_data_size(cloud, "with_label_field input");
  const std::uint32_t label_size = type == LabelFieldType::kUint8 ? 1 : 4;

  pcl::PCLPointCloud2 out;
  out.header = cloud.header;
  out.width = cloud.width;
  out.height = cloud.height;
  out.is_bigendian = cloud.is_bigendian;
  out.is_dense = cloud.is_dense;
  out.fields = cloud.fields;
  for (pcl::PCLPointField& f : out.fields)
    if (f.name == "label") f.name = "input_label";
  pcl::PCLPointField label;
  label.name = "label";
  label.offset = cloud.point_step;
  label.datatype =
      type == LabelFieldType::kUint8 ? pcl::PCLPointField::UINT8 : pcl::PCLPointField::UINT32;
  label.count = 1;
  out.fields.push_back(label);
  out.point_step = cloud.point_step + label_size;
  out.row_step = out.point_step * out.width;
  out.data.resize(n * out.point_step);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* dst = out.data.data() + i * out.point_step;
    if (cloud.point_step > 0)
      std::memcpy(dst, cloud.data.data() + i * cloud.point_step, cloud.point_step);
    if (type == LabelFieldType::kUint8) {
      dst[cloud.point_step] = static_cast<std::uint8_t>(std::min<std::uint32_t>(labels[i], 255u));
    } else {
      std::memcpy(dst + cloud.point_step, &labels[i], sizeof(std::uint32_t));
    }
  }
  return out;
}

void write_pcd_binary(const std::string& path, const pcl::PCLPointCloud2& cloud,
                      const Eigen::Vector4f& origin, const Eigen::Quaternionf& orientation) {
  if (point_count(cloud) == 0)
    throw std::runtime_error(path + ": refusing to write a cloud with no points");
  require_data_size(cloud, path);
  const fs::path target(path);
  // Same directory as the target, so the rename cannot cross file systems.
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  int status = 0;
  try {
    pcl::PCDWriter writer;
    status = writer.writeBinary(tmp.string(), cloud, origin, orientation);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot write (" + e.what() + ")");
  }
  std::error_code ec;
  if (status < 0) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write (is the folder there and writable?)");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot move the written file into place (" + ec.message() +
                             ")");
  }
}

void write_labeled_pcd(const std::string& path, const pcl::PCLPointCloud2& cloud,
                       const std::vector<std::uint32_t>& labels, LabelFieldType type,
                       const Eigen::Vector4f& origin, const Eigen::Quaternionf& orientation) {
  write_pcd_binary(path, with_label_field(cloud, labels, type), origin, orientation);
}

pcl::PCLPointCloud2 select_points(const pcl::PCLPointCloud2& cloud, const pcl::Indices& indices) {
  require_data_size(cloud, "select_points input");
  const std::size_t n = point_count(cloud);
  pcl::PCLPointCloud2 out;
  out.header = cloud.header;
  out.fields = cloud.fields;
  out.is_bigendian = cloud.is_bigendian;
  out.point_step = cloud.point_step;
  out.width = static_cast<std::uint32_t>(indices.size());
  out.height = 1;
  out.row_step = out.point_step * out.width;
  out.is_dense = cloud.is_dense;
  out.data.resize(indices.size() * cloud.point_step);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto i = indices[k];
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      throw std::invalid_argument("select_points: index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(n) + ")");
    std::memcpy(out.data.data() + k * cloud.point_step,
                cloud.data.data() + static_cast<std::size_t>(i) * cloud.point_step,
                cloud.point_step);
  }
  return out;
}

}  // namespace plane_ground::io
