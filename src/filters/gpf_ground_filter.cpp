// Explicit instantiations of GpfGroundFilter for the common PCL point types (docs/ARCHITECTURE.md,
// "Instantiation"); other point types include impl/gpf_ground_filter.hpp themselves.
#include <plane_ground/impl/instantiate.h>
#include <plane_ground/impl/gpf_ground_filter.hpp>

namespace plane_ground {
PLANE_GROUND_INSTANTIATE_FILTER(GpfGroundFilter)
}  // namespace plane_ground
