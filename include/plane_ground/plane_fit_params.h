/// @file plane_fit_params.h
/// @brief Parameters of the plane-fitting ground segmentation (PAPER.md, DESIGN.md "The method").
#pragma once

#include <cstdint>
#include <string>

#include <plane_ground/area_grid.h>

namespace plane_ground {

/// Every parameter of PlaneFitGroundFilter. Lengths in metres, angles in degrees, in the sensor
/// frame (z up). The defaults suit a roof-mounted 64-beam sensor (KITTI); set sensor_height_m per
/// sensor.
struct PlaneFitParams {
  float sensor_height_m = 1.73f;  ///< height of the sensor above the ground under it (m): the prior
                                  ///< for the first ring's ground and for reflection rejection
  AreaLayout layout;              ///< area division (step 1)

  // --- the paper's ablation switches -------------------------------------------------------------
  bool enable_area_division = true;  ///< false: one area over the whole range (one plane per scan)
  bool enable_fitting_point_screening = true;  ///< false: every point of an area is a fitting point
  bool enable_normal_screening = true;  ///< false: accept any plane, walls included (Fig. 15)

  // --- step 2: fitting-point screening
  // ------------------------------------------------------------
  std::uint32_t lowest_point_count = 10;  ///< points averaged for an area's lowest-point height
  float seed_height_margin_m = 0.3f;  ///< fitting points start at most this far above that height
  float prediction_margin_m = 0.6f;   ///< and at most this far from the nearer area's plane (the
                                      ///< ground already found), so a car roof cannot seed a plane
  float reflection_depth_m = 1.0f;    ///< points deeper than this below the predicted ground are
                                      ///< reflections: never fitting points
  std::uint32_t min_fit_points =
      8;  ///< fewer screened points than this: borrow the neighbour's plane

  // --- step 3: plane fitting
  // -------------------------------------------------------------------------
  float min_fit_spread_m = 0.3f;  ///< fitting points spread less than this (m, 1 sigma) across
                                  ///< their main direction lie on one scan line, which fixes no
                                  ///< tilt across it: the plane keeps the prior's normal
  std::uint32_t fit_iterations =
      4;  ///< refits to the points within the distance threshold (Fig. 11)

  // --- step 4: normal and height screening
  // ---------------------------------------------------------
  float max_normal_angle_deg =
      20.f;  ///< largest angle between a ground normal and the reference normal
  bool estimate_reference_normal = true;  ///< reference normal from the nearest ring's ground
                                          ///< (tilted mounts) rather than the sensor's z axis
  float max_height_step_m = 0.5f;  ///< largest jump of a plane from its neighbour's prediction, at
                                   ///< the area's centroid (a curb is ~0.15 m)

  // --- step 5: classification
  // ----------------------------------------------------------------------
  float distance_threshold_m =
      0.16f;                        ///< a point is ground within this height above its area's plane
  float max_depth_below_m = 0.2f;   ///< points further below the plane than this are not ground
                                    ///< (reflections / multipath); above it, below-plane points are
  bool enable_column_check = true;  ///< a ground candidate is not ground when the lowest
                                    ///< non-ground return of its column (a thin polar cell) is
                                    ///< less than column_gap_m above it: the foot of a wall, a
                                    ///< tyre, a pole lies near the ground plane too
  float column_azimuth_deg = 0.5f;  ///< column width in azimuth (degrees)
  float column_radial_m = 0.2f;     ///< column depth in range (m)
  float column_gap_m = 0.12f;       ///< a surface rising from the candidate leaves a smaller gap to
                                    ///< the next return above the threshold than an overhang (m)
  float column_gap_beams = 2.f;  ///< beyond column_gap_m / (this x beam spacing) metres of range,
                                 ///< the gap allowed is this many beam spacings (at the range)
  float beam_spacing_deg = 0.f;  ///< vertical spacing of the sensor's beams (degrees);
                                 ///< 0 = estimate it from each scan's elevation histogram
  float column_cap_m = 1.5f;     ///< returns higher than this above the plane do not count (m):
                                 ///< canopies and signs overhang ground that is still ground
  bool classify_out_of_range =
      true;  ///< classify points nearer than min_range / beyond max_range with
             ///< their sector's first / last ring plane (false: non-ground)

  // --- execution
  // -----------------------------------------------------------------------------------
  int num_threads = 1;  ///< OpenMP threads for the area and point loops (0 = all cores); output is
                        ///< identical for any value

  /// Throws std::invalid_argument naming the first field that cannot be used.
  void validate() const;
  /// The layout actually used: `layout`, or one zone of one area when area division is off.
  AreaLayout effective_layout() const;
};

}  // namespace plane_ground
