// Internal: how the core picks its CPU paths. Not installed.
//
// Two mechanisms, both chosen at run time on the CPU the library runs on, so one build serves every
// x86-64 machine:
// - PLANE_GROUND_VECTOR_CLONES on a hot loop's function: GCC compiles an AVX2 copy beside the
//   baseline one and the loader picks one (function multi-versioning). AVX2 without FMA: every
//   operation rounds as the baseline's does and the loops keep their order, so both copies give
//   the same bits.
// - PLANE_GROUND_HAVE_AVX2_PATHS: the hand-written AVX2 kernels of kernels.h (avx2.cpp), each
// beside
//   its portable copy (portable.cpp), picked per call by avx2_kernels_enabled(); a test can turn
//   them off (use_avx2_kernels(false)) to run the portable code on the same machine.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define PLANE_GROUND_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#define PLANE_GROUND_HAVE_AVX2_PATHS 1
#else
#define PLANE_GROUND_VECTOR_CLONES
#define PLANE_GROUND_HAVE_AVX2_PATHS 0
#endif

namespace plane_ground::detail {

/// Whether the hand-written AVX2 kernels run (by default: when the CPU has AVX2 and POPCNT).
bool avx2_kernels_enabled();
/// Turns them on or off (for tests: both must give the same bits); returns whether they are on,
/// which they cannot be without the CPU's support. Not for use while a segmentation runs.
bool use_avx2_kernels(bool wanted);

}  // namespace plane_ground::detail
