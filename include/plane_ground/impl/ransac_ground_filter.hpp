/// @file impl/ransac_ground_filter.hpp
/// @brief Template definitions of RansacGroundFilter. Include this header (or define
/// PLANE_GROUND_NO_PRECOMPILE) to use the filter with a point type that is not precompiled.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include <omp.h>

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <Eigen/Core>

// PCL compiles its RANSAC and plane models only for its own point types (unless
// PCL_NO_PRECOMPILE): their definitions are here so that a custom PointT links by including this
// header alone. The filter drives the model and RANSAC itself, as pcl::SACSegmentation does for
// SACMODEL_PERPENDICULAR_PLANE with SAC_RANSAC, because SACSegmentation's definitions would pull in
// every model and method of PCL (minutes of compile time per point type) for this one pair.
#include <pcl/sample_consensus/impl/ransac.hpp>
#include <pcl/sample_consensus/impl/sac_model_perpendicular_plane.hpp>
#include <pcl/sample_consensus/impl/sac_model_plane.hpp>

#include <plane_ground/impl/instantiate.h>
#include <plane_ground/ransac_ground_filter.h>
#include <plane_ground/impl/filter_support.hpp>
#include <plane_ground/impl/ground_filter_base.hpp>  // PCL's definitions for a custom PointT

#if !defined(PCL_NO_PRECOMPILE) && !defined(PCL_ONLY_CORE_POINT_TYPES)
// The point types the library precompiles keep the RANSAC that libpcl_sample_consensus compiled
// for them (it does for every PCL XYZ type), rather than a second copy built from the definitions
// above: the same code, hence the same planes, as when the filter called pcl::SACSegmentation.
PLANE_GROUND_EXTERN_FILTER(pcl::RandomSampleConsensus)
PLANE_GROUND_EXTERN_FILTER(pcl::SampleConsensusModelPlane)
PLANE_GROUND_EXTERN_FILTER(pcl::SampleConsensusModelPerpendicularPlane)
#endif

namespace plane_ground {

template <typename PointT>
RansacGroundFilter<PointT>::RansacGroundFilter(bool extract_removed_indices)
    : Base(extract_removed_indices, "RansacGroundFilter") {}

template <typename PointT>
RansacGroundFilter<PointT>::RansacGroundFilter(const RansacParams& params,
                                               bool extract_removed_indices)
    : RansacGroundFilter(extract_removed_indices) {
  this->setParams(params);
}

template <typename PointT>
void RansacGroundFilter<PointT>::labelEntries(const PointView& points, const pcl::Indices& entries,
                                              SegmentationResult& result) {
  this->params_.validate();
  const RansacParams& prm = this->params_;

  // Candidates: finite points in a band around the expected ground (RansacParams), so that the
  // one plane RANSAC returns is the road, not a facade or the roofs of a row of parked cars.
  const float band_low = -RansacParams::kReflectionFactor * prm.sensor_height_m;
  const float band_high = -prm.sensor_height_m + RansacParams::kCandidateBandM;
  candidates_.clear();
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const pcl::index_t i = entries[e];
    if (i < 0 || static_cast<std::size_t>(i) >= points.size())
      throw std::invalid_argument("index " + std::to_string(i) + " at position " +
                                  std::to_string(e) + " is outside the cloud of " +
                                  std::to_string(points.size()) + " points");
    const float* p = points.xyz(static_cast<std::size_t>(i));
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && p[2] >= band_low && p[2] <= band_high)
      candidates_.push_back(i);
  }

  // The one plane: PCL's RANSAC with its fixed seed (random = false) and on one thread (PCL's
  // default), so the same scan gives the same plane on every run. The steps are those of
  // pcl::SACSegmentation::segment() with optimized coefficients: RANSAC, a least-squares refit on
  // its inliers, the inliers again within the threshold of the refitted plane.
  plane_ = Plane{};
  plane_.area_point_count = static_cast<std::uint32_t>(candidates_.size());
  if (candidates_.size() >= 3) {
    const auto model = std::make_shared<pcl::SampleConsensusModelPerpendicularPlane<PointT>>(
        this->input_, candidates_, /*random=*/false);
    model->setAxis(Eigen::Vector3f::UnitZ());
    model->setEpsAngle(static_cast<double>(prm.max_angle_deg) * M_PI / 180.0);
    pcl::RandomSampleConsensus<PointT> ransac(model, prm.distance_threshold_m);
    ransac.setMaxIterations(prm.max_iterations);
    pcl::Indices inliers;
    Eigen::VectorXf refined;
    if (ransac.computeModel()) {
      Eigen::VectorXf coefficients;
      ransac.getInliers(inliers);
      ransac.getModelCoefficients(coefficients);
      model->optimizeModelCoefficients(inliers, coefficients, refined);
      model->selectWithinDistance(refined, prm.distance_threshold_m, inliers);
    }
    if (refined.size() == 4 && inliers.size() >= 3) {
      Eigen::Vector4f c = refined.head<4>();
      const float norm = c.head<3>().norm();
      if (std::isfinite(norm) && norm > 0.f) {
        c /= c.z() < 0.f ? -norm : norm;  // unit normal, oriented up
        CovarianceAccumulator fitted;
        for (const pcl::index_t i : inliers) {
          const float* p = points.xyz(static_cast<std::size_t>(i));
          fitted.add(p[0], p[1], p[2]);
        }
        plane_.normal = c.head<3>();
        plane_.d = c.w();
        plane_.centroid = fitted.mean().cast<float>();
        plane_.fit_point_count = fitted.count();
        plane_.status = std::fabs(plane_.height_at(0.f, 0.f) + prm.sensor_height_m) <=
                                RansacParams::kMaxHeightErrorM
                            ? AreaStatus::kFitted
                            : AreaStatus::kRejectedHeight;
      }
    }
  }

  // Ground: within the threshold of the plane, on either side (deeper below it is not ground).
  const bool accepted = plane_.status == AreaStatus::kFitted;
  const int threads = prm.num_threads > 0 ? prm.num_threads : omp_get_num_procs();
  result.ground.resize(entries.size());
  std::uint32_t non_finite = 0;
  const auto count = static_cast<std::int64_t>(entries.size());
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : non_finite)
  for (std::int64_t e = 0; e < count; ++e) {
    const float* p = points.xyz(static_cast<std::size_t>(entries[e]));
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    non_finite += finite ? 0u : 1u;
    result.ground[e] =
        finite && accepted &&
        std::fabs(plane_.signed_distance(p[0], p[1], p[2])) < prm.distance_threshold_m;
  }
  result.planes.assign(1, plane_);
  result.reference_normal = Eigen::Vector3f::UnitZ();
  result.non_finite_count = non_finite;
}

}  // namespace plane_ground

#define PLANE_GROUND_INSTANTIATE_RansacGroundFilter(T) \
  template class plane_ground::RansacGroundFilter<T>;
