// Internal: the library's own .pcd reader (read_cloud() uses it; not installed). PCL 1.13's
// PCDReader trusts its header and corrupts memory on a lying one (fuzz_pcd); this reader checks
// every header number, bounds every allocation by the size of the file, and returns the
// pcl::PCLPointCloud2 PCL's reader returns for the same well-formed file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <pcl/PCLPointCloud2.h>

namespace plane_ground::io::pcd {

/// A file's VIEWPOINT (the sensor's pose in the cloud's frame), as PCL's reader returns it and as a
/// pcl::PointCloud carries it: origin (tx, ty, tz, 0) and orientation (qw, qx, qy, qz), here
/// normalized. PCL's defaults (0, the identity) when the file has no VIEWPOINT line.
struct Viewpoint {
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
};

/// Reads a .pcd file: DATA ascii, binary or binary_compressed (PCD v0.7 header; VERSION and
/// VIEWPOINT optional, COUNT defaults to 1, a missing WIDTH is POINTS with HEIGHT 1).
///
/// The result is what pcl::PCDReader::read() returns for the file: fields (padding fields named
/// "_" included, as PCL keeps them), offsets, point_step, row_step, width, height, data. Where it
/// differs: is_dense is false for any non-finite float value (PCL's ascii path counts only "nan");
/// ascii 64-bit integers above 2^53 are exact (PCL's ascii path parses all but a file's first value
/// with atof()); a binary_compressed file with "_" fields (which PCL's writer never produces)
/// decodes with zeroed padding, point_step apart (PCL's reader misplaces such points and writes
/// past its buffer).
/// Stricter than PCL: any malformed number, a repeated or unknown header line, an ascii line with
/// the wrong number of values, fewer points than promised or a corrupt LZF block is an error,
/// where PCL guesses, skips or reads out of bounds.
/// A VIEWPOINT's orientation is normalized (PCL keeps it as written); one of norm 0 is an error.
/// @throws std::runtime_error whose one-line message starts with `path`
pcl::PCLPointCloud2 read_pcd(const std::string& path);

/// The same, and the file's VIEWPOINT into `viewpoint`.
pcl::PCLPointCloud2 read_pcd(const std::string& path, Viewpoint& viewpoint);

/// LZF decompression (the format of liblzf and pcl::lzfDecompress) of `in` into exactly
/// `out_size` bytes at `out`, every read and write bounds-checked.
/// @return an empty string on success, else what is wrong with the stream (one line)
std::string lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                           std::size_t out_size);

}  // namespace plane_ground::io::pcd
