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
#include "mount.h"
#include "workspace.h"

namespace plane_ground::detail {

// The sensor frame of a cloud: p_sensor = to_sensor (p_cloud - origin).
struct SensorFrame {
  bool identity;
  Eigen::Matrix3f to_sensor;
  Eigen::Vector3f origin;
};

/// The points the mount estimate fits (ws.mount_points, their number ws.mount_sample_size), in
/// the sensor frame (about the sensor, whatever frame the cloud is in): about `target` entries
/// (fewer where the beam spacing's sample, ElevationBins, holds fewer) evenly spread through the
/// entry list, those between min_range_m and max_range_m of the sensor.
void sample_mount_points(const PointView& points, const EntryMap& map, const SensorFrame& sensor,
                         float min_range_m, float max_range_m, std::size_t target,
                         WorkspaceData& ws);

/// The mount estimate (estimate_mount()) of a sample of kMountSample points, redone on four times
/// as many where that sample cannot tell (see the definition). Leaves the sample used in
/// ws.mount_points.
MountEstimate sample_and_estimate_mount(const PointView& points, const EntryMap& map,
                                        const SensorFrame& sensor, float min_range_m,
                                        float max_range_m, const Eigen::Vector3f& configured_up,
                                        float prior_height_m, int threads, WorkspaceData& ws);

/// The mean azimuth spacing (degrees) of successive returns along a beam, from the mount sample
/// (`sample`, one entry in `sample_stride`): the solid angle its returns span (the 5-degree
/// azimuth bins they reach times the 2nd to 98th percentile of their elevations) per return, over
/// the height of a beam's row, `beam_spacing_deg` (without one, 0: the pattern's mean spacing).
/// 0 for a sample of fewer than 50 points. The dev scans: 0.15 to 0.45; a 0.1 s Livox Mid-360
/// frame: about 1.8.
float azimuth_return_spacing_deg(const PointColumns& sample, std::size_t sample_stride,
                                 float beam_spacing_deg);

/// Every entry's point in the working frame (p_working = rotation p + shift), packed 3 floats per
/// entry into `out`. Returns how many entries have a non-finite coordinate in the cloud: a finite
/// point near the float range's end (about 3.4e38 m) may overflow in the working frame, and is
/// then in no area like them, but is not one of them (SegmentationResult::non_finite_count).
std::size_t transform_entries(const PointView& points, const EntryMap& map,
                              const Eigen::Matrix3f& rotation, const Eigen::Vector3f& shift,
                              int threads, std::vector<float>& out);

}  // namespace plane_ground::detail
