// segment_ground() and segment_ground_gpf() on arbitrary points: the first kParamBytes bytes
// choose parameters within their valid ranges (switches, heights, thresholds, an area layout),
// the rest are x, y, z floats (any bit pattern: NaN, infinities, denormals, 1e38). Checks the
// output's shape and that non-finite points are never ground.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <plane_ground/gpf_segmenter.h>
#include <plane_ground/ground_segmenter.h>

#include "fuzz_file.h"

namespace {

constexpr std::size_t kParamBytes = 12;

plane_ground::AreaLayout layout_from(const std::uint8_t* b) {
  plane_ground::AreaLayout layout;
  layout.min_range_m = static_cast<float>(b[0] % 64) * 0.1f;  // 0 .. 6.3 m
  layout.zones.clear();
  const int zones = 1 + b[1] % 4;
  float outer = layout.min_range_m;
  for (int z = 0; z < zones; ++z) {
    const std::uint8_t v = b[2 + z];
    outer += 0.5f + static_cast<float>(v % 16) * 5.f;
    layout.zones.push_back({outer, 1u + (v >> 4) % 4u, 1u + static_cast<std::uint32_t>(v) % 64u});
  }
  return layout;
}

// `padding_is_no_return`: planefit takes (0, 0, 0) for a missing return's padding (the
// baselines do not).
void check_result(const plane_ground::SegmentationResult& r, const float* xyz, std::size_t n,
                  const std::vector<std::int32_t>* indices, bool padding_is_no_return) {
  using plane_ground::fuzz::check;
  const std::size_t entries = indices ? indices->size() : n;
  check(r.ground.size() == entries, "one label per entry");
  std::size_t non_finite = 0;
  for (std::size_t e = 0; e < entries; ++e) {
    const std::size_t i = indices ? static_cast<std::size_t>((*indices)[e]) : e;
    const bool finite =
        std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) && std::isfinite(xyz[3 * i + 2]);
    // (0, 0, 0) is a missing return's padding: counted with the non-finite points.
    const bool padding =
        padding_is_no_return && xyz[3 * i] == 0.f && xyz[3 * i + 1] == 0.f && xyz[3 * i + 2] == 0.f;
    check(r.ground[e] <= 1, "labels are 0 or 1");
    if (!finite || padding) {
      ++non_finite;
      check(r.ground[e] == 0, "a non-finite or padding point is ground");
    }
  }
  check(r.non_finite_count == non_finite, "non_finite_count");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kParamBytes) return 0;
  const std::uint8_t* b = data;
  const std::size_t n = (size - kParamBytes) / 12;
  std::vector<float> xyz(3 * n);
  if (n > 0) std::memcpy(xyz.data(), data + kParamBytes, 12 * n);
  const auto view = plane_ground::PointView::packed(xyz.data(), n);

  // Duplicated, reordered entries when asked (bit 7): index e -> (e * 7) % n, twice.
  std::vector<std::int32_t> indices;
  const bool use_indices = (b[0] & 0x80) != 0 && n > 0;
  if (use_indices)
    for (std::size_t e = 0; e < 2 * n; ++e)
      indices.push_back(static_cast<std::int32_t>((e * 7) % n));
  const plane_ground::IndexSpan span = use_indices
                                           ? plane_ground::IndexSpan{indices.data(), indices.size()}
                                           : plane_ground::IndexSpan{};
  const std::vector<std::int32_t>* entries = use_indices ? &indices : nullptr;

  plane_ground::PlaneFitParams p;
  p.enable_area_division = b[0] & 1;
  p.enable_fitting_point_screening = b[0] & 2;
  p.enable_normal_screening = b[0] & 4;
  p.enable_column_check = b[0] & 8;
  p.classify_out_of_range = b[0] & 16;
  p.estimate_reference_normal = b[0] & 32;
  p.sensor_height_m = 0.2f + static_cast<float>(b[1]) / 64.f;
  p.distance_threshold_m = 0.01f + static_cast<float>(b[2]) / 256.f;
  p.lowest_point_count = 1 + b[3] % 32;
  p.min_fit_points = 3 + b[3] / 32;
  p.fit_iterations = 1 + b[4] % 8;
  p.layout = layout_from(b + 5);  // b[5] .. b[9]
  p.beam_spacing_deg = (b[10] & 1) ? 0.f : static_cast<float>(b[10]) / 8.f;
  p.max_normal_angle_deg = 1.f + static_cast<float>(b[11] % 88);
  try {
    p.validate();
  } catch (const std::invalid_argument&) {
    plane_ground::fuzz::check(false, "the harness chose invalid PlaneFitParams");
  }
  plane_ground::Workspace ws;
  plane_ground::SegmentationResult r;
  plane_ground::segment_ground(view, span, p, ws, r);
  check_result(r, xyz.data(), n, entries, true);
  plane_ground::fuzz::check(
      r.planes.size() == plane_ground::AreaGrid(p.effective_layout()).area_count(),
      "one plane per area");
  // The workspace is reusable: a second call gives the same labels.
  const std::vector<std::uint8_t> first = r.ground;
  plane_ground::segment_ground(view, span, p, ws, r);
  plane_ground::fuzz::check(r.ground == first, "a reused workspace changed the labels");

  plane_ground::GpfParams g;
  g.sensor_height_m = p.sensor_height_m;
  g.distance_threshold_m = p.distance_threshold_m;
  g.lowest_point_count = p.lowest_point_count;
  g.iterations = p.fit_iterations;
  g.segments_along_x = 1 + b[4] / 16;
  g.regionwise = b[0] & 64;
  g.layout = p.layout;
  const plane_ground::SegmentationResult gr = plane_ground::segment_ground_gpf(view, span, g);
  check_result(gr, xyz.data(), n, entries, false);
  return 0;
}
