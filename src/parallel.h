// Internal: the core's loops over points and areas, serial or OpenMP-parallel. Not installed.
#pragma once

#include <cstdint>

namespace plane_ground::detail {

/// Runs body(i) for every i in [0, count). With one thread it is a plain loop: libgomp allocates
/// a thread team for every parallel region even at num_threads(1), and the steady state must not
/// allocate. Otherwise `threads` OpenMP threads share the range in static blocks (point loops).
template <typename Body>
void parallel_for(std::int64_t count, int threads, Body&& body) {
  if (threads <= 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < count; ++i) body(i);
}

/// As parallel_for, but hands out one index at a time (area loops, whose cost varies by area).
template <typename Body>
void parallel_for_dynamic(std::int64_t count, int threads, Body&& body) {
  if (threads <= 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t i = 0; i < count; ++i) body(i);
}

}  // namespace plane_ground::detail
