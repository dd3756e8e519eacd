/// @file impl/filter_support.hpp
/// @brief What every ground filter's applyFilter shares: the core's view of a PCL cloud, and the
/// split of per-entry ground labels into kept and removed indices under PCL's negative flag.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <plane_ground/point_view.h>

namespace plane_ground::detail {

/// The cloud's x, y, z as a strided view (no copy).
template <typename PointT>
PointView view_of(const pcl::PointCloud<PointT>& cloud) {
  // The view reads y and z right after x: a custom point type laid out otherwise would be
  // segmented from the wrong numbers, so it must not compile.
  static_assert(offsetof(PointT, y) == offsetof(PointT, x) + sizeof(float) &&
                    offsetof(PointT, z) == offsetof(PointT, x) + 2 * sizeof(float),
                "plane_ground filters need x, y, z as three consecutive floats (PCL_ADD_POINT4D)");
  if (cloud.empty()) return {};
  return PointView(&cloud[0].x, cloud.size(), sizeof(PointT));
}

/// PCL's indices as the core's IndexSpan (no copy).
inline IndexSpan span_of(const pcl::Indices& indices) {
  static_assert(std::is_same_v<pcl::index_t, std::int32_t>,
                "plane_ground expects PCL built with 32-bit signed indices (the default)");
  return IndexSpan{indices.empty() ? nullptr : indices.data(), indices.size()};
}

/// Room past the last selected entry that select_entries() may write.
constexpr std::size_t kSelectOverhang = 8;

/// The entries whose label is non-zero (`ground`) or zero (not `ground`), in order, into `out`,
/// which has room for their number + kSelectOverhang; returns their number. A null `entries`
/// stands for 0..n-1. Branch-free, and 8 entries at a time where the CPU has AVX2 (same output).
std::size_t select_entries(const std::int32_t* entries, const std::uint8_t* labels, std::size_t n,
                           bool ground, std::int32_t* out);

/// The number of non-zero labels among `labels[0, n)`; 32 at a time where the CPU has AVX2.
std::size_t count_nonzero(const std::uint8_t* labels, std::size_t n);

/// Ground entries are kept (non-ground with `negative`); the others go to `removed` when asked.
/// Order follows `entries`, so the output is the same for any thread count. With
/// `entries_are_positions` (PCL's own 0..n-1 list) the entries are not read. The lists keep their
/// capacity across calls, and are counted first so that they grow only by what they lack (a
/// vector zero-fills what it grows by).
inline void split_indices(const pcl::Indices& entries, bool entries_are_positions,
                          const std::vector<std::uint8_t>& ground, bool negative,
                          bool extract_removed, pcl::Indices& kept, pcl::Indices& removed) {
  const std::size_t n = entries.size();
  const std::size_t ground_count = count_nonzero(ground.data(), n);
  auto fill = [&](pcl::Indices& list, std::size_t count, bool of_ground) {
    list.resize(count + kSelectOverhang);
    select_entries(entries_are_positions ? nullptr : entries.data(), ground.data(), n, of_ground,
                   list.data());
    list.resize(count);
  };
  const std::size_t kept_count = negative ? n - ground_count : ground_count;
  fill(kept, kept_count, !negative);
  if (extract_removed)
    fill(removed, n - kept_count, negative);
  else
    removed.clear();
}

/// Reports a failed segmentation the PCL way, naming the class and the public call that failed
/// ("[plane_ground::<class>::<method>] <what>").
inline void report_failure(const std::string& class_name, const char* method, const char* what) {
  PCL_ERROR("[plane_ground::%s::%s] %s\n", class_name.c_str(), method, what);
}

/// What a filter's applyFilter does when segmentation fails: report it the PCL way, then clear the
/// outputs. With keep-organized, PCL's applyFilter(PointCloud&) copies the input and blanks the
/// removed points, so "cleared" means every point of the cloud removed (an all-NaN cloud of the
/// same shape) rather than an empty list, which would hand the input back unchanged.
inline void fail_filter(const std::string& class_name, const char* what, std::size_t cloud_size,
                        bool keep_organized, pcl::Indices& kept, pcl::Indices& removed) {
  report_failure(class_name, "applyFilter", what);
  kept.clear();
  removed.clear();
  if (keep_organized)
    for (std::size_t i = 0; i < cloud_size; ++i) removed.push_back(static_cast<pcl::index_t>(i));
}

}  // namespace plane_ground::detail
