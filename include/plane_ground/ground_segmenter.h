/// @file ground_segmenter.h
/// @brief The PCL-free core of plane-fitting ground segmentation: points in, per-point labels and
/// per-area planes out.
///
/// Thread safety: segment_ground() reads its inputs and writes only the Workspace and Result it is
/// given: calls with different Workspace / Result objects may run concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/buffers.h>
#include <plane_ground/plane.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/point_view.h>

namespace plane_ground {

/// A named reason to distrust a scan's result (ScanDiagnosis::warnings is a bit set of them).
enum class ScanWarning : std::uint32_t {
  kNoGround = 1u << 0,  ///< no entry was labelled ground, though the scan has finite points
  kHeightFarFromConfigured = 1u << 1,  ///< the ground under the sensor is further than
                                       ///< mount_height_tolerance_m from sensor_height_m
  kMostAreasBorrowed = 1u << 2,    ///< fewer than a quarter of the areas holding points fitted a
                                   ///< plane of their own (the rest borrowed or were rejected)
  kTiltBeyondScreening = 1u << 3,  ///< the ground's normal is further from the configured up axis
                                   ///< than max_normal_angle_deg
  kNoGroundPlaneFound = 1u << 4,   ///< the mount estimate found no ground plane in the scan
};

/// The number of ScanWarning kinds (bits 0 .. kScanWarningKinds - 1).
constexpr std::size_t kScanWarningKinds = 5;

/// Short name of a warning ("no_ground", "height_far_from_configured", ...).
const char* to_string(ScanWarning warning);
/// Every warning, in bit order.
const std::vector<ScanWarning>& all_scan_warnings();

/// What one segment_ground() call found about its scan: enough to tell a good result from a
/// silent failure (a cloud in the wrong frame, a wrong sensor height, a mount tilted beyond the
/// normal screening). Heights are of the sensor's origin above the ground under it (m); the
/// estimated tilt is the angle between the ground's normal and the sensor's z axis (after the
/// configured pose), degrees.
struct ScanDiagnosis {
  std::uint32_t fitted_areas = 0;    ///< areas that fitted and accepted a plane of their own
  std::uint32_t borrowed_areas = 0;  ///< areas with points that borrowed their neighbour's plane
  std::uint32_t rejected_areas = 0;  ///< areas whose plane failed the normal or height screening
  std::uint32_t empty_areas = 0;     ///< areas without points
  bool estimate_found = false;       ///< the mount estimate found a ground plane
  float configured_height_m = 0.f;   ///< sensor_height_m
  float estimated_height_m = 0.f;    ///< the ground's height under the sensor, from the scan (m;
                                     ///< NaN when no ground plane was found)
  float used_height_m = 0.f;         ///< the height the segmentation used (m)
  bool height_overridden = false;    ///< the estimate replaced sensor_height_m
  float estimated_tilt_deg = 0.f;    ///< ground normal vs the sensor's z axis (deg; NaN: none)
  Eigen::Vector3f estimated_up{0.f, 0.f, 1.f};  ///< the ground's normal in the sensor frame (unit)
  bool levelled = false;  ///< the points were rotated about the sensor to level the ground
  bool upside_down =
      false;  ///< the ground lies on the sensor's +z side (a sensor hung upside down)
  float beam_spacing_deg = 0.f;    ///< beam spacing the column check used (degrees)
  std::uint32_t finite_count = 0;  ///< entries with finite coordinates, not (0, 0, 0)
  std::uint32_t ground_count = 0;  ///< entries labelled ground
  float ground_fraction = 0.f;     ///< ground_count / finite_count (0 for no finite entry)
  std::uint32_t warnings = 0;      ///< bit set of ScanWarning

  bool has(ScanWarning warning) const {
    return (warnings & static_cast<std::uint32_t>(warning)) != 0;
  }
  /// True when no warning was raised.
  bool ok() const { return warnings == 0; }
};

/// One sentence on a raised warning, with the values behind it (for logs), e.g. "ground far from
/// the configured height: sensor_height_m 1.73 m, the scan fits 0.02 m".
std::string warning_message(const ScanDiagnosis& diagnosis, ScanWarning warning);

/// Output of segment_ground().
struct SegmentationResult {
  /// One label per entry (per index of the IndexSpan, or per point of the view when it has no
  /// data): 1 ground, 0 non-ground.
  std::vector<std::uint8_t> ground;
  /// One plane per area, in area id order (see AreaGrid): the plane used to classify its points and
  /// why (AreaStatus).
  std::vector<Plane> planes;
  /// The reference normal the normal screening used (unit). Planes and the reference normal are in
  /// the working frame: p_working = working_rotation p_cloud + working_translation (the identity
  /// when the cloud is in a level sensor frame; else the sensor's frame, levelled when the mount is
  /// tilted).
  Eigen::Vector3f reference_normal{0.f, 0.f, 1.f};
  /// The beam spacing the column check used (degrees): the parameter, or the estimate from the
  /// scan.
  float beam_spacing_deg = 0.f;
  Eigen::Matrix3f working_rotation = Eigen::Matrix3f::Identity();
  Eigen::Vector3f working_translation = Eigen::Vector3f::Zero();  ///< metres
  /// Entries whose coordinates were not finite, or exactly (0, 0, 0): the padding drivers put
  /// where a beam saw nothing (never ground either way). Never ground but not counted here: a
  /// point that a sensor pose's shift takes to exactly the sensor's own position, and a finite
  /// point so far out that it overflows when turned or shifted into the working frame
  /// (coordinates of the order of 1e38 m, near the float range's end).
  std::uint32_t non_finite_count = 0;
  /// The scan's diagnosis: area counts, the mount estimate, ground fraction, warnings.
  ScanDiagnosis diagnosis;
  /// Wall time of each step of the call (milliseconds): where the time goes, for profiling
  /// (plane_ground_bench reports it). The only part of a result that varies from call to call.
  struct StepTimes {
    double mount_ms = 0;   ///< the mount estimate (ground height and tilt) from a few hundred
                           ///< points, and the transform into the working frame when there is one
    double sample_ms = 0;  ///< the beam spacing's sample of the scan, taken apart from the polar
                           ///< pass only for a cloud not in the sensor frame or a mount the scan
                           ///< contradicts (0 otherwise)
    double areas_ms = 0;   ///< step 1: polar conversion, area and column cell per point
    double sort_ms = 0;    ///< counting sort of the points into area order
    double beam_ms = 0;    ///< beam spacing from the elevation histogram (which the mount
                           ///< step fills), and from others about another origin or axes when
                           ///< the scan contradicts the configured mount
    double prior_ms = 0;   ///< the first ring's ground prior
    double fits_ms = 0;    ///< steps 2-5 per area: screened, iterated fit; heights; column check;
                           ///< labels
  } step_ms;
};

namespace detail {
struct WorkspaceData;  // src/core/workspace.h
}

/// Reusable buffers of segment_ground(), opaque. One kept across calls makes the steady state
/// allocation-free: after the first scan, a scan of the same size and layout allocates nothing.
/// Not shareable between concurrent calls. A copy starts empty (the buffers are a cache that the
/// next call refills); a moved-from Workspace is empty too and stays usable.
class Workspace {
 public:
  /// The area grid the last call built from its parameters' layout (empty before the first
  /// call): maps the planes of a result to rings and sectors.
  const AreaGrid& grid() const;

  /// Internal: the buffers (src/core/workspace.h), created when missing.
  detail::WorkspaceData& data() { return buffers_.data(); }

 private:
  detail::Buffers<detail::WorkspaceData> buffers_;
};

/// Segments ground (docs/ARCHITECTURE.md "The method", steps 1-5).
/// @param points  the cloud, metres, sensor frame, z up
/// @param indices entries to segment (nullptr data = every point); duplicates are segmented as
///                often as they appear
/// @param params  validated on entry
/// @param workspace reusable buffers
/// @param result  filled (resized to the entry count and the area count)
/// @throws std::invalid_argument for invalid params or an index outside [0, points.size())
void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    Workspace& workspace, SegmentationResult& result);

/// The same, with the sensor's pose in the cloud's frame given here instead of by
/// params.sensor_pose (what PlaneFitGroundFilter passes from a cloud's sensor_origin_ and
/// sensor_orientation_).
void segment_ground(const PointView& points, IndexSpan indices, const PlaneFitParams& params,
                    const SensorPose& sensor_pose, Workspace& workspace,
                    SegmentationResult& result);

/// Convenience overload with a throw-away workspace (the arguments in the order above).
SegmentationResult segment_ground(const PointView& points, IndexSpan indices,
                                  const PlaneFitParams& params);
/// The same for every point of `points`.
SegmentationResult segment_ground(const PointView& points, const PlaneFitParams& params);

/// Owns the parameters, the reusable buffers and the last result: the simplest way to segment a
/// stream of scans with the core. After the first scan, a scan of the same size allocates nothing.
/// Not for use from two threads at once; separate objects are independent.
class GroundSegmenter {
 public:
  /// @throws std::invalid_argument naming the bad field if `params` is invalid (validate())
  explicit GroundSegmenter(const PlaneFitParams& params = PlaneFitParams{});

  /// Replaces every parameter. @throws std::invalid_argument naming the bad field (the old ones
  /// stay).
  void setParams(const PlaneFitParams& params);
  const PlaneFitParams& params() const { return params_; }

  /// Segments the entries `indices` of `points` (nullptr data: every point), the sensor's pose in
  /// the cloud's frame from params().sensor_pose, or from `pose` in the second form.
  /// @return the result, valid until the next call: `ground` one label per entry (1 ground),
  ///         `planes` one per area in grid() id order, the diagnosis.
  /// @throws std::invalid_argument for an index outside [0, points.size())
  const SegmentationResult& segment(const PointView& points, IndexSpan indices = {});
  const SegmentationResult& segment(const PointView& points, IndexSpan indices,
                                    const SensorPose& pose);

  /// The last call's result (empty before the first).
  const SegmentationResult& result() const { return result_; }
  /// The area grid the last call used.
  const AreaGrid& grid() const { return workspace_.grid(); }

 private:
  PlaneFitParams params_;
  Workspace workspace_;
  SegmentationResult result_;
};

}  // namespace plane_ground
