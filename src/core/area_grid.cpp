#include <plane_ground/area_grid.h>

#include "area_groups.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fast_math.h"
#include "kernels/kernels.h"
#include "parallel.h"

namespace plane_ground {

namespace {
// Far above any sensible layout (a 1 cm grid to 200 m is ~1e9 areas): stops a typo from asking for
// gigabytes of planes.
constexpr std::uint64_t kMaxAreas = 10'000'000;
}  // namespace

void AreaLayout::validate(const char* prefix_text) const {
  // A view, not a std::string: validate() runs on every segment_ground() call, whose steady state
  // allocates nothing; strings are built only to report an error.
  const auto prefix = [prefix_text] { return std::string(prefix_text); };
  if (!std::isfinite(min_range_m) || min_range_m < 0.f)
    throw std::invalid_argument(prefix() + ".min_range_m must be finite and >= 0");
  if (zones.empty()) throw std::invalid_argument(prefix() + ".zones must hold at least one zone");
  float inner = min_range_m;
  std::uint64_t areas = 0;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    // Built only on error: validate() runs on every segment_ground() call, whose steady state
    // allocates nothing (docs/ARCHITECTURE.md).
    const auto name = [&] { return prefix() + ".zones[" + std::to_string(i) + "]"; };
    const Zone& zone = zones[i];
    if (!std::isfinite(zone.outer_radius_m) || zone.outer_radius_m <= inner)
      throw std::invalid_argument(name() + ".outer_radius_m must be finite and greater than the " +
                                  "inner radius " + std::to_string(inner));
    if (zone.rings == 0) throw std::invalid_argument(name() + ".rings must be >= 1");
    if (zone.sectors == 0) throw std::invalid_argument(name() + ".sectors must be >= 1");
    areas += static_cast<std::uint64_t>(zone.rings) * zone.sectors;
    if (areas > kMaxAreas)
      throw std::invalid_argument(prefix() + ".zones ask for more than " +
                                  std::to_string(kMaxAreas) + " areas");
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
  // Slots of half the narrowest ring's width hold at most one ring boundary each.
  float narrowest = rings_.front().outer_radius_m - rings_.front().inner_radius_m;
  for (const Ring& ring : rings_)
    narrowest = std::min(narrowest, ring.outer_radius_m - ring.inner_radius_m);
  const float max_range = rings_.back().outer_radius_m;
  const float slot_m = std::max(0.5f * narrowest, max_range / 1'000'000.f);
  inverse_slot_m_ = 1.f / slot_m;
  ring_slots_.resize(static_cast<std::size_t>(max_range * inverse_slot_m_) + 2);
  const auto last = static_cast<std::uint32_t>(rings_.size() - 1);
  std::uint32_t ring = 0;
  // The slot edges are widened by a thousandth of a slot, so a range that rounds into a slot from
  // just outside it still meets the right boundary.
  const float guard = 1e-3f * slot_m;
  for (std::size_t slot = 0; slot < ring_slots_.size(); ++slot) {
    const float start = static_cast<float>(slot) * slot_m - guard;
    while (ring < last && start >= rings_[ring].outer_radius_m) ++ring;
    const float end = static_cast<float>(slot + 1) * slot_m + guard;
    const bool boundary_inside = ring < last && rings_[ring].outer_radius_m < end;
    // NaN where the slot holds no boundary: r >= NaN is false for every r, infinity included.
    ring_slots_[slot] = {ring, boundary_inside ? rings_[ring].outer_radius_m
                                               : std::numeric_limits<float>::quiet_NaN()};
  }
}

std::uint32_t AreaGrid::sector_of(float x, float y, std::uint32_t sectors) {
  const float turns = detail::azimuth_turns(x, y);  // in [0, 1)
  const auto sector = static_cast<std::uint32_t>(turns * static_cast<float>(sectors));
  return sector < sectors ? sector : sectors - 1;
}

std::uint32_t AreaGrid::area_of(float x, float y) const {
  if (!std::isfinite(x) || !std::isfinite(y) || rings_.empty()) return kNoArea;
  return area_of_polar(std::sqrt(x * x + y * y), detail::azimuth_turns(x, y));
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

std::uint32_t* detail::AreaGroups::start_count(std::uint32_t area_count, std::uint32_t slices) {
  cursors.assign(static_cast<std::size_t>(slices) * area_count, 0);
  partial_counts.assign(static_cast<std::size_t>(slices) * kTables * (area_count + std::size_t{1}),
                        0);
  return partial_counts.data();
}

// Successive entries into successive tables, summed at the end: successive entries mostly share
// an area, and one table's increments would each wait on the store of the one before.
// Branch-free: an unpredictable branch per run (where an area's run ends) cost more than the
// counting.
void detail::AreaGroups::add_to_count(const std::uint32_t* area_ids, std::uint32_t n,
                                      std::uint32_t area_count, std::uint32_t* tables) {
  const std::uint32_t no_area_slot = area_count;
  const std::size_t stride = static_cast<std::size_t>(area_count) + 1;
  std::uint32_t e = 0;
  for (; e + kTables <= n; e += kTables)
    for (std::uint32_t t = 0; t < kTables; ++t)
      ++tables[t * stride + std::min(area_ids[e + t], no_area_slot)];
  for (; e < n; ++e) ++tables[std::min(area_ids[e], no_area_slot)];
}

void detail::AreaGroups::count(const std::uint32_t* area_ids, std::uint32_t n,
                               std::uint32_t area_count, std::uint32_t slices, int threads) {
  std::uint32_t* tables = start_count(area_count, slices);
  const std::size_t slice_tables = kTables * (area_count + std::size_t{1});
  detail::parallel_for(slices, threads, [&](std::int64_t s) {
    const auto slice = static_cast<std::uint32_t>(s);
    const std::uint32_t begin = slice_begin(n, slice, slices),
                        end = slice_begin(n, slice + 1, slices);
    add_to_count(area_ids + begin, end - begin, area_count, tables + slice * slice_tables);
  });
  finish_count(area_count, slices);
}

void detail::AreaGroups::finish_count(std::uint32_t area_count, std::uint32_t slices) {
  const std::size_t table_size = static_cast<std::size_t>(area_count) + 1;
  for (std::uint32_t slice = 0; slice < slices; ++slice) {
    const std::uint32_t* tables = partial_counts.data() + slice * kTables * table_size;
    std::uint32_t* counts = cursors.data() + static_cast<std::size_t>(slice) * area_count;
    for (std::uint32_t t = 0; t < kTables; ++t)
      for (std::uint32_t a = 0; a < area_count; ++a) counts[a] += tables[t * table_size + a];
  }
  // Exclusive prefix sums, area by area and within an area slice by slice.
  offsets.resize(static_cast<std::size_t>(area_count) + 1);
  std::uint32_t total = 0;
  for (std::uint32_t a = 0; a < area_count; ++a) {
    offsets[a] = total;
    for (std::uint32_t slice = 0; slice < slices; ++slice) {
      std::uint32_t& cursor = cursors[static_cast<std::size_t>(slice) * area_count + a];
      const std::uint32_t here = cursor;
      cursor = total;
      total += here;
    }
  }
  offsets[area_count] = total;
  entries.resize(total);
}

void detail::AreaGroups::build(const std::vector<std::uint32_t>& area_ids,
                               std::uint32_t area_count) {
  const auto n = static_cast<std::uint32_t>(area_ids.size());
  count(area_ids.data(), n, area_count, 1, 1);
  place_slice(area_ids.data(), n, area_count, 0, 1,
              [this](std::uint32_t e, std::uint32_t position) { entries[position] = e; });
}

}  // namespace plane_ground
