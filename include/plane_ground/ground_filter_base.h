/// @file ground_filter_base.h
/// @brief What every plane_ground filter shares: the parameter setters, the last call's result and
/// PCL's applyFilter contract. A method only says how it segments (segment()).
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <exception>
#include <vector>

#include <pcl/filters/filter_indices.h>

#include <plane_ground/ground_segmenter.h>
#include <plane_ground/plane.h>
#include <plane_ground/point_view.h>
#include <plane_ground/impl/filter_support.hpp>

namespace plane_ground {

/// Base of PlaneFitGroundFilter, RansacGroundFilter and GpfGroundFilter. `Params` is the method's
/// parameter struct: it has sensor_height_m, distance_threshold_m, num_threads and validate().
///
/// applyFilter() iterates `*indices_` (never 0..size), keeps ground entries (non-ground ones with
/// setNegative(true)), fills the removed indices when asked, and so PCL's own
/// applyFilter(PointCloud&) gives setKeepOrganized(true). Errors are reported with
/// PCL_ERROR("[plane_ground::<class>::applyFilter] ...") and the outputs cleared.
template <typename PointT, typename Params>
class GroundFilterBase : public pcl::FilterIndices<PointT> {
 protected:
  using Base = pcl::FilterIndices<PointT>;

 public:
  /// Replaces every parameter. @throws std::invalid_argument naming the bad field.
  void setParams(const Params& params) {
    params.validate();
    params_ = params;
  }
  const Params& getParams() const { return params_; }

  /// Sensor height above the ground (metres). @throws std::invalid_argument unless the method
  /// accepts it: finite for PlaneFitGroundFilter (0 and negative included: a frame whose origin is
  /// on or under the ground), finite and > 0 for the baselines.
  void setSensorHeight(float height_m) {
    Params params = params_;
    params.sensor_height_m = height_m;
    setParams(params);
  }
  float getSensorHeight() const { return params_.sensor_height_m; }
  /// Classification distance from the ground plane (metres). @throws std::invalid_argument unless
  /// finite and > 0.
  void setDistanceThreshold(float distance_m) {
    Params params = params_;
    params.distance_threshold_m = distance_m;
    setParams(params);
  }
  float getDistanceThreshold() const { return params_.distance_threshold_m; }
  /// OpenMP threads (0 = all cores). @throws std::invalid_argument if negative.
  void setNumberOfThreads(int threads) {
    Params params = params_;
    params.num_threads = threads;
    setParams(params);
  }
  int getNumberOfThreads() const { return params_.num_threads; }

  /// Every area's (region's) plane from the last filter() call; empty before the first call or
  /// after a call that failed. The order is the method's (see its class).
  const std::vector<Plane>& getPlanes() const { return result_.planes; }
  /// The whole result of the last call: per-entry ground labels (in `*indices_` order), planes.
  const SegmentationResult& getResult() const { return result_; }

 protected:
  GroundFilterBase(bool extract_removed_indices, const char* class_name)
      : Base(extract_removed_indices) {
    this->filter_name_ = class_name;
  }

  /// The method: one ground label per entry of `entries` (indices into `points`) into `result`.
  /// Throws (std::invalid_argument, ...) on input it cannot segment.
  virtual void segment(const PointView& points, const pcl::Indices& entries,
                       SegmentationResult& result) = 0;
  /// Called when segment() threw, after the result was cleared: drop per-call state.
  virtual void clearAfterFailure() {}

  using Base::applyFilter;  // keep PCL's applyFilter(PointCloud&), which handles keep-organized
  void applyFilter(pcl::Indices& indices) override {
    try {
      segment(detail::view_of(*this->input_), *this->indices_, result_);
    } catch (const std::exception& error) {
      result_ = SegmentationResult{};
      clearAfterFailure();
      detail::fail_filter(this->getClassName(), error.what(), this->input_->size(),
                          this->keep_organized_, indices, *this->removed_indices_);
      return;
    }
    // PCL's own 0..n-1 list (no indices set): the entries are their positions, not read.
    detail::split_indices(*this->indices_, this->fake_indices_, result_.ground, this->negative_,
                          this->extract_removed_indices_, indices, *this->removed_indices_);
  }

  Params params_;
  SegmentationResult result_;
};

}  // namespace plane_ground
