// Internal: the beam spacing (src/core/beam_spacing.cpp), which sets the column check's gap: read
// off the elevation histogram of a sample of the scan, about the sensor. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include <plane_ground/point_view.h>

#include "core_support.h"
#include "working_frame.h"
#include "workspace.h"

namespace plane_ground::detail {

/// The sensor's vertical beam spacing (degrees) read off an ElevationBins histogram: the median
/// spacing of its peaks; 0 when the scan shows no beam structure.
float estimate_beam_spacing(const std::uint32_t* histogram);

/// The beam spacing's sample of the scan, every ElevationBins::stride()-th entry in the sensor
/// frame, into ws.elevation_sample (non-finite points left out); with `with_histogram` its
/// elevation histogram into ws.elevation_histogram.
void sample_elevations(const PointView& points, const EntryMap& map, const SensorFrame& sensor,
                       bool with_histogram, WorkspaceData& ws);

/// The beam spacing (degrees) of the clearest of the elevation histograms taken about `candidates`
/// origins with `candidates` axes (candidate 0: the sensor frame, ws.elevation_histogram, which
/// counts only with `sensor_frame`).
float clearest_beam_spacing(const Eigen::Matrix3f* rotations, const Eigen::Vector3f* origins,
                            const bool* refine_axes, std::size_t candidates, bool sensor_frame,
                            WorkspaceData& ws);

}  // namespace plane_ground::detail
