/// @file ground_filter_base.h
/// @brief What every plane_ground filter shares: the parameter setters, the last call's result,
/// PCL's applyFilter contract and segment() (both sides from one segmentation). A method only says
/// how it labels the points (labelEntries()).
///
/// Thread safety: one filter object must not be used from two threads at once (it reuses its
/// buffers across calls); separate filter objects are independent and may run concurrently.
#pragma once

#include <cstdint>
#include <exception>
#include <string>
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
///
/// For both sides of a scan, call segment(ground, non_ground) once rather than filter() twice with
/// setNegative() toggled: filter() segments the scan on every call.
///
/// Point types: the common PCL types (pcl::PointXYZ, PointXYZI, PointXYZRGB, PointXYZRGBA,
/// PointXYZL, PointXYZINormal, PointNormal) are precompiled in the library. Any other type whose
/// x, y, z (metres) are three consecutive floats, as PCL_ADD_POINT4D declares them, works too, a
/// PCL type or one of your own registered with POINT_CLOUD_REGISTER_POINT_STRUCT: include the
/// filter's impl header (e.g. <plane_ground/impl/gpf_ground_filter.hpp>) in the file that uses
/// it. That header also brings the PCL template definitions the filter needs, so
/// PCL_NO_PRECOMPILE is not needed.
///
/// @code
///   struct EIGEN_ALIGN16 MyPoint {
///     PCL_ADD_POINT4D;
///     float reflectivity;
///     PCL_MAKE_ALIGNED_OPERATOR_NEW
///   };
///   POINT_CLOUD_REGISTER_POINT_STRUCT(MyPoint, (float, x, x)(float, y, y)(float, z, z)
///                                              (float, reflectivity, reflectivity))
///   #include <plane_ground/impl/ransac_ground_filter.hpp>
///   plane_ground::RansacGroundFilter<MyPoint> filter;
/// @endcode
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

  /// Segments the input cloud once and gives both sides: `ground` gets the input's indices whose
  /// points are ground, `non_ground` all the others, each in the order of the input's indices.
  /// The input's indices are those given to setIndices(), or every point 0..size-1 when none were
  /// given. The two lists are disjoint and together hold exactly the input's indices (an index
  /// given twice is in them twice), so `ground` is what filter() returns and `non_ground` what
  /// filter() returns with setNegative(true), at the cost of one segmentation instead of two.
  /// setNegative() and setKeepOrganized() do not change what segment() returns; when the filter
  /// extracts removed indices, getRemovedIndices() afterwards holds what filter() would have
  /// removed (`non_ground`, or `ground` with setNegative(true)). getLabels(), getPlanes() and
  /// getResult() describe this call. Both lists keep their capacity, so reusing them across scans
  /// does not allocate.
  ///
  /// On failure (no input cloud, an index outside the cloud, ...) both lists are cleared, as are
  /// the removed indices and the result, and the error is reported with
  /// PCL_ERROR("[plane_ground::<class>::segment] ..."); nothing is thrown.
  ///
  /// @param[out] ground     indices of the ground points; must not be the same list as
  ///                        `non_ground`
  /// @param[out] non_ground indices of every other point (obstacles, non-finite points)
  void segment(pcl::Indices& ground, pcl::Indices& non_ground) {
    // The input is checked here rather than left to initCompute(), so that a missing cloud is
    // reported like every other failure. initCompute() sets PCL's fake 0..n-1 indices when none
    // were given.
    if (!this->input_ || !this->initCompute()) {
      failSegment("no input cloud (call setInputCloud() first)", ground, non_ground);
      return;
    }
    std::string error;
    if (labelIndices(error)) {
      detail::split_indices(*this->indices_, this->fake_indices_, result_.ground,
                            /*negative=*/false, /*extract_removed=*/true, ground, non_ground);
      if (this->extract_removed_indices_)
        *this->removed_indices_ = this->negative_ ? ground : non_ground;
    } else {
      failSegment(error.c_str(), ground, non_ground);
    }
    this->deinitCompute();
  }

  /// The ground labels of the last filter() or segment() call: one per entry of the input's
  /// indices, in their order (entry k labels index (*getIndices())[k], or point k when no indices
  /// were set), 1 for ground and 0 for not ground. Empty before the first call and after a call
  /// that failed. The same vector as getResult().ground.
  const std::vector<std::uint8_t>& getLabels() const { return result_.ground; }
  /// Every area's (region's) plane from the last filter() or segment() call; empty before the
  /// first call or after a call that failed. The order is the method's (see its class).
  const std::vector<Plane>& getPlanes() const { return result_.planes; }
  /// The whole result of the last filter() or segment() call: the per-entry ground labels
  /// (`ground`, see getLabels()), the planes, and the method's diagnostics.
  const SegmentationResult& getResult() const { return result_; }

 protected:
  GroundFilterBase(bool extract_removed_indices, const char* class_name)
      : Base(extract_removed_indices) {
    this->filter_name_ = class_name;
  }

  /// The method: one ground label per entry of `entries` (indices into `points`) into `result`.
  /// Throws (std::invalid_argument, ...) on input it cannot segment.
  virtual void labelEntries(const PointView& points, const pcl::Indices& entries,
                            SegmentationResult& result) = 0;
  /// Called when labelEntries() threw, after the result was cleared: drop per-call state.
  virtual void clearAfterFailure() {}

  using Base::applyFilter;  // keep PCL's applyFilter(PointCloud&), which handles keep-organized
  void applyFilter(pcl::Indices& indices) override {
    std::string error;
    if (!labelIndices(error)) {
      detail::fail_filter(this->getClassName(), error.c_str(), this->input_->size(),
                          this->keep_organized_, indices, *this->removed_indices_);
      return;
    }
    // PCL's own 0..n-1 list (no indices set): the entries are their positions, not read.
    detail::split_indices(*this->indices_, this->fake_indices_, result_.ground, this->negative_,
                          this->extract_removed_indices_, indices, *this->removed_indices_);
  }

  Params params_;
  SegmentationResult result_;

 private:
  // Labels every entry of `*indices_` into result_ (after initCompute()). On failure clears the
  // result and the method's per-call state, so that no stale planes outlive a failed call, and
  // returns false with the reason in `error`.
  bool labelIndices(std::string& error) {
    try {
      labelEntries(detail::view_of(*this->input_), *this->indices_, result_);
      return true;
    } catch (const std::exception& failure) {
      result_ = SegmentationResult{};
      clearAfterFailure();
      error = failure.what();
      return false;
    }
  }

  // segment()'s failure path: nothing of an earlier call may look like this call's output.
  void failSegment(const char* what, pcl::Indices& ground, pcl::Indices& non_ground) {
    ground.clear();
    non_ground.clear();
    this->removed_indices_->clear();
    result_ = SegmentationResult{};
    clearAfterFailure();
    detail::report_failure(this->getClassName(), "segment", what);
  }
};

}  // namespace plane_ground
