/// @file plane_fit_params.h
/// @brief Parameters of the plane-fitting ground segmentation (docs/ARCHITECTURE.md, "The method").
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include <plane_ground/area_grid.h>

namespace plane_ground {

/// Where the sensor sits in the frame the cloud is expressed in: the cloud's points are
/// p_cloud = R p_sensor + t, with R = Rz(yaw) Ry(pitch) Rx(roll) (rotations about the cloud's fixed
/// x, y, z axes, applied in that order) and t = (x_m, y_m, z_m). Identity (the default) means the
/// cloud is in the sensor frame. A ROS `base_link` cloud of a sensor on a 1.73 m roof rack has
/// z_m = 1.73. Elevation angles, the polar area grid and the beam-spacing estimate are taken about
/// the sensor, so a cloud in a vehicle or map frame segments as it would in the sensor's own.
struct SensorPose {
  float x_m = 0.f;        ///< sensor origin in the cloud's frame (m)
  float y_m = 0.f;        ///< sensor origin in the cloud's frame (m)
  float z_m = 0.f;        ///< sensor origin in the cloud's frame (m)
  float roll_deg = 0.f;   ///< rotation about the cloud frame's x axis (degrees)
  float pitch_deg = 0.f;  ///< rotation about the cloud frame's y axis (degrees)
  float yaw_deg = 0.f;    ///< rotation about the cloud frame's z axis (degrees)

  /// True when the pose is exactly the identity (the cloud is in the sensor frame).
  bool is_identity() const;
  /// R of p_cloud = R p_sensor + t.
  Eigen::Matrix3f rotation() const;
  /// t of p_cloud = R p_sensor + t (m).
  Eigen::Vector3f translation() const { return {x_m, y_m, z_m}; }
  /// The pose of a rotation matrix (orthonormal, det +1) and a translation (m), as roll, pitch and
  /// yaw; e.g. a PCL cloud's sensor_origin_ and sensor_orientation_.
  static SensorPose from(const Eigen::Matrix3f& rotation, const Eigen::Vector3f& translation);
};

/// How the mount (the ground's height under the sensor and its tilt) is found.
enum class MountEstimation : std::uint8_t {
  /// Estimated from every scan: the estimate overrides sensor_height_m and the pose's tilt where
  /// the
  /// scan contradicts them (by more than mount_height_tolerance_m or mount_level_tilt_deg).
  kEstimate = 0,
  /// sensor_height_m and sensor_pose are taken as true. The estimate still runs, for the diagnosis
  /// and its warnings only.
  kFixed,
};

/// "estimate" or "fixed".
const char* to_string(MountEstimation mode);
/// Parses "estimate" or "fixed". @throws std::invalid_argument for anything else.
MountEstimation parse_mount_estimation(const std::string& text);

/// Every parameter of PlaneFitGroundFilter. Lengths in metres, angles in degrees, in the sensor
/// frame (z up). The defaults suit a roof-mounted 64-beam sensor (KITTI); set sensor_height_m per
/// sensor.
struct PlaneFitParams {
  /// height of the sensor (its origin) above the ground under it (m): the prior for the first
  /// ring's ground. Any finite value: 0 or negative for a cloud whose origin is not the sensor (a
  /// base_link or map frame) when sensor_pose is not given
  float sensor_height_m = 1.73f;
  /// the sensor's pose in the cloud's frame (default identity)
  SensorPose sensor_pose;
  /// estimate the ground's height and tilt per scan (default) or take sensor_height_m and
  /// sensor_pose as fixed
  MountEstimation mount_estimation = MountEstimation::kEstimate;
  /// an estimated ground height further than this from sensor_height_m contradicts it (m)
  float mount_height_tolerance_m = 0.3f;
  /// an estimated tilt of the ground beyond this from the sensor's z axis is levelled (degrees):
  /// the points are rotated about the sensor so that the ground is level
  float mount_level_tilt_deg = 3.f;
  /// area division (step 1)
  AreaLayout layout;

  // --- the paper's ablation switches ---
  /// false: one area over the whole range (one plane per scan)
  bool enable_area_division = true;
  /// false: every point of an area is a fitting point
  bool enable_fitting_point_screening = true;
  /// false: accept any plane, walls included (Fig. 15)
  bool enable_normal_screening = true;

  // --- step 2: fitting-point screening ---
  /// points averaged for an area's lowest-point height
  std::uint32_t lowest_point_count = 10;
  /// fitting points start at most this far above that height
  float seed_height_margin_m = 0.3f;
  /// and at most this far from the nearer area's plane (the ground already found), so a car roof
  /// cannot seed a plane
  float prediction_margin_m = 0.6f;
  /// points deeper than this below the predicted ground are reflections: never fitting points
  /// (but see enable_lower_ground)
  float reflection_depth_m = 1.0f;
  /// an area with too few fitting points near the predicted ground fits its own plane to the points
  /// deeper than reflection_depth_m below it, and keeps it where it is level, holds at least half
  /// of them, spreads them less than a quarter of distance_threshold_m about it and passes under
  /// the sensor no higher than the ground already found: ground that dropped out of sight (a
  /// ditch's floor behind its hidden slope, a road beyond a crest), which reflections are not.
  /// false: those points stay reflections and the area borrows its neighbour's plane
  bool enable_lower_ground = true;
  /// fewer screened points than this: no plane of the area's own (see min_height_fit_points)
  std::uint32_t min_fit_points = 8;
  /// fewer screened points than min_fit_points but at least this many within distance_threshold_m
  /// of the lowest of them: the area keeps its neighbour's normal and takes its height from those
  /// points (their mean), unless that moves the plane more than max_height_step_m up or down; else
  /// it borrows the neighbour's plane. A borrowed plane carries its tilt on outwards, metres off
  /// the ground after a few areas; a sparse scan's far areas hold a few ground returns each, which
  /// can hold it to the ground. = min_fit_points: off (areas with fewer borrow)
  std::uint32_t min_height_fit_points = 2;

  // --- step 3: plane fitting ---
  /// fitting points spread less than this (m, 1 sigma) across their main direction lie on one scan
  /// line, which fixes no tilt across it: the plane keeps the prior's normal
  float min_fit_spread_m = 0.3f;
  /// refits to the points within the distance threshold (Fig. 11)
  std::uint32_t fit_iterations = 4;

  // --- step 4: normal and height screening ---
  /// largest angle between a ground normal and the reference normal
  float max_normal_angle_deg = 20.f;
  /// reference normal from the nearest ring's ground (tilted mounts) rather than the sensor's z
  /// axis
  bool estimate_reference_normal = true;
  /// largest jump of a plane from its neighbour's prediction, at the area's centroid (a curb is
  /// ~0.15 m)
  float max_height_step_m = 0.35f;

  // --- step 5: classification ---
  /// a point is ground within this height above its area's plane
  float distance_threshold_m = 0.16f;
  /// points further below the plane than this are not ground (reflections / multipath); above it,
  /// below-plane points are
  float max_depth_below_m = 0.2f;
  /// a ground candidate is not ground when the lowest non-ground return of its column (a thin polar
  /// cell) is less than column_gap_m above it: the foot of a wall, a tyre, a pole lies near the
  /// ground plane too. On a sparse scan (a beam's returns two columns apart or more: a 0.1 s Livox
  /// Mid-360 frame, a thinned scan) the column widens in azimuth, and the areas' fits (with
  /// enable_fitting_point_screening) also leave out the feet it finds: points at their column's
  /// lowest level with a return at least column_gap_m over them
  bool enable_column_check = true;
  /// column width in azimuth (degrees)
  float column_azimuth_deg = 0.5f;
  /// column depth in range (m)
  float column_radial_m = 0.2f;
  /// a surface rising from the candidate leaves a smaller gap to the next return above the
  /// threshold than an overhang (m)
  float column_gap_m = 0.2f;
  /// beyond column_gap_m / (this x beam spacing) metres of range, the gap allowed is this many beam
  /// spacings (at the range)
  float column_gap_beams = 2.f;
  /// vertical spacing of the sensor's beams (degrees); 0 = estimate it from each scan's elevation
  /// histogram
  float beam_spacing_deg = 0.f;
  /// returns higher than this above the plane do not count (m): canopies and signs overhang ground
  /// that is still ground
  float column_cap_m = 1.5f;
  /// On a sparse scan (as for the fits' feet above), a candidate at its column's lowest level with
  /// a return at least column_gap_m and less than this far over it (m) is a foot too, not ground:
  /// where a wall or a car leaves a return every metre or two, the next one over its foot lies
  /// beyond any gap the column check can allow. 0 = off (the default: on a scan thinned to a
  /// tenth, which keeps its beams, it trades ground for feet); the Mid-360 preset: 10
  float sparse_foot_reach_m = 0.f;
  /// On a sparse scan, find feet by horizontal distance instead of by columns (m; 0 = off, the
  /// default; the Mid-360 preset: 0.05): a ground candidate is a foot when a return above the
  /// threshold (and within sparse_foot_reach_m over it, or under column_cap_m without one) lies
  /// within this of it horizontally, or of the line through the two such returns nearest to it
  /// within 0.8 m, the surface they sample. The fits then leave out points with a return
  /// column_gap_m or more over them within 0.5 m, and slope following the points with one within
  /// 1 m. A polar column as wide as a sparse scan's returns lie apart (a degree or two) holds the
  /// ground before a wall or a car together with its foot; their horizontal distance tells them
  /// apart (docs/SENSORS.md, "Feet by distance")
  float sparse_surface_m = 0.f;
  /// follow ground that rises or falls steadily away from its area's plane (banks, ditches) along
  /// the column grid's azimuth bins
  bool enable_slope_following = true;
  /// steepest slope followed (degrees)
  float max_slope_deg = 30.f;
  /// classify points nearer than min_range / beyond max_range with their sector's first / last ring
  /// plane (false: non-ground)
  bool classify_out_of_range = true;

  // --- execution ---
  /// OpenMP threads for the area and point loops (0 = all cores); output is identical for any value
  int num_threads = 1;

  /// The parameters of a sensor preset ("vlp16", "os128", "mid360", ...; sensor_presets.h lists
  /// them with their sources). @throws std::invalid_argument for an unknown name, listing the
  /// known ones
  static PlaneFitParams for_sensor(const std::string& preset_name);

  /// Throws std::invalid_argument naming the first field that cannot be used.
  void validate() const;
  /// The layout actually used: `layout`, or one zone of one area when area division is off.
  AreaLayout effective_layout() const;
};

}  // namespace plane_ground
