/// @file area_grid.h
/// @brief Area division by projection distance (docs/ARCHITECTURE.md step 1, Fig. 2): concentric
/// zones over the range r = hypot(x, y), each split into rings and sectors, finer near the sensor
/// where points are dense and coarser far away where they are sparse.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plane_ground {

/// One zone of the layout: `rings` rings of equal width from the previous zone's outer radius (or
/// the layout's min_range_m) to `outer_radius_m`, each cut into `sectors` equal angular sectors.
struct Zone {
  float outer_radius_m = 80.f;  ///< outer edge of the zone (metres of projection distance)
  std::uint32_t rings = 1;      ///< rings in the zone (>= 1)
  std::uint32_t sectors = 1;    ///< sectors per ring (>= 1)
};

/// The area layout. The default is Patchwork's concentric zone model (4 zones, 2/4/4/4 rings,
/// 16/32/54/32 sectors over 2.7-80 m), which keeps a few dozen points in most areas of a 64-beam
/// scan.
struct AreaLayout {
  float min_range_m = 2.7f;  ///< inner edge of the first zone (metres); nearer points are
                             ///< ego-vehicle returns or classified against the first ring's plane
  std::vector<Zone> zones = {{12.3625f, 2, 16}, {22.025f, 4, 32}, {41.35f, 4, 54}, {80.f, 4, 32}};

  /// Outer radius of the last zone (metres).
  float max_range_m() const { return zones.empty() ? min_range_m : zones.back().outer_radius_m; }
  /// Throws std::invalid_argument naming the field when the layout cannot be used.
  void validate(const char* prefix = "layout") const;
};

/// The layout resolved into rings: ring k covers [inner_radius, outer_radius) and holds `sectors`
/// areas with consecutive ids starting at `first_area`. Rings are ordered from the sensor outwards.
struct Ring {
  float inner_radius_m = 0.f;
  float outer_radius_m = 0.f;
  std::uint32_t sectors = 1;
  std::uint32_t first_area = 0;
};

/// Area ids for points. Built once per layout; looking up an area is O(log zones) and
/// allocation-free.
class AreaGrid {
 public:
  /// Marks points that fall in no area (non-finite coordinates).
  static constexpr std::uint32_t kNoArea = 0xFFFFFFFFu;

  AreaGrid() = default;
  /// @throws std::invalid_argument if the layout is invalid
  explicit AreaGrid(const AreaLayout& layout);

  const std::vector<Ring>& rings() const { return rings_; }
  std::uint32_t area_count() const { return area_count_; }
  float min_range_m() const { return rings_.empty() ? 0.f : rings_.front().inner_radius_m; }
  float max_range_m() const { return rings_.empty() ? 0.f : rings_.back().outer_radius_m; }

  /// Ring index of a projection distance r (metres), clamped to the first / last ring.
  std::uint32_t ring_of(float r) const {
    // 32-bit conversions (the slot count is at most about 1e6): a 64-bit unsigned one costs a
    // branch per call. NaN and negative ranges take slot 0.
    const float scaled = r * inverse_slot_m_;
    const auto last = static_cast<float>(ring_slots_.size() - 1);
    const auto slot = scaled > 0.f ? static_cast<std::int32_t>(std::min(scaled, last)) : 0;
    const RingSlot& s = ring_slots_[static_cast<std::size_t>(slot)];
    return s.ring + (r >= s.boundary ? 1u : 0u);
  }
  /// Sector index of a point's azimuth within a ring of `sectors` sectors.
  static std::uint32_t sector_of(float x, float y, std::uint32_t sectors);
  /// Area id of (x, y): ring clamped, so points nearer than min_range or beyond max_range get the
  /// first or last ring's area of their sector. kNoArea for non-finite input.
  std::uint32_t area_of(float x, float y) const;
  /// Area id from polar coordinates: range r (metres, finite, >= 0) and azimuth as a fraction of a
  /// turn in [0, 1). Same rules as area_of().
  std::uint32_t area_of_polar(float r, float azimuth_turns) const {
    const Ring& ring = rings_[ring_of(r)];
    // Signed 32-bit conversions (a layout holds at most 1e7 areas), as in ring_of().
    const auto sectors = static_cast<std::int32_t>(ring.sectors);
    const auto sector = std::min(
        static_cast<std::int32_t>(azimuth_turns * static_cast<float>(sectors)), sectors - 1);
    return ring.first_area + static_cast<std::uint32_t>(sector);
  }
  /// Ring of an area id.
  std::uint32_t ring_of_area(std::uint32_t area) const { return ring_of_area_[area]; }
  /// Centre azimuth (radians, in [0, 2 pi)) of an area.
  float area_azimuth(std::uint32_t area) const;
  /// The area of ring `ring` whose angular span holds `azimuth` (radians, in [0, 2 pi)).
  std::uint32_t area_at(std::uint32_t ring, float azimuth) const;

 private:
  std::vector<Ring> rings_;
  // Ring lookup by range in slots no wider than half the narrowest ring, so a slot holds at most
  // one ring boundary: ring = slot.ring + (r >= slot.boundary). Branch-free and exact.
  struct RingSlot {
    std::uint32_t ring;  // ring at the slot's start
    float boundary;      // outer edge of that ring if inside the slot, else NaN
  };
  std::vector<RingSlot> ring_slots_;
  float inverse_slot_m_ = 1.f;
  std::vector<std::uint32_t> ring_of_area_;
  std::uint32_t area_count_ = 0;
};

}  // namespace plane_ground
