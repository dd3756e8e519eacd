// The labels' count and index lists, shared by the core (the diagnosis' ground count) and the
// filters (their output): count_nonzero() is declared in core_support.h and
// impl/filter_support.hpp, select_entries() in impl/filter_support.hpp. Both dispatch to the
// kernels (kernels/kernels.h).
#include <cstddef>
#include <cstdint>

#include "core_support.h"
#include "kernels/kernels.h"

namespace plane_ground::detail {

std::size_t count_nonzero(const std::uint8_t* labels, std::size_t n) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return count_nonzero_avx2(labels, n);
#endif
  return count_nonzero_portable(labels, n);
}

std::size_t select_entries(const std::int32_t* entries, const std::uint8_t* labels, std::size_t n,
                           bool ground, std::int32_t* out) {
#if PLANE_GROUND_HAVE_AVX2_PATHS
  if (avx2_kernels_enabled()) return select_entries_avx2(entries, labels, n, ground, out);
#endif
  return select_entries_portable(entries, labels, 0, n, ground, 0, out);
}

}  // namespace plane_ground::detail
