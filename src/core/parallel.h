// Internal: the core's loops over points and areas, serial or OpenMP-parallel. Not installed.
#pragma once

#include <cstdint>
#include <exception>

namespace plane_ground::detail {

/// Carries an exception out of an OpenMP region, which it must not leave (std::terminate): the
/// first one thrown is kept and rethrown after the region; the other iterations still run.
class ExceptionCarrier {
 public:
  template <typename Work>
  void run(Work&& work) noexcept {
    try {
      work();
    } catch (...) {
#pragma omp critical(plane_ground_exception_carrier)
      if (!first_) first_ = std::current_exception();
    }
  }
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::exception_ptr first_;
};

/// Runs body(i) for every i in [0, count). With one thread it is a plain loop: libgomp allocates
/// a thread team for every parallel region even at num_threads(1), and the steady state must not
/// allocate. Otherwise `threads` OpenMP threads share the range in static blocks (point loops).
/// An exception from body is rethrown after the region (the first one, if several).
template <typename Body>
void parallel_for(std::int64_t count, int threads, Body&& body) {
  if (threads <= 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i);
    return;
  }
  ExceptionCarrier carrier;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < count; ++i) carrier.run([&] { body(i); });
  carrier.rethrow();
}

/// As parallel_for, but hands out one index at a time (area loops, whose cost varies by area).
template <typename Body>
void parallel_for_dynamic(std::int64_t count, int threads, Body&& body) {
  if (threads <= 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i);
    return;
  }
  ExceptionCarrier carrier;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t i = 0; i < count; ++i) carrier.run([&] { body(i); });
  carrier.rethrow();
}

}  // namespace plane_ground::detail
