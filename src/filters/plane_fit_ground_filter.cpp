// Explicit instantiations of PlaneFitGroundFilter for the common PCL point types
// (docs/ARCHITECTURE.md, "Instantiation"); other point types include
// impl/plane_fit_ground_filter.hpp themselves.
#include <pcl/point_types.h>

#include <plane_ground/impl/plane_fit_ground_filter.hpp>

namespace plane_ground {
template class PlaneFitGroundFilter<pcl::PointXYZ>;
template class PlaneFitGroundFilter<pcl::PointXYZI>;
template class PlaneFitGroundFilter<pcl::PointXYZRGB>;
template class PlaneFitGroundFilter<pcl::PointXYZRGBA>;
template class PlaneFitGroundFilter<pcl::PointXYZL>;
template class PlaneFitGroundFilter<pcl::PointXYZINormal>;
template class PlaneFitGroundFilter<pcl::PointNormal>;
}  // namespace plane_ground
