// Internal: what the PCL-free cores (segment_ground, segment_ground_gpf) share. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <omp.h>

#include <plane_ground/point_view.h>

namespace plane_ground::detail {

/// The number of non-zero labels among `labels[0, n)` (src/core/labels.cpp, which the
/// filters' impl/filter_support.hpp declares too).
std::size_t count_nonzero(const std::uint8_t* labels, std::size_t n);

/// OpenMP threads for a num_threads parameter: 0 means every core.
inline int resolve_thread_count(int requested) {
  return requested > 0 ? requested : omp_get_num_procs();
}

/// Which point an entry refers to: the entry itself without indices, else its index.
struct EntryMap {
  IndexSpan indices;
  std::size_t entry_count;
  std::size_t point(std::size_t entry) const {
    return indices.data ? static_cast<std::size_t>(indices.data[entry]) : entry;
  }
};

/// The entries of `indices` (or every point), after checking every index lies in the cloud.
/// @throws std::invalid_argument naming the caller, the index and its position
inline EntryMap checked_entries(const char* caller, const PointView& points, IndexSpan indices) {
  if (indices.data) {
    for (std::size_t e = 0; e < indices.size; ++e)
      if (indices.data[e] < 0 || static_cast<std::size_t>(indices.data[e]) >= points.size())
        throw std::invalid_argument(std::string(caller) + ": index " +
                                    std::to_string(indices.data[e]) + " at position " +
                                    std::to_string(e) + " is outside the cloud of " +
                                    std::to_string(points.size()) + " points");
  }
  return EntryMap{indices, indices.data ? indices.size : points.size()};
}

}  // namespace plane_ground::detail
