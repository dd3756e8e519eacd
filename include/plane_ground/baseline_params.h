/// @file baseline_params.h
/// @brief Parameters of the baselines of the paper's comparison set (docs/ARCHITECTURE.md Table 1):
/// RANSAC (one plane per scan), GPF (Zermas et al. 2017) and R-GPF (GPF per region, as in ERASOR,
/// Lim et al. 2021).
#pragma once

#include <cstdint>

#include <plane_ground/area_grid.h>

namespace plane_ground {

/// segment_ground_ransac() and RansacGroundFilter: one ground plane for the whole scan, found by
/// RANSAC as PCL's SACMODEL_PERPENDICULAR_PLANE does it (normal within max_angle_deg of the
/// sensor's z axis). Lengths in
/// metres, angles in degrees, sensor frame (z up).
///
/// Candidate pre-selection (why: a single RANSAC plane over the whole scan is as likely to land on
/// a building face or a row of car roofs as on the road): only points with z in [-kReflectionFactor
/// x sensor_height_m, -sensor_height_m + kCandidateBandM] are sampled. A plane whose height under
/// the sensor is more than kMaxHeightErrorM from -sensor_height_m is rejected (then nothing is
/// ground).
struct RansacParams {
  float sensor_height_m = 1.73f;  ///< (m) used to reject planes far from the expected ground and to
                                  ///< pre-select candidates
  float distance_threshold_m = 0.2f;  ///< (m) inlier distance = ground classification distance
  float max_angle_deg = 10.f;  ///< (deg) largest angle between a plane's normal and the up axis
  int max_iterations = 1000;   ///< RANSAC iterations
  int num_threads = 1;  ///< OpenMP threads for the inlier counts and the classification (0 = all
                        ///< cores); the same plane and labels for any count

  /// (m) candidates lie at most this far above the expected ground z = -sensor_height_m: the road
  /// and gentle slopes, not walls, car bodies or canopies.
  static constexpr float kCandidateBandM = 1.0f;
  /// Candidates lie above -kReflectionFactor x sensor_height_m: deeper returns are reflections
  /// (multipath off wet road or glass), as in Zermas et al.'s GPF.
  static constexpr float kReflectionFactor = 1.5f;
  /// (m) largest accepted difference between the plane's height under the sensor and
  /// -sensor_height_m.
  static constexpr float kMaxHeightErrorM = 1.0f;

  /// Throws std::invalid_argument naming the field ("RansacParams.distance_threshold_m ...").
  void validate() const;
};

/// GpfGroundFilter: Ground Plane Fitting (Zermas et al., "Fast segmentation of 3D point clouds: a
/// paradigm on LiDAR data for autonomous vehicle applications", ICRA 2017, Algorithm 1), and with
/// `regionwise = true` R-GPF, GPF per area of a polar grid (ERASOR, Lim et al. 2021). Lengths in
/// metres, sensor frame (z up).
///
/// Per region (a segment along x for GPF, an area of `layout` for R-GPF): points below
/// -kReflectionFactor x sensor_height_m are reflections and ignored; the lowest-point
/// representative (LPR) is the mean z of the lowest `lowest_point_count` points; seeds are the
/// points below LPR + seed_height_margin_m; a plane is fitted to the seeds, then `iterations - 1`
/// times refitted to the points within distance_threshold_m of it. Ground = within
/// distance_threshold_m of the last plane. A region with fewer than kMinRegionPoints usable points
/// gets no plane: its points are non-ground.
struct GpfParams {
  float sensor_height_m = 1.73f;  ///< (m) sensor height above the ground: reflection rejection
  std::uint32_t lowest_point_count =
      20;                             ///< points averaged for the lowest-point representative (LPR)
  float seed_height_margin_m = 0.4f;  ///< (m) seeds: points below LPR + this
  float distance_threshold_m = 0.3f;  ///< (m) ground: points within this of the plane
  std::uint32_t iterations = 3;       ///< plane fits per region (seeds, then refits), >= 1
  std::uint32_t segments_along_x = 1;  ///< GPF's optional segments along x, equal widths over the
                                       ///< scan's x extent (the original paper used 3)
  bool regionwise = false;  ///< true: R-GPF, GPF per area of `layout` (segments_along_x unused)
  AreaLayout layout;        ///< areas for R-GPF (default: the project's concentric zones)
  int num_threads = 1;  ///< OpenMP threads over regions (0 = all cores); output identical for any

  /// Points below -kReflectionFactor x sensor_height_m are reflections (Zermas et al.).
  static constexpr float kReflectionFactor = 1.5f;
  /// A plane needs three points; a region with fewer usable points is non-ground.
  static constexpr std::uint32_t kMinRegionPoints = 3;

  /// Throws std::invalid_argument naming the field ("GpfParams.iterations ...").
  void validate() const;
};

}  // namespace plane_ground
