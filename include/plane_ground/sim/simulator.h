#pragma once
/// @file
/// A LiDAR simulator with exact per-point ground truth, for tests, the demo and benchmarks.
///
/// A `Scene` is built from labelled parts in the world frame (z up, x forward, the terrain under
/// the sensor at (0, 0)); `simulate()` casts the rays of a `SensorModel` from a sensor placed by a
/// `Mount` and returns the returns in the SENSOR frame with SemanticKITTI class ids as labels, so
/// the project's evaluation rule applies unchanged. A sensor is either spinning (one ray per beam
/// and azimuth step: Velodyne, Ouster, Hesai, RoboSense) or a time-driven non-repetitive pattern
/// (Livox: one ray per firing, its direction a function of the firing time).
///
/// Determinism: every random draw (range noise, dropout, reflections, canopy transmission) comes
/// from a counter-based hash of (seed, ray index), never from time or from a standard-library
/// distribution (whose output differs between standard libraries): the same scene, sensor, mount
/// and seed give byte-identical output, and the rays are independent (parallel-safe by
/// construction). For a pattern the ray index is the firing's index in the endless pattern, so
/// consecutive frames draw independent noise.
///
/// Thread safety: `Scene`, `SensorModel` and `Scenario` are plain values; `simulate()` only reads
/// them, so any number of threads may simulate the same scene at once.
///
/// Size: a spinning sensor casts `beam_elevations_deg.size() * azimuth_steps` rays, a pattern
/// `round(points_per_second * frame_time_s)`; the fields are public, so a 2M-point scan is
/// `auto s = sensor_model("os128"); s.azimuth_steps = 16384;` (128 x 16384 rays), and a Livox scan
/// accumulated over a second is `auto s = sensor_model("avia"); s.frame_time_s = 1.f;`. Cost is
/// linear in the ray count: ~0.5-1 us per ray at -O2 on one core (~2 us on the hills scenario,
/// whose height field is costlier to march); urban_flat (128k rays) takes ~0.1 s.
///
/// PCL-free: std and nothing else, so the simulator links into any test or tool.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plane_ground::sim {

/// SemanticKITTI class ids, used as labels so the project's evaluation rule applies unchanged
/// (ground = road, parking, sidewalk, other-ground, terrain; outlier and vegetation left out).
namespace label {
constexpr std::uint32_t kUnlabeled = 0;  ///< no return (organized scans only)
constexpr std::uint32_t kOutlier = 1;    ///< below-ground reflections
constexpr std::uint32_t kCar = 10;
constexpr std::uint32_t kTruck = 18;
constexpr std::uint32_t kPerson = 30;
constexpr std::uint32_t kRoad = 40;
constexpr std::uint32_t kParking = 44;
constexpr std::uint32_t kSidewalk = 48;
constexpr std::uint32_t kOtherGround = 49;
constexpr std::uint32_t kBuilding = 50;
constexpr std::uint32_t kFence = 51;
constexpr std::uint32_t kVegetation = 70;
constexpr std::uint32_t kTrunk = 71;
constexpr std::uint32_t kTerrain = 72;
constexpr std::uint32_t kPole = 80;
}  // namespace label

/// True for the SemanticKITTI ground classes of the Patchwork++ rule (40, 44, 48, 49, 60, 72).
bool is_ground_label(std::uint32_t label);

/// How a SensorModel samples its field of view.
enum class ScanPattern : std::uint8_t {
  /// Beams at fixed elevations (beam_elevations_deg) fired at azimuth_steps evenly spaced azimuths
  /// over horizontal_fov_deg: one ray per (beam, azimuth step), the same grid every revolution.
  kSpinning = 0,
  /// Livox's two counter-rotating Risley prisms (Avia, Horizon, Mid-40): at time t the ray's offset
  /// from the field's centre is o(t) = (cos(w1 t) + cos(w2 t), sin(w1 t) - sin(w2 t)) / 2, scaled
  /// by the half-fields: azimuth = o_x * horizontal_fov_deg / 2 about +x, elevation = centre +
  /// o_y * (elevation_max_deg - elevation_min_deg) / 2. That is a rose curve: |o| = |cos((w1 + w2)
  /// t / 2)| while the petal turns at (w1 - w2) / 2, so the rays fill an ellipse inscribed in the
  /// field, densest at its centre. w1 / w2 is the golden ratio (the most irrational number): the
  /// pattern never repeats and its coverage grows with the integration time. w1 + w2 = 2 pi 500
  /// rad/s: 50 petals of 42 deg per 0.1 s frame, which already spans the whole field.
  kRosette,
  /// Livox Mid-360's pattern, approximated: the azimuth sweeps clockwise (as seen from above) at a
  /// steady 100 revolutions per second over horizontal_fov_deg (10 per 0.1 s frame) while the
  /// elevation runs a triangle wave over [elevation_min_deg, elevation_max_deg] at 16.618 times
  /// that rate (16 + the golden ratio's fraction: the zig-zag of each revolution falls between
  /// those of the previous ones, never on them). Elevation is uniform over the field, so the
  /// lowest ray is exactly elevation_min_deg: no ground is seen nearer than height / tan(-min).
  kMid360,
};

/// A LiDAR: a spinning beam x azimuth grid, or a time-driven non-repetitive pattern (`pattern`).
/// The fields are public and may be edited (e.g. `azimuth_steps` for denser scans, `frame_time_s`
/// for a longer Livox integration); `simulate()` calls `validate()`. Fields marked "spinning" are
/// ignored by patterns and those marked "patterns" by spinning sensors.
struct SensorModel {
  std::string name;                              ///< short name, e.g. "hdl64"
  ScanPattern pattern = ScanPattern::kSpinning;  ///< how the rays are laid out (see ScanPattern)

  // ---- spinning ----
  /// Spinning: elevation of each beam, degrees, positive up, in row order (row 0 of an organized
  /// scan = first entry; the built-in models list beams from the top down).
  std::vector<float> beam_elevations_deg;
  /// Spinning: firings per scan (= columns of an organized scan), evenly spaced over
  /// horizontal_fov_deg. Column j looks at azimuth F / 2 - F * j / azimuth_steps degrees in the
  /// sensor frame, F = horizontal_fov_deg: the sweep runs clockwise seen from above as Velodyne and
  /// Ouster sensors spin, and column azimuth_steps / 2 looks forward (+x). With the full circle
  /// (F = 360, the default) column 0 looks back (-x); with a partial field column 0 is its left
  /// edge (+F / 2) and the right edge -F / 2 is not reached (the field is half-open, as the circle
  /// is).
  int azimuth_steps = 0;

  // ---- field of view ----
  /// Degrees, in (0, 360], centred on +x (forward). Spinning: the azimuth range the columns cover
  /// (360 = a full revolution; e.g. 180 keeps the forward half, as an azimuth window does).
  /// kRosette: the full horizontal field, at most 180 (it looks forward). kMid360: the range the
  /// azimuth sweeps.
  float horizontal_fov_deg = 360.f;
  /// Patterns: lowest elevation of the field, degrees, >= -90 (spinning: the beams set it).
  float elevation_min_deg = 0.f;
  /// Patterns: highest elevation of the field, degrees, <= 90 and > elevation_min_deg.
  float elevation_max_deg = 0.f;

  // ---- patterns: timing ----
  /// Patterns: firings (rays) per second, > 0; one return per firing at most (single return).
  float points_per_second = 0.f;
  /// Patterns: seconds of pattern integrated into one scan, > 0. 0.1 s is one Livox frame (10 Hz);
  /// Livox users often accumulate 1.0 s, which fills the field far more densely. The scan has
  /// round(points_per_second * frame_time_s) rays, >= 1.
  float frame_time_s = 0.1f;
  /// Patterns: seconds, >= 0 and finite: where in the endless pattern this scan starts, so that
  /// consecutive frames (0, 0.1, 0.2, ...) continue the pattern instead of repeating it. It is
  /// rounded to the nearest firing: the scan's ray k is firing n = round(frame_start_s *
  /// points_per_second) + k, fired at t = n / points_per_second, and its random draws are keyed on
  /// n. So frames are independent draws, and a 0.2 s scan is byte for byte the 0.1 s scans
  /// starting at 0 and 0.1 end to end. A double: a float would lose whole firings after a minute.
  double frame_start_s = 0.0;

  // ---- ranging (both kinds) ----
  float min_range_m = 0.5f;      ///< metres; nearer hits give no return (the ray is still blocked)
  float max_range_m = 120.f;     ///< metres; rays that hit nothing nearer give no return
  float range_noise_m = 0.015f;  ///< metres, 1 sigma Gaussian noise along the ray
  float dropout_probability = 0.02f;  ///< [0, 1): chance that a ray with a hit gives no return
  /// Spinning only: true: the scan is width = azimuth_steps x height = beams, NaN (label 0) where
  /// there is no return; false: only returns, width = count, height = 1. A pattern has no grid, so
  /// its scans are never organized.
  bool organized = false;

  /// Throws std::invalid_argument naming the offending field. Both kinds: ranges not 0 <= min <
  /// max, negative noise, dropout outside [0, 1), horizontal_fov_deg outside (0, 360]. Spinning: no
  /// beams, a non-finite elevation or one outside [-90, 90], azimuth_steps < 1. Patterns:
  /// organized, points_per_second or frame_time_s not > 0 (or fewer than one ray, or more than
  /// 2^31), frame_start_s negative or not finite, elevations not -90 <= min < max <= 90, and for
  /// kRosette horizontal_fov_deg > 180.
  void validate() const;

  /// The number of rays one simulate() casts: beams x azimuth_steps, or the pattern's
  /// round(points_per_second * frame_time_s) firings (0 if validate() would reject that count).
  std::size_t ray_count() const;
};

/// Built-in sensor models (approximate datasheet figures; spinning unless marked):
/// - "hdl64": Velodyne HDL-64E S2 as in KITTI; 64 beams, upper block +2.0..-8.33 deg, lower block
///   -8.83..-24.8 deg; 2000 azimuth steps (~0.18 deg, ~120k returns in a street); 0.9-120 m.
/// - "hdl32": Velodyne HDL-32E as in nuScenes; 32 beams +10.67..-30.67 deg at 1.33 deg; 1080 steps;
///   0.5-100 m.
/// - "vlp16": Velodyne VLP-16; 16 beams +15..-15 deg at 2 deg; 1800 steps (0.2 deg); 0.5-100 m.
/// - "os128": Ouster OS1-128 (rev 6); 128 beams uniform +22.5..-22.5 deg; 2048 columns; 0.3-120 m;
///   organized (128 x 2048, NaN where there is no return). The project's real Ouster scans are
///   128 x 1875: set azimuth_steps = 1875 to match them.
/// - "vlp32c": Velodyne VLP-32C (Ultra Puck); 32 beams +15..-25 deg from Velodyne's published
///   elevation table, 0.33 deg apart from -4 to +1.67 deg, coarser outwards; 1800 steps
///   (0.2 deg at 10 Hz); 1-120 m (the datasheet's 200 m cut to 120 m like the others).
/// - "os64": Ouster OS1-64 (rev 6); 64 beams uniform +22.5..-22.5 deg (0.71 deg); 1024 columns;
///   0.3-120 m; organized (64 x 1024).
/// - "os0_128": Ouster OS0-128 (rev 6), the short-range wide-field model; 128 beams uniform
///   +45..-45 deg (0.71 deg); 2048 columns; 0.3-50 m; organized (128 x 2048).
/// - "pandar64": Hesai Pandar64; 64 channels +15..-25 deg: 49 beams 0.167 deg apart from +2 to
///   -6 deg, 1 deg steps from -7 to -14 deg, and +3, +5, +8, +11, +15 above and -19, -25 below
///   (rounded from Hesai's table, whose outer steps are as uneven, so that exactly 64 span the
///   field); 1800 steps (0.2 deg at 10 Hz); 0.3-120 m (datasheet 200 m).
/// - "xt32": Hesai PandarXT-32; 32 channels uniform +15..-16 deg (1 deg); 2000 steps (0.18 deg at
///   10 Hz); 0.05-120 m; 1 cm noise.
/// - "helios32": RoboSense RS-Helios-5515; 32 beams +15..-55 deg, non-uniform (an approximation:
///   RoboSense's exact table is not reproduced): 2 deg steps from +15 to +7, 1.5 then ~1.33 deg
///   down to -8 deg, 2 deg to -20 deg, 3.5 deg to -55 deg; 1800 steps (0.2 deg at 10 Hz);
///   0.2-110 m (the range at 10% reflectivity).
/// - "avia": Livox Avia, kRosette (non-repetitive) over a forward 70.4 deg (horizontal) x 77.2 deg
///   (vertical, +-38.6) field; 240,000 points/s (single return; 24,000 rays per 0.1 s frame);
///   1-190 m; 2 cm noise. The prism speeds are chosen for the pattern's look, not Livox's.
/// - "mid360": Livox Mid-360, kMid360 (non-repetitive) over 360 x 59 deg (-7..+52 deg); 200,000
///   points/s (20,000 rays per 0.1 s frame); 0.1-70 m; 2 cm noise. Mounted at 1.7 m it sees no
///   ground nearer than 1.7 / tan(7 deg) = 13.8 m.
/// Throws std::invalid_argument naming an unknown name and listing the known ones.
SensorModel sensor_model(const std::string& name);

/// Names accepted by sensor_model(), in a stable order: hdl64, hdl32, vlp16, os128, vlp32c, os64,
/// os0_128, pandar64, xt32, helios32, avia, mid360.
std::vector<std::string> sensor_names();

/// Where the sensor sits: its origin is height_m above the terrain at world (x_m, y_m). The sensor
/// frame is the world frame rotated by roll about x, then pitch about y, then yaw about z (R =
/// Rz(yaw) * Ry(pitch) * Rx(roll), right-handed: a positive pitch tips the sensor's +x axis down, a
/// positive roll tips its +y axis up, a positive yaw turns its +x axis towards +y).
struct Mount {
  float height_m = 1.73f;  ///< metres above the terrain at (x_m, y_m) (KITTI's 1.73 m by default)
  float roll_deg = 0.f;    ///< degrees about the world x axis
  float pitch_deg = 0.f;   ///< degrees about the world y axis
  float yaw_deg = 0.f;     ///< degrees about the world z axis (a sensor facing sideways)
  float x_m = 0.f;         ///< metres: where on the vehicle the sensor sits, world frame
  float y_m = 0.f;         ///< metres, world frame
};

/// One simulated scan, in the sensor frame.
struct Scan {
  std::vector<float> xyz;             ///< 3 floats per point, metres, sensor frame (x fwd, z up)
  std::vector<std::uint32_t> labels;  ///< one SemanticKITTI class id per point
  /// Organized: width = azimuth steps, height = beams, row-major (row = beam, in SensorModel
  /// order), NaN xyz and label 0 where there is no return. Otherwise width = number of points,
  /// height = 1, in firing order (spinning: beam by beam, each beam's columns in order; patterns:
  /// by firing time).
  std::uint32_t width = 0;
  std::uint32_t height = 1;                           ///< rows; 1 when not organized
  std::size_t size() const { return labels.size(); }  ///< number of points (width * height)
};

namespace detail {
/// One additive piece of the terrain height field (see Scene).
struct TerrainPiece {
  enum class Kind { kSlope, kHills, kRamp, kPothole, kCurb };
  Kind kind = Kind::kSlope;
  double a = 0, b = 0, c = 0, d = 0, e = 0;  ///< kind-specific parameters (see simulator.cpp)
  std::vector<double> waves;                 ///< kHills: (kx, ky, phase, weight) per wave
  std::uint32_t label = 0;                   ///< kCurb: label of the raised side
};
/// A ground-label rectangle (Scene::ground_patch).
struct Patch {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< metres, x0 <= x1, y0 <= y1
  std::uint32_t label = 0;
};
/// One solid object primitive, world frame.
struct Primitive {
  enum class Kind { kBox, kCylinder, kEllipsoid };
  Kind kind = Kind::kBox;
  double cx = 0, cy = 0, cz = 0;  ///< centre, metres (cylinder: cz unused)
  /// Metres: half extents (box); radii x, y, z (ellipsoid); radius, z bottom, z top (cylinder).
  double hx = 0, hy = 0, hz = 0;
  double cos_yaw = 1, sin_yaw = 0;  ///< box orientation (yaw from +x towards +y)
  std::uint32_t label = 0;
  float transmission = 0.f;  ///< chance a ray passes through (foliage); 0 = solid
  bool returns = true;       ///< false: blocks rays but gives no return (the ego vehicle)
};
}  // namespace detail

/// A world built from labelled parts. World frame: z up, x forward, metres; the sensor stands above
/// (0, 0).
///
/// Terrain: a height field h(x, y) that is the SUM of the pieces added (slopes, hills, ramps,
/// potholes, curbs), 0 with none. There is ground as soon as any terrain method is called (a Scene
/// with none has no ground, rays hit objects only). Its label, from highest precedence: the last
/// ground_patch containing the point, then the curb farthest from the sensor on that side that
/// raises the point, then the label of flat_ground() (kRoad by default).
///
/// Objects stand on the terrain: their base is the terrain height at their centre (sunk 0.2 m below
/// the lowest terrain under their footprint so that slopes leave no gap) and their height is
/// measured from the terrain height at their centre. Nearest hit wins.
class Scene {
 public:
  // ---- terrain ----
  /// Enables the ground and sets its base label. Height 0 unless other pieces shape it.
  Scene& flat_ground(std::uint32_t ground_label = label::kRoad);
  /// A plane rising at angle_deg (negative: falling) beyond the line u = start_m, where u is the
  /// distance along direction_deg (degrees from +x towards +y); h += tan(angle) * max(0, u -
  /// start).
  Scene& slope(float angle_deg, float start_m, float direction_deg = 0.f);
  /// Smooth hills: a sum of 4 plane waves with seeded directions, phases and wavelengths within
  /// +-30% of wavelength_m; peak |h| <= amplitude_m (metres).
  Scene& rolling_hills(float amplitude_m, float wavelength_m, std::uint64_t seed);
  /// A ramp across the whole scene: h rises linearly from 0 at x = start_x_m to height_m (metres,
  /// negative for a dip) at x = end_x_m, and stays there beyond.
  Scene& ramp(float start_x_m, float end_x_m, float height_m);
  /// A smooth bowl of depth_m (metres) and radius_m centred at (cx_m, cy_m): h -= depth *
  /// (1 + cos(pi d / r)) / 2 for d < r.
  Scene& pothole(float cx_m, float cy_m, float radius_m, float depth_m);
  /// A curb: the ground beyond y = y_offset_m (for y > y_offset when y_offset_m > 0, for y <
  /// y_offset when y_offset_m < 0) is raised by height_m (metres, a vertical step) and labelled
  /// sidewalk_label.
  Scene& curb(float y_offset_m, float height_m, std::uint32_t sidewalk_label = label::kSidewalk);
  /// Relabels the ground inside the axis-aligned rectangle [x0, x1] x [y0, y1] (metres), e.g.
  /// terrain beside a road or a parking lot. Later patches win.
  Scene& ground_patch(float x0_m, float y0_m, float x1_m, float y1_m, std::uint32_t ground_label);

  // ---- objects (metres, degrees; yaw from +x towards +y) ----
  /// An oriented box (car body, building, container) centred at (cx, cy) on the terrain.
  Scene& box(float cx_m, float cy_m, float length_m, float width_m, float height_m, float yaw_deg,
             std::uint32_t object_label);
  /// A wall from (x0, y0) to (x1, y1) (its centre line), thickness_m thick, labelled building (or
  /// fence, etc.).
  Scene& wall(float x0_m, float y0_m, float x1_m, float y1_m, float height_m,
              float thickness_m = 0.3f, std::uint32_t object_label = label::kBuilding);
  /// A vertical cylinder labelled pole.
  Scene& pole(float cx_m, float cy_m, float radius_m, float height_m);
  /// A trunk (cylinder, kTrunk) up to trunk_height_m under an ellipsoidal canopy (kVegetation,
  /// canopy_radius_m wide, 0.8 x as tall; 30 % of rays pass through the foliage).
  Scene& tree(float cx_m, float cy_m, float trunk_radius_m, float trunk_height_m,
              float canopy_radius_m);
  /// A bush: an ellipsoid radius_m wide, 0.7 x as tall, sitting on the terrain (kVegetation, 20 %
  /// of rays pass through).
  Scene& bush(float cx_m, float cy_m, float radius_m);
  /// A pedestrian: a 0.5 m x 0.35 m x 1.75 m box (kPerson) facing yaw_deg.
  Scene& person(float cx_m, float cy_m, float yaw_deg = 0.f);
  /// A car: 4.5 m x 1.8 m body 0.25-1.0 m above the ground, 2.4 m cabin up to 1.5 m, four wheels
  /// (kCar); the ground under it is visible between the wheels.
  Scene& car(float cx_m, float cy_m, float yaw_deg);
  /// A truck: 2.3 m cab + 7 m box body, 2.5 m wide, 3.5 m tall, on wheels (kTruck).
  Scene& truck(float cx_m, float cy_m, float yaw_deg);
  /// The vehicle carrying the sensor: a box around (0, 0) that blocks rays but gives no return (a
  /// driver crops its own body out), so the ground near the sensor is hidden as in KITTI.
  Scene& ego_vehicle(float length_m, float width_m, float height_m);

  // ---- sensor artefacts ----
  /// That fraction ([0, 1]) of ground returns is replaced by a point 0.5-3 m below the ground
  /// (along the ray: multipath off wet road or glass; straight down where that would pass max
  /// range), kOutlier.
  Scene& reflections(float fraction);

  // ---- ground truth ----
  /// Exact terrain height at world (x, y), metres (0 everywhere with no terrain pieces).
  float terrain_height(float x_m, float y_m) const;
  /// Ground label at world (x, y) (label::kUnlabeled if the scene has no ground).
  std::uint32_t ground_label(float x_m, float y_m) const;
  bool has_ground() const { return has_ground_; }                     ///< any terrain method called
  float reflection_fraction() const { return reflection_fraction_; }  ///< see reflections()
  /// An upper bound of the rise of h per metre travelled along the horizontal direction (dx, dy)
  /// (any length; the bound scales with it), away from curbs. The ray caster's safe step.
  double max_rise_rate(double dx, double dy) const;
  /// The y offsets (metres) of the curbs: the lines where h steps, where the ray caster splits
  /// rays.
  std::vector<double> curb_offsets() const;
  const std::vector<detail::Primitive>& primitives() const { return primitives_; }

  double height_at(double x, double y) const;  ///< terrain_height in double precision

 private:
  Scene& add_terrain(detail::TerrainPiece piece);
  Scene& add_box(double cx, double cy, double z0, double z1, double length, double width,
                 double yaw_rad, std::uint32_t object_label);
  double footprint_base(double cx, double cy, double radius) const;

  bool has_ground_ = false;
  std::uint32_t base_label_ = label::kRoad;
  std::vector<detail::TerrainPiece> terrain_;
  std::vector<detail::Patch> patches_;
  std::vector<detail::Primitive> primitives_;
  float reflection_fraction_ = 0.f;
};

/// Casts every ray of `sensor` from the sensor placed by `mount` into `scene`; terrain by adaptive
/// ray marching then bisection on the height field (to ~1 mm), objects analytically (slab test,
/// cylinders, ellipsoids), the nearest hit wins. Then range noise, dropout and reflections are
/// applied. Same inputs and seed -> byte-identical output. Throws std::invalid_argument if
/// sensor.validate() does, or if mount.height_m is not > 0 or an angle is not finite.
Scan simulate(const Scene& scene, const SensorModel& sensor, const Mount& mount,
              std::uint64_t seed);

/// A named, ready-made test world.
struct Scenario {
  std::string name;
  std::string description;  ///< one sentence: what it exercises
  Scene scene;
  SensorModel sensor;
  Mount mount;
};

/// Built-in scenarios (hdl64 at 1.73 m unless the name says otherwise); the scene is fixed, the
/// seed of simulate() only drives the sensor noise:
/// - urban_flat: flat road with curbs and sidewalks, buildings 10-16 m away, cars, poles, trees,
///   pedestrians.
/// - hills: rolling terrain with slopes up to 15 deg, trees and bushes.
/// - wall_close: a long 3 m wall 1 m beside the sensor (the over-segmentation case).
/// - curbs: 10-20 cm curbs and raised sidewalks on both sides, a second step beyond.
/// - tilted_5deg: urban_flat with the sensor pitched 4 deg and rolled 3 deg (5 deg of tilt).
/// - sparse_vlp16: urban_flat seen by a VLP-16.
/// - ouster128_organized: urban_flat seen by an organized OS1-128 (NaN where there is no return).
/// - crowded: cars, a truck and pedestrians all around within 3-8 m; little ground is visible.
/// - far_sparse: a parking lot where the ego vehicle and the cars 6 m around hide most of the near
///   ground: ~5k sparse ground points, most of them 20-120 m away.
/// Throws std::invalid_argument naming an unknown name.
Scenario scenario(const std::string& name);

/// Names accepted by scenario(), in a stable order.
std::vector<std::string> scenario_names();

/// simulate(s.scene, s.sensor, s.mount, seed).
Scan simulate(const Scenario& s, std::uint64_t seed);

/// One sensor of a vehicle carrying several.
struct MountedSensor {
  SensorModel sensor;
  Mount mount;
};

/// A cloud merged from several sensors on one vehicle, as Autoware-style stacks publish it: each
/// sensor's scan (seed + its index) moved into the vehicle frame, whose origin is on the terrain
/// at world (0, 0), x forward, z up (p = R p_sensor + (x_m, y_m, terrain(x_m, y_m) + height_m -
/// terrain(0, 0))), and the scans concatenated in order; never organized. Throws as simulate()
/// does, naming the sensor's index, and for an empty list.
Scan simulate_merged(const Scene& scene, const std::vector<MountedSensor>& sensors,
                     std::uint64_t seed);

/// A named vehicle with several sensors, in a scene.
struct MergedScenario {
  std::string name;
  std::string description;
  Scene scene;
  std::vector<MountedSensor> sensors;
};

/// Built-in merged scenarios:
/// - merged_roof_sides: urban_flat's street seen by a roof HDL-32E at 1.9 m and two VLP-16 on the
///   vehicle's sides at 1.2 m (0.5 m forward, 0.9 m out), rolled 15 deg outwards, as a
///   base_link-frame cloud (origin on the ground under the vehicle's centre).
/// Throws std::invalid_argument naming an unknown name.
MergedScenario merged_scenario(const std::string& name);

/// Names accepted by merged_scenario().
std::vector<std::string> merged_scenario_names();

/// simulate_merged(s.scene, s.sensors, seed).
Scan simulate(const MergedScenario& s, std::uint64_t seed);

}  // namespace plane_ground::sim
