// Explicit instantiations of RansacGroundFilter for the common PCL point types
// (docs/ARCHITECTURE.md, "Instantiation"); other point types include impl/ransac_ground_filter.hpp
// themselves.
#include <plane_ground/impl/instantiate.h>
#include <plane_ground/impl/ransac_ground_filter.hpp>

namespace plane_ground {
PLANE_GROUND_INSTANTIATE_FILTER(RansacGroundFilter)
}  // namespace plane_ground
