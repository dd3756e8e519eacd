// Internal: the library's own .pcd reader, without PCL (not installed). PCL 1.13's PCDReader
// trusts its header and corrupts memory on a lying one (fuzz_pcd); this reader checks every header
// number and bounds every allocation by the size of the file. Its result mirrors
// pcl::PCLPointCloud2 field for field (pcd_reader.h converts), so the Python package reads .pcd
// files with it and no PCL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plane_ground::io::pcd {

/// One field of a point, as pcl::PCLPointField holds it (the same datatype numbers).
struct Field {
  enum Type : std::uint8_t {
    INT8 = 1,
    UINT8 = 2,
    INT16 = 3,
    UINT16 = 4,
    INT32 = 5,
    UINT32 = 6,
    FLOAT32 = 7,
    FLOAT64 = 8,
    INT64 = 9,
    UINT64 = 10
  };
  std::string name;  ///< "_" for padding, as PCL keeps it
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 0;
};

/// A decoded cloud, as pcl::PCLPointCloud2 holds it: packed points of point_step bytes.
struct Cloud {
  std::vector<Field> fields;
  std::uint32_t width = 0, height = 0, point_step = 0, row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_bigendian = false;
  bool is_dense = false;
};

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
/// The result is what pcl::PCDReader::read() returns for the file (as a Cloud): fields (padding
/// fields named "_" included, as PCL keeps them), offsets, point_step, row_step, width, height,
/// data. Where it differs: is_dense is false for any non-finite float value (PCL's ascii path
/// counts only "nan"); ascii 64-bit integers above 2^53 are exact (PCL's ascii path parses all but
/// a file's first value with atof()); a binary_compressed file with "_" fields (which PCL's writer
/// never produces) decodes with zeroed padding, point_step apart (PCL's reader misplaces such
/// points and writes past its buffer). Stricter than PCL: any malformed number, a repeated or
/// unknown header line, an ascii line with the wrong number of values, fewer points than promised
/// or a corrupt LZF block is an error, where PCL guesses, skips or reads out of bounds. A
/// VIEWPOINT's orientation is normalized (PCL keeps it as written); one of norm 0 is an error.
/// @throws std::runtime_error whose one-line message starts with `path`
Cloud read_pcd_file(const std::string& path, Viewpoint& viewpoint);

/// LZF decompression (the format of liblzf and pcl::lzfDecompress) of `in` into exactly
/// `out_size` bytes at `out`, every read and write bounds-checked.
/// @return an empty string on success, else what is wrong with the stream (one line)
std::string lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                           std::size_t out_size);

}  // namespace plane_ground::io::pcd
