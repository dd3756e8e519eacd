#include "area_sort.h"

#include <algorithm>
#include <type_traits>

#include "parallel.h"

namespace plane_ground::detail {

// The entries grouped by area (a stable counting sort: ascending within an area, so the order is
// deterministic), with their columns moved into the same area order. With several threads each
// takes a contiguous slice of the entries (AreaGroups::count() / place_slice()): the same order as
// one thread's.
//
// The coordinates are moved too (into ws.area_points) only with `copy_points`: on one thread,
// where the sort reads the cloud in order and the copy is the cheaper way to put an area's points
// side by side. On several, each area's fit gathers its own from the cloud into its thread's
// scratch (gather_area()) instead: the copy's 12 bytes per point of writes do not get faster on a
// second core of these machines, and its lines would have to move from one core's cache to the
// other's (docs/ARCHITECTURE.md, "Measured choices").
void sort_into_areas(const PointView& points, const EntryMap& map, std::uint32_t area_count,
                     bool counted, bool copy_points, int threads, WorkspaceData& ws) {
  AreaGroups& groups = ws.groups;
  const std::uint32_t* area_ids = ws.area_ids.data();
  const auto n = static_cast<std::uint32_t>(ws.area_ids.size());
  // Counted by assign_areas(), the entries are one slice.
  const auto slices = counted ? 1u : static_cast<std::uint32_t>(std::max(1, threads));
  if (counted)
    groups.finish_count(area_count, slices);
  else
    groups.count(area_ids, n, area_count, slices, threads);
  const std::uint32_t total = groups.offsets[area_count];
  if (ws.area_column.size() < total) ws.area_column.resize(total);
  std::uint32_t* entries = groups.entries.data();
  std::uint32_t* sorted_column = ws.area_column.data();
  const std::uint32_t* column_of = ws.column_of.data();
  if (copy_points) ws.area_points.resize(total);
  float *sx = ws.area_points.x.data(), *sy = ws.area_points.y.data(), *sz = ws.area_points.z.data();
  // `copy` and `indexed` are compile-time flags, so the placement loop carries no test of them.
  // The placement's state is copied into the lambda (by value): captured by reference, every
  // pointer was reloaded from the stack at each entry, beside the entry's own loads and stores.
  auto place_all = [&](auto copy, auto indexed) {
    detail::parallel_for(slices, threads, [&](std::int64_t slice) {
      const PointView cloud = points;
      const int* const indices = map.indices.data;
      groups.place_slice(area_ids, n, area_count, static_cast<std::uint32_t>(slice), slices,
                         [=](std::uint32_t e, std::uint32_t position) {
                           entries[position] = e;
                           sorted_column[position] = column_of[e];
                           if constexpr (decltype(copy)::value) {
                             const float* p;
                             if constexpr (decltype(indexed)::value)
                               p = cloud.xyz(static_cast<std::size_t>(indices[e]));
                             else
                               p = cloud.xyz(e);
                             sx[position] = p[0], sy[position] = p[1], sz[position] = p[2];
                           }
                         });
    });
  };
  const bool indexed = map.indices.data != nullptr;
  if (copy_points && indexed)
    place_all(std::true_type{}, std::true_type{});
  else if (copy_points)
    place_all(std::true_type{}, std::false_type{});
  else
    place_all(std::false_type{}, std::false_type{});
}

void gather_area(const PointView& points, const EntryMap& map, const std::uint32_t* entries,
                 std::uint32_t begin, std::uint32_t end, std::uint32_t stride,
                 CoordinateColumns& out, std::size_t at) {
  float *x = out.x.data() + at, *y = out.y.data() + at, *z = out.z.data() + at;
  // The runs of an area's entries jump through the cloud, beyond what the hardware prefetcher
  // follows: ask for the point kAhead entries on.
  constexpr std::uint32_t kAhead = 16;
  for (std::uint32_t k = begin; k < end; k += stride, ++x, ++y, ++z) {
    if (k + kAhead * stride < end)
      __builtin_prefetch(points.xyz(map.point(entries[k + kAhead * stride])));
    const float* p = points.xyz(map.point(entries[k]));
    *x = p[0], *y = p[1], *z = p[2];
  }
}

}  // namespace plane_ground::detail
