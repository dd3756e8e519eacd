// Internal: the frames of segment_ground()'s mount step (src/core/working_frame.cpp): the sensor
// frame the mount estimate samples, and the working frame (sensor at the origin, levelled when the
// scan says so) the steps run in. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <plane_ground/point_view.h>

#include "core_support.h"
#include "workspace.h"

namespace plane_ground::detail {

// The sensor frame of a cloud: p_sensor = to_sensor (p_cloud - origin).
struct SensorFrame {
  bool identity;
  Eigen::Matrix3f to_sensor;
  Eigen::Vector3f origin;
};

/// The points the mount estimate fits (ws.mount_points), in the sensor frame (about the sensor,
/// whatever frame the cloud is in): about `target` entries (fewer where the beam spacing's sample,
/// ElevationBins, holds fewer) evenly spread through the entry list, those between min_range_m and
/// max_range_m of the sensor. Returns their number.
std::size_t sample_mount_points(const PointView& points, const EntryMap& map,
                                const SensorFrame& sensor, float min_range_m, float max_range_m,
                                std::size_t target, WorkspaceData& ws);

/// Every entry's point in the working frame (p_working = rotation p + shift), packed 3 floats per
/// entry into `out`.
void transform_entries(const PointView& points, const EntryMap& map,
                       const Eigen::Matrix3f& rotation, const Eigen::Vector3f& shift, int threads,
                       std::vector<float>& out);

}  // namespace plane_ground::detail
