/// @file counting_allocator.h
/// @brief Counts every heap allocation of the benchmark process, so a benchmark can report how many
/// allocations one scan costs in steady state (docs/ARCHITECTURE.md: after the first scan, zero).
///
/// counting_allocator.cpp replaces the global operator new / delete (every form) and, on glibc, the
/// C allocator (malloc, calloc, realloc, memalign, posix_memalign, aligned_alloc), forwarding to
/// glibc's own allocator. The replacement is process-wide, so it is linked into the benchmark
/// binary only, never into the library.
///
/// Thread safety: the counters are relaxed atomics; allocations from OpenMP worker threads count
/// too.
#pragma once

#include <cstddef>
#include <cstdint>

namespace plane_ground::bench {

/// Allocations since the process started.
struct AllocationCounts {
  std::uint64_t news = 0;  ///< calls of any global operator new / new[]
  /// every heap allocation: operator new (which calls malloc) and direct malloc-family calls from C
  /// code, Eigen, PCL, FLANN, libgomp ... (0 when the C allocator could not be replaced)
  std::uint64_t heap = 0;
};

/// The counts so far.
AllocationCounts allocation_counts();

/// True when the C allocator is replaced too (glibc), so AllocationCounts::heap is meaningful.
bool counts_c_allocations();

/// While armed, every counted allocation calls allocation_hook(). Arm it around a timed loop and
/// `break plane_ground::bench::allocation_hook` in gdb to get a backtrace of each steady-state
/// allocation.
void arm_allocation_hook(bool armed);

/// Does nothing; exists (never inlined) as a breakpoint target. @param bytes requested size
void allocation_hook(std::size_t bytes);

}  // namespace plane_ground::bench
