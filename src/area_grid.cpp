#include <plane_ground/area_grid.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fast_math.h"

namespace plane_ground {

namespace {
// Far above any sensible layout (a 1 cm grid to 200 m is ~1e9 areas): stops a typo from asking for
// gigabytes of planes.
constexpr std::uint64_t kMaxAreas = 10'000'000;
}  // namespace

void AreaLayout::validate(const std::string& prefix) const {
  if (!std::isfinite(min_range_m) || min_range_m < 0.f)
    throw std::invalid_argument(prefix + ".min_range_m must be finite and >= 0");
  if (zones.empty()) throw std::invalid_argument(prefix + ".zones must hold at least one zone");
  float inner = min_range_m;
  std::uint64_t areas = 0;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    // Built only on error: validate() runs on every segment_ground() call, whose steady state
    // allocates nothing (DESIGN.md).
    const auto name = [&] { return prefix + ".zones[" + std::to_string(i) + "]"; };
    const Zone& zone = zones[i];
    if (!std::isfinite(zone.outer_radius_m) || zone.outer_radius_m <= inner)
      throw std::invalid_argument(name() + ".outer_radius_m must be finite and greater than the " +
                                  "inner radius " + std::to_string(inner));
    if (zone.rings == 0) throw std::invalid_argument(name() + ".rings must be >= 1");
    if (zone.sectors == 0) throw std::invalid_argument(name() + ".sectors must be >= 1");
    areas += static_cast<std::uint64_t>(zone.rings) * zone.sectors;
    if (areas > kMaxAreas)
      throw std::invalid_argument(prefix + ".zones ask for more than " + std::to_string(kMaxAreas) +
                                  " areas");
    inner = zone.outer_radius_m;
  }
}

AreaGrid::AreaGrid(const AreaLayout& layout) {
  layout.validate();
  float inner = layout.min_range_m;
  for (const Zone& zone : layout.zones) {
    const float width = (zone.outer_radius_m - inner) / static_cast<float>(zone.rings);
    for (std::uint32_t k = 0; k < zone.rings; ++k) {
      Ring ring;
      ring.inner_radius_m = inner + width * static_cast<float>(k);
      ring.outer_radius_m = k + 1 == zone.rings ? zone.outer_radius_m : ring.inner_radius_m + width;
      ring.sectors = zone.sectors;
      ring.first_area = area_count_;
      rings_.push_back(ring);
      ring_of_area_.insert(ring_of_area_.end(), zone.sectors,
                           static_cast<std::uint32_t>(rings_.size() - 1));
      area_count_ += zone.sectors;
    }
    inner = zone.outer_radius_m;
  }
}

std::uint32_t AreaGrid::ring_of(float r) const {
  // Rings are few (14 by default) and sorted: the first ring whose outer edge lies beyond r.
  const auto it = std::upper_bound(rings_.begin(), rings_.end() - 1, r,
                                   [](float value, const Ring& ring) { return value < ring.outer_radius_m; });
  return static_cast<std::uint32_t>(it - rings_.begin());
}

std::uint32_t AreaGrid::sector_of(float x, float y, std::uint32_t sectors) {
  const float turns = detail::azimuth_turns(x, y);  // in [0, 1)
  const auto sector = static_cast<std::uint32_t>(turns * static_cast<float>(sectors));
  return sector < sectors ? sector : sectors - 1;
}

std::uint32_t AreaGrid::area_of(float x, float y) const {
  if (!std::isfinite(x) || !std::isfinite(y) || rings_.empty()) return kNoArea;
  const Ring& ring = rings_[ring_of(std::sqrt(x * x + y * y))];
  return ring.first_area + sector_of(x, y, ring.sectors);
}

float AreaGrid::area_azimuth(std::uint32_t area) const {
  const Ring& ring = rings_[ring_of_area_[area]];
  const float sector = static_cast<float>(area - ring.first_area);
  return (sector + 0.5f) * (2.f * static_cast<float>(M_PI)) / static_cast<float>(ring.sectors);
}

std::uint32_t AreaGrid::area_at(std::uint32_t ring_index, float azimuth) const {
  const Ring& ring = rings_[ring_index];
  auto sector = static_cast<std::uint32_t>(azimuth / (2.f * static_cast<float>(M_PI)) *
                                           static_cast<float>(ring.sectors));
  if (sector >= ring.sectors) sector = ring.sectors - 1;
  return ring.first_area + sector;
}

void AreaGroups::build(const std::vector<std::uint32_t>& area_ids, std::uint32_t area_count) {
  offsets.assign(static_cast<std::size_t>(area_count) + 1, 0);
  std::uint32_t grouped = 0;
  for (const std::uint32_t area : area_ids) {
    if (area == AreaGrid::kNoArea) continue;
    ++offsets[area + 1];
    ++grouped;
  }
  for (std::uint32_t a = 0; a < area_count; ++a) offsets[a + 1] += offsets[a];
  entries.resize(grouped);
  // Second pass writes each entry at its area's next free slot; `offsets[a]` is used as the cursor
  // and restored afterwards by shifting, which saves a second offsets array.
  for (std::uint32_t e = 0; e < area_ids.size(); ++e) {
    const std::uint32_t area = area_ids[e];
    if (area == AreaGrid::kNoArea) continue;
    entries[offsets[area]++] = e;
  }
  for (std::uint32_t a = area_count; a > 0; --a) offsets[a] = offsets[a - 1];
  offsets[0] = 0;
}

}  // namespace plane_ground
