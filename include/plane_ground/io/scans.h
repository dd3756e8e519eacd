/// @file io/scans.h
/// @brief Readers for KITTI-format scans and SemanticKITTI / nuScenes / RELLIS-3D label files.
/// Every reader throws std::runtime_error whose message names the file and the problem.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <plane_ground/point_view.h>

namespace plane_ground::io {

/// A scan as KITTI stores it: float32 x, y, z (metres, sensor frame) and intensity per point.
struct KittiScan {
  std::vector<float> xyzi;  ///< 4 floats a point
  std::size_t size() const { return xyzi.size() / 4; }
  PointView view() const { return PointView(xyzi.data(), size(), 4 * sizeof(float)); }
};

/// Reads a KITTI `.bin` scan. @throws std::runtime_error if the file cannot be read or its size is
/// not a multiple of 16 bytes.
KittiScan read_kitti_bin(const std::string& path);

/// How a dataset stores one label per point.
enum class LabelFormat {
  kUint32,  ///< SemanticKITTI and RELLIS-3D: uint32, semantic class = value & 0xFFFF
  kUint8,   ///< nuScenes-lidarseg: uint8 class id
};

/// Reads a label file; returns the semantic class id of every point (instance bits stripped).
/// @throws std::runtime_error if unreadable or its size is not a multiple of the label size.
std::vector<std::uint32_t> read_labels(const std::string& path, LabelFormat format);

}  // namespace plane_ground::io
