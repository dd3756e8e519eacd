#include <plane_ground/gpf_segmenter.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "buffers_impl.h"
#include "core_support.h"
#include "workspace.h"

namespace plane_ground {

namespace {

using detail::EntryMap;

bool finite_point(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void ensure_grid(const AreaLayout& layout, detail::GpfWorkspaceData& ws) {
  bool same = ws.grid_valid && ws.grid_layout.min_range_m == layout.min_range_m &&
              ws.grid_layout.zones.size() == layout.zones.size();
  for (std::size_t z = 0; same && z < layout.zones.size(); ++z) {
    const Zone &a = ws.grid_layout.zones[z], &b = layout.zones[z];
    same = a.outer_radius_m == b.outer_radius_m && a.rings == b.rings && a.sectors == b.sectors;
  }
  if (same) return;
  ws.grid = AreaGrid(layout);
  ws.grid_layout = layout;
  ws.grid_valid = true;
}

// R-GPF regions: the areas of the polar grid (the core's grid, so both methods divide alike).
std::uint32_t assign_areas(const PointView& points, const EntryMap& map, const AreaGrid& grid,
                           int threads, std::vector<std::uint32_t>& region_ids) {
  region_ids.resize(map.entry_count);
  const auto count = static_cast<std::int64_t>(map.entry_count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t e = 0; e < count; ++e) {
    const float* p = points.xyz(map.point(static_cast<std::size_t>(e)));
    region_ids[e] = finite_point(p) ? grid.area_of(p[0], p[1]) : AreaGrid::kNoArea;
  }
  return grid.area_count();
}

// GPF regions: `segments` slabs of equal width over the x extent of the finite entries (Zermas et
// al. split along the direction of travel so that each slab's ground is close to one plane).
std::uint32_t assign_segments(const PointView& points, const EntryMap& map, std::uint32_t segments,
                              std::vector<std::uint32_t>& region_ids) {
  float x_min = std::numeric_limits<float>::infinity();
  float x_max = -std::numeric_limits<float>::infinity();
  for (std::size_t e = 0; e < map.entry_count; ++e) {
    const float* p = points.xyz(map.point(e));
    if (!finite_point(p)) continue;
    x_min = std::min(x_min, p[0]);
    x_max = std::max(x_max, p[0]);
  }
  const float width = (x_max - x_min) / static_cast<float>(segments);
  region_ids.resize(map.entry_count);
  for (std::size_t e = 0; e < map.entry_count; ++e) {
    const float* p = points.xyz(map.point(e));
    if (!finite_point(p)) {
      region_ids[e] = AreaGrid::kNoArea;
      continue;
    }
    std::uint32_t segment = 0;
    if (segments > 1 && width > 0.f) {
      const float s = (p[0] - x_min) / width;
      // Clamped as a float, NaN to 0: an x extent that overflows (inf / inf) must not reach the
      // cast, whose result would be undefined.
      segment =
          s > 0.f ? static_cast<std::uint32_t>(std::min(s, static_cast<float>(segments - 1))) : 0u;
    }
    region_ids[e] = segment;
  }
  return segments;
}

// Mean of the `count` lowest values: the lowest-point representative (Zermas et al., Alg. 1 line
// 2).
float lowest_point_representative(std::vector<float>& heights, std::uint32_t count) {
  const std::size_t n = std::min<std::size_t>(count, heights.size());
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(n - 1),
                   heights.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += heights[i];
  return static_cast<float>(sum / static_cast<double>(n));
}

// GPF on one region: LPR, seeds, `iterations` plane fits. Pure: returns the region's plane, touches
// only `heights` (scratch).
Plane fit_region(const PointView& points, const EntryMap& map, const GpfParams& prm,
                 const std::uint32_t* entries, std::uint32_t entry_count,
                 std::vector<float>& heights) {
  const float floor_z = -GpfParams::kReflectionFactor * prm.sensor_height_m;
  Plane empty;
  empty.area_point_count = entry_count;

  heights.clear();
  for (std::uint32_t k = 0; k < entry_count; ++k) {
    const float z = points.z(map.point(entries[k]));
    if (z >= floor_z) heights.push_back(z);
  }
  if (heights.size() < GpfParams::kMinRegionPoints) return empty;
  const float seed_ceiling =
      lowest_point_representative(heights, prm.lowest_point_count) + prm.seed_height_margin_m;

  auto accumulate = [&](auto&& accept) {
    CovarianceAccumulator acc;
    for (std::uint32_t k = 0; k < entry_count; ++k) {
      const float* p = points.xyz(map.point(entries[k]));
      if (p[2] >= floor_z && accept(p)) acc.add(p[0], p[1], p[2]);
    }
    return acc;
  };
  Plane plane = fit_plane(accumulate([&](const float* p) { return p[2] < seed_ceiling; }));
  if (plane.fit_point_count < GpfParams::kMinRegionPoints) return empty;
  for (std::uint32_t it = 1; it < prm.iterations; ++it) {
    const CovarianceAccumulator inliers = accumulate([&](const float* p) {
      return std::fabs(plane.signed_distance(p[0], p[1], p[2])) < prm.distance_threshold_m;
    });
    if (inliers.count() < GpfParams::kMinRegionPoints) break;
    plane = fit_plane(inliers);
  }
  plane.status = AreaStatus::kFitted;
  plane.area_point_count = entry_count;
  return plane;
}

}  // namespace

void segment_ground_gpf(const PointView& points, IndexSpan indices, const GpfParams& params,
                        GpfWorkspace& workspace, SegmentationResult& result) {
  detail::GpfWorkspaceData& ws = workspace.data();
  params.validate();
  const EntryMap map = detail::checked_entries("segment_ground_gpf", points, indices);
  if (map.entry_count > 0xFFFFFFF0u)
    throw std::invalid_argument("segment_ground_gpf: more than 4294967280 entries");
  const int threads = detail::resolve_thread_count(params.num_threads);
  if (ws.scratch.size() < static_cast<std::size_t>(threads)) ws.scratch.resize(threads);

  // Regions: areas of the polar grid (R-GPF) or slabs along x (GPF); a counting sort groups them.
  std::uint32_t region_count = 0;
  if (params.regionwise) {
    ensure_grid(params.layout, ws);
    region_count = assign_areas(points, map, ws.grid, threads, ws.region_ids);
  } else {
    region_count = assign_segments(points, map, params.segments_along_x, ws.region_ids);
  }
  ws.groups.build(ws.region_ids, region_count);

  // Regions are independent in GPF / R-GPF (no neighbour chain), so they run in parallel; each
  // writes only its own plane.
  result.planes.assign(region_count, Plane{});
  const auto regions = static_cast<std::int64_t>(region_count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t r = 0; r < regions; ++r) {
    const auto region = static_cast<std::uint32_t>(r);
    const std::uint32_t begin = ws.groups.begin(region), end = ws.groups.end(region);
    if (begin == end) continue;
    result.planes[region] = fit_region(points, map, params, ws.groups.entries.data() + begin,
                                       end - begin, ws.scratch[omp_get_thread_num()]);
  }

  // Classification: within the distance threshold of the region's last plane (Alg. 1 line 12),
  // never a reflection.
  const float floor_z = -GpfParams::kReflectionFactor * params.sensor_height_m;
  std::uint32_t non_finite = 0;
  result.ground.resize(map.entry_count);
  const auto count = static_cast<std::int64_t>(map.entry_count);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : non_finite)
  for (std::int64_t e = 0; e < count; ++e) {
    const std::uint32_t region = ws.region_ids[e];
    std::uint8_t is_ground = 0;
    if (region == AreaGrid::kNoArea) {
      ++non_finite;
    } else {
      const Plane& plane = result.planes[region];
      const float* p = points.xyz(map.point(static_cast<std::size_t>(e)));
      is_ground = plane.usable() && p[2] >= floor_z &&
                  std::fabs(plane.signed_distance(p[0], p[1], p[2])) < params.distance_threshold_m;
    }
    result.ground[e] = is_ground;
  }
  result.non_finite_count = non_finite;
  result.reference_normal = Eigen::Vector3f::UnitZ();
}

template class detail::Buffers<detail::GpfWorkspaceData>;

const AreaGrid& GpfWorkspace::grid() const {
  static const AreaGrid kNone;
  return buffers_.get() ? buffers_.get()->grid : kNone;
}

SegmentationResult segment_ground_gpf(const PointView& points, const GpfParams& params) {
  return segment_ground_gpf(points, IndexSpan{}, params);
}

SegmentationResult segment_ground_gpf(const PointView& points, IndexSpan indices,
                                      const GpfParams& params) {
  GpfWorkspace workspace;
  SegmentationResult result;
  segment_ground_gpf(points, indices, params, workspace, result);
  return result;
}

}  // namespace plane_ground
