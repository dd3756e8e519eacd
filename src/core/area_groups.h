// Internal: the counting sort that groups a scan's entries by area (steps 1-2 of both cores). Not
// installed: only the opaque workspaces hold one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace plane_ground::detail {

/// Grouping of point entries by area with a counting sort: `entries` lists entry numbers area by
/// area (ascending within an area, so the order is deterministic), `offsets[a]..offsets[a+1]` is
/// area a. Buffers are reused, so regrouping a scan of the same size allocates nothing.
///
/// build() does it all on one thread. A caller that moves more than the entry numbers, or works on
/// several threads, runs the two passes itself: count() once, then place_slice() for every slice
/// (concurrently if it likes); the result is build()'s, whatever the number of slices.
struct AreaGroups {
  std::vector<std::uint32_t> offsets;  ///< area_count + 1 offsets into entries
  std::vector<std::uint32_t> entries;  ///< entry numbers grouped by area
  /// Per slice and area (slice * area_count + area): where the slice's next entry of the area goes.
  std::vector<std::uint32_t> cursors;
  /// count()'s partial tables (per slice, several per area): kept to reuse their memory.
  std::vector<std::uint32_t> partial_counts;

  /// Groups entries 0..area_ids.size()-1 by their area id; ids equal to AreaGrid::kNoArea are left
  /// out.
  void build(const std::vector<std::uint32_t>& area_ids, std::uint32_t area_count);

  /// First entry of slice `slice` when `n` entries are cut into `slices` contiguous slices.
  static std::uint32_t slice_begin(std::uint32_t n, std::uint32_t slice, std::uint32_t slices) {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(n) * slice / slices);
  }
  /// The counting pass: counts each slice's entries per area (the slices on up to `threads` OpenMP
  /// threads), then fills `offsets`, sizes `entries` and sets `cursors` so that each slice's
  /// entries of an area follow those of the slices before it.
  void count(const std::uint32_t* area_ids, std::uint32_t n, std::uint32_t area_count,
             std::uint32_t slices, int threads);
  /// count() in three parts, for a caller that counts the entries while it finds their areas (the
  /// polar pass on one thread, while the ids are in cache): start_count() zeroes and returns the
  /// tables of one slice, add_to_count() adds entries to them (in any order and in any number of
  /// calls: the counts are integers), finish_count() turns them into count()'s result.
  std::uint32_t* start_count(std::uint32_t area_count, std::uint32_t slices);
  static void add_to_count(const std::uint32_t* area_ids, std::uint32_t n, std::uint32_t area_count,
                           std::uint32_t* tables);
  void finish_count(std::uint32_t area_count, std::uint32_t slices);
  /// The placement pass for one slice, after count(): place(entry, position) for each of its
  /// entries in an area, in entry order. Scans come beam by beam in azimuth order, so successive
  /// entries mostly share an area: the cursor of the current run stays in a register.
  template <typename Place>
  void place_slice(const std::uint32_t* area_ids, std::uint32_t n, std::uint32_t area_count,
                   std::uint32_t slice, std::uint32_t slices, Place&& place) {
    std::uint32_t* slice_cursors = cursors.data() + static_cast<std::size_t>(slice) * area_count;
    const std::uint32_t end = slice_begin(n, slice + 1, slices);
    std::uint32_t run_area = kNoGroup, cursor = 0;
    for (std::uint32_t e = slice_begin(n, slice, slices); e < end; ++e) {
      const std::uint32_t area = area_ids[e];
      if (area != run_area) {
        if (run_area != kNoGroup) slice_cursors[run_area] = cursor;
        run_area = area;
        if (area == kNoGroup) continue;
        cursor = slice_cursors[area];
      } else if (area == kNoGroup) {
        continue;
      }
      place(e, cursor++);
    }
    if (run_area != kNoGroup) slice_cursors[run_area] = cursor;
  }
  std::uint32_t begin(std::uint32_t area) const { return offsets[area]; }
  std::uint32_t end(std::uint32_t area) const { return offsets[area + 1]; }

 private:
  static constexpr std::uint32_t kNoGroup = 0xFFFFFFFFu;  // AreaGrid::kNoArea
  // Each slice counts into kTables tables of area_count + 1 (the last slot for kNoArea).
  static constexpr std::uint32_t kTables = 8;
};

}  // namespace plane_ground::detail
