# plane_ground sensor preset 'os128': Ouster OS1-128 128 beams -22.5.. 22.5 deg x 360.0 deg, 120 m, car roof, 1.8 m (any height: the mount is estimated per scan)
# Figures: Ouster OS1 rev 6 datasheet: 128 channels, 45 deg uniform (+22.5 to -22.5), 512-2048 columns, 120 m
# Use: plane_ground_segment --sensor-preset os128, or --config this file; written by
# scripts/write_presets.sh from include/plane_ground/sensor_presets.h (do not edit by hand).
# PlaneFitParams (method planefit): lengths in metres, angles in degrees, sensor frame (z up)
# Every field is optional in a --config file; absent ones keep their defaults.
sensor_height_m: 1.8  # m: height of the sensor's origin above the ground under it (the first ring's prior); any finite value, 0 or negative for a base_link or map frame
sensor_pose:  # the sensor's pose in the cloud's frame, p_cloud = R p_sensor + t (identity: the cloud is in the sensor frame)
  x_m: 0.0  # m: the sensor's origin in the cloud's frame
  y_m: 0.0  # m: the sensor's origin in the cloud's frame
  z_m: 0.0  # m: e.g. 1.73 for a base_link cloud of a sensor 1.73 m up
  roll_deg: 0.0  # deg: rotation about the cloud frame's x axis
  pitch_deg: 0.0  # deg: rotation about the cloud frame's y axis
  yaw_deg: 0.0  # deg: rotation about the cloud frame's z axis; R = Rz(yaw) Ry(pitch) Rx(roll)
mount_estimation: estimate  # estimate (the scan's ground height and tilt win where they contradict sensor_height_m and the pose) or fixed (those are taken as true; the estimate only warns)
mount_height_tolerance_m: 0.3  # m: an estimated ground height further than this from sensor_height_m contradicts it
mount_level_tilt_deg: 3.0  # deg: an estimated ground tilt beyond this is levelled (points rotated about the sensor)
layout:  # area division (step 1)
  min_range_m: 2.7  # m: inner edge of the first zone; nearer points are the ego vehicle or use the first ring's plane
  zones:  # from the sensor outwards: outer_radius_m (m), rings (count), sectors (count per ring)
    - {outer_radius_m: 12.3625, rings: 2, sectors: 16}
    - {outer_radius_m: 22.025, rings: 4, sectors: 32}
    - {outer_radius_m: 41.35, rings: 4, sectors: 54}
    - {outer_radius_m: 80.0, rings: 4, sectors: 32}
    - {outer_radius_m: 120.0, rings: 4, sectors: 16}
enable_area_division: true  # bool: false = one area over the whole range (ablation)
enable_fitting_point_screening: true  # bool: false = every point of an area is a fitting point (ablation)
enable_normal_screening: true  # bool: false = accept any plane, walls included (ablation)
lowest_point_count: 10  # points: averaged for an area's lowest-point height (step 2)
seed_height_margin_m: 0.3  # m: fitting points start at most this far above that height
prediction_margin_m: 0.6  # m: and at most this far from the nearer area's plane
reflection_depth_m: 1.0  # m: points deeper than this below the predicted ground are reflections
enable_lower_ground: true  # bool: an area with no fitting points near the prediction may fit a level plane to the points deeper than reflection_depth_m (a ditch's floor) where most lie on it
min_fit_points: 8  # points: fewer screened points fit no plane of the area's own (>= 3)
min_height_fit_points: 2  # points: with fewer than min_fit_points, this many near the lowest still set the area's height under the neighbour's normal (1 to min_fit_points = off)
min_fit_spread_m: 0.3  # m: fitting points spread less than this across their line keep the prior's normal
fit_iterations: 4  # count: refits to the points within the distance threshold (step 3, 1-100)
max_normal_angle_deg: 20.0  # deg: largest angle between a ground normal and the reference normal (step 4)
estimate_reference_normal: true  # bool: reference normal from the nearest ring's ground (tilted mounts) not the z axis
max_height_step_m: 0.35  # m: largest jump of a plane from its neighbour's prediction (a curb is ~0.15 m)
distance_threshold_m: 0.16  # m: a point is ground within this height above its area's plane (step 5)
max_depth_below_m: 0.2  # m: points further below the plane are not ground (reflections)
enable_column_check: true  # bool: a candidate is not ground when a non-ground return of its thin polar column is close above
column_azimuth_deg: 0.5  # deg: column width in azimuth
column_radial_m: 0.2  # m: column depth in range
column_gap_m: 0.2  # m: a surface rising from the candidate leaves a smaller gap to the next return above
column_gap_beams: 2.0  # beams: far away, the allowed gap is this many beam spacings at the range
beam_spacing_deg: 0.0  # deg: vertical spacing of the sensor's beams (0 = estimate it from each scan)
column_cap_m: 1.5  # m: returns higher than this above the plane do not count (canopies, signs)
sparse_foot_reach_m: 0.0  # m: on a sparse scan, a candidate at its column's lowest level with a return from column_gap_m to this far over it is a foot, not ground (0 = off)
sparse_surface_m: 0.0  # m: on a sparse scan, a candidate within this horizontally of a surface over it is a foot, not ground: feet by distance instead of by columns (0 = off)
enable_slope_following: true  # bool: follow ground rising or falling steadily from its area's plane (banks, ditches)
max_slope_deg: 30.0  # deg: steepest slope followed (0-80)
classify_out_of_range: true  # bool: classify points outside [min_range, max_range] with the first / last ring's plane
num_threads: 1  # threads: OpenMP threads (0 = all cores); same output for any
