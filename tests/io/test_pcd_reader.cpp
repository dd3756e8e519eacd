// The library's own .pcd reader (src/io/pcd_reader.h): every file pcl::PCDWriter writes (ascii,
// binary, binary_compressed; many field layouts) reads back exactly as pcl::PCDReader returns it,
// and every malformed header, body or LZF block is a std::runtime_error naming the file and the
// problem. The older bad-file cases (and fuzz_pcd's findings in PCL's parser) are in
// tests/io/test_bad_files.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <plane_ground/io/clouds.h>

#include "io/pcd_reader.h"
#include "scratch_dir_test.h"

namespace {

namespace fs = std::filesystem;
using plane_ground::io::pcd::lzf_decompress;
using plane_ground::io::pcd::read_pcd;

class PcdReader : public plane_ground::test::ScratchDirTest {
 protected:
  PcdReader() : ScratchDirTest("plane_ground_pcd_reader") {}

  // Reads `file` with PCL's reader and ours and expects the same cloud.
  static void expect_same_as_pcl(const std::string& file) {
    SCOPED_TRACE(file);
    pcl::PCLPointCloud2 expected;
    pcl::PCDReader reader;
    ASSERT_EQ(reader.read(file, expected), 0);
    const pcl::PCLPointCloud2 actual = read_pcd(file);
    ASSERT_EQ(actual.fields.size(), expected.fields.size());
    for (std::size_t f = 0; f < expected.fields.size(); ++f) {
      SCOPED_TRACE("field " + std::to_string(f));
      EXPECT_EQ(actual.fields[f].name, expected.fields[f].name);
      EXPECT_EQ(actual.fields[f].offset, expected.fields[f].offset);
      EXPECT_EQ(int{actual.fields[f].datatype}, int{expected.fields[f].datatype});
      EXPECT_EQ(actual.fields[f].count, expected.fields[f].count);
    }
    EXPECT_EQ(actual.width, expected.width);
    EXPECT_EQ(actual.height, expected.height);
    EXPECT_EQ(actual.point_step, expected.point_step);
    EXPECT_EQ(actual.row_step, expected.row_step);
    EXPECT_EQ(actual.is_bigendian, expected.is_bigendian);
    EXPECT_EQ(actual.is_dense, expected.is_dense);
    ASSERT_EQ(actual.data.size(), expected.data.size());
    std::size_t first = 0;
    while (first < actual.data.size() && actual.data[first] == expected.data[first]) ++first;
    EXPECT_EQ(first, actual.data.size())
        << "data bytes differ from byte " << first << " (point "
        << first / std::max<std::uint32_t>(actual.point_step, 1) << ", byte "
        << first % std::max<std::uint32_t>(actual.point_step, 1) << ")";
  }

  // Every encoding of `cloud` through the templated writer and through the PCLPointCloud2 writer
  // (whose binary form adds "_" padding fields for the gaps of the point struct).
  template <typename PointT>
  void expect_round_trips(const pcl::PointCloud<PointT>& cloud, const std::string& name) {
    pcl::PCDWriter writer;
    ASSERT_EQ(writer.writeASCII(path(name + "_a.pcd"), cloud, 9), 0);
    ASSERT_EQ(writer.writeBinary(path(name + "_b.pcd"), cloud), 0);
    ASSERT_EQ(writer.writeBinaryCompressed(path(name + "_c.pcd"), cloud), 0);
    pcl::PCLPointCloud2 blob;
    pcl::toPCLPointCloud2(cloud, blob);
    expect_blob_round_trips(blob, name + "_blob");
    for (const char* kind : {"_a.pcd", "_b.pcd", "_c.pcd"}) expect_same_as_pcl(path(name + kind));
  }

  void expect_blob_round_trips(const pcl::PCLPointCloud2& blob, const std::string& name) {
    pcl::PCDWriter writer;
    const Eigen::Vector4f origin(1.5f, -2.f, 0.25f, 0.f);
    const Eigen::Quaternionf orientation(0.5f, 0.5f, -0.5f, 0.5f);
    ASSERT_EQ(writer.writeASCII(path(name + "_a.pcd"), blob, origin, orientation, 8), 0);
    ASSERT_EQ(writer.writeBinary(path(name + "_b.pcd"), blob, origin, orientation), 0);
    ASSERT_EQ(writer.writeBinaryCompressed(path(name + "_c.pcd"), blob, origin, orientation), 0);
    for (const char* kind : {"_a.pcd", "_b.pcd", "_c.pcd"}) expect_same_as_pcl(path(name + kind));
  }
};

// As plane_ground::test::expect_error, and the message starts with `file` and is one line.
template <typename Call>
void expect_error(Call&& call, const std::string& file, const std::string& problem) {
  const std::string what = plane_ground::test::expect_error(call, file, problem);
  if (what.empty()) return;  // already reported
  EXPECT_EQ(what.rfind(file + ": ", 0), 0u) << "'" << what << "' does not start with " << file;
  EXPECT_EQ(what.find('\n'), std::string::npos) << "'" << what << "' is not one line";
}

std::uint32_t next_random(std::uint32_t& state) {
  state = state * 1664525u + 1013904223u;
  return state;
}
float random_float(std::uint32_t& state, float scale) {
  return (static_cast<float>(next_random(state) >> 8) / static_cast<float>(1u << 24) - 0.5f) *
         scale;
}

template <typename PointT>
void fill_xyz(pcl::PointCloud<PointT>& cloud, std::size_t n, std::uint32_t seed) {
  cloud.clear();
  for (std::size_t i = 0; i < n; ++i) {
    PointT p;
    p.x = random_float(seed, 80.f);
    p.y = random_float(seed, 80.f);
    p.z = random_float(seed, 4.f);
    cloud.push_back(p);
  }
}

std::string u32(std::uint32_t v) {
  std::string bytes(4, '\0');
  std::memcpy(bytes.data(), &v, 4);
  return bytes;
}
std::string floats(const std::vector<float>& values) {
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

// x y z float32, `points` points, `extra` lines before DATA.
std::string header(const std::string& data, int points, const std::string& extra = "") {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\n" + extra + "DATA " + data + "\n";
}

TEST_F(PcdReader, XyzLayoutsReadAsPclReadsThem) {
  pcl::PointCloud<pcl::PointXYZ> xyz;
  fill_xyz(xyz, 57, 1);
  expect_round_trips(xyz, "xyz");

  pcl::PointCloud<pcl::PointXYZI> xyzi;
  fill_xyz(xyzi, 64, 2);
  std::uint32_t state = 7;
  for (auto& p : xyzi) p.intensity = static_cast<float>(next_random(state) % 256);
  expect_round_trips(xyzi, "xyzi");

  // rgb packed in a float (PCL's writer declares it TYPE U, so both readers give UINT32),
  // including colours whose bit pattern is a NaN float.
  pcl::PointCloud<pcl::PointXYZRGB> xyzrgb;
  fill_xyz(xyzrgb, 33, 3);
  for (auto& p : xyzrgb) p.rgba = next_random(state) | 0xFF000000u;
  xyzrgb[4].rgba = 0xFFFFFFFFu;
  expect_round_trips(xyzrgb, "xyzrgb");

  // Organized 8 x 6 with NaN returns.
  pcl::PointCloud<pcl::PointXYZI> organized;
  fill_xyz(organized, 48, 4);
  organized.width = 8;
  organized.height = 6;
  organized.is_dense = false;
  for (std::size_t i : {0u, 9u, 47u})
    organized[i].x = organized[i].y = organized[i].z = std::numeric_limits<float>::quiet_NaN();
  expect_round_trips(organized, "organized");

  // A field with COUNT 33 and no x, y, z.
  pcl::PointCloud<pcl::FPFHSignature33> fpfh;
  for (int i = 0; i < 9; ++i) {
    pcl::FPFHSignature33 s;
    for (float& h : s.histogram) h = random_float(state, 100.f);
    fpfh.push_back(s);
  }
  expect_round_trips(fpfh, "fpfh");

  // XYZ + normal + curvature: PCL's struct has gaps ("_" fields in the binary blob files).
  pcl::PointCloud<pcl::PointNormal> normals;
  fill_xyz(normals, 21, 5);
  for (auto& p : normals) {
    p.normal_x = random_float(state, 2.f);
    p.curvature = random_float(state, 1.f);
  }
  expect_round_trips(normals, "normals");
}

TEST_F(PcdReader, EveryFieldTypeWithPaddingReadsAsPclReadsIt) {
  // Every type PCL's PCD format stores, at offsets with gaps (padding) and a tail of padding;
  // organized 7 x 5 with NaN and extreme values.
  struct Spec {
    const char* name;
    std::uint8_t type;
    std::uint32_t count;
    std::uint32_t offset;
  };
  using F = pcl::PCLPointField;
  const Spec specs[] = {
      {"x", F::FLOAT64, 1, 0},       {"y", F::FLOAT64, 1, 8},  {"z", F::FLOAT64, 1, 16},
      {"ring", F::UINT8, 1, 24},     {"t", F::INT16, 1, 26},   {"label", F::UINT32, 1, 28},
      {"normal", F::FLOAT32, 3, 32}, {"i8", F::INT8, 1, 44},   {"u16", F::UINT16, 2, 48},
      {"i32", F::INT32, 1, 52},      {"i64", F::INT64, 1, 56}, {"u64", F::UINT64, 1, 64}};
  pcl::PCLPointCloud2 blob;
  for (const Spec& s : specs) {
    pcl::PCLPointField f;
    f.name = s.name;
    f.datatype = s.type;
    f.count = s.count;
    f.offset = s.offset;
    blob.fields.push_back(f);
  }
  blob.point_step = 80;  // 72 bytes of fields, 8 of tail padding
  blob.width = 7;
  blob.height = 5;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = false;
  blob.data.assign(std::size_t{blob.point_step} * 35, 0);
  std::uint32_t state = 11;
  for (int i = 0; i < 35; ++i) {
    std::uint8_t* p = blob.data.data() + std::size_t{blob.point_step} * i;
    const double xyz[3] = {random_float(state, 1e4f) * 1.0001, random_float(state, 10.f) * 0.1,
                           i == 3 ? std::numeric_limits<double>::quiet_NaN() : 1e-300 * i};
    std::memcpy(p, xyz, sizeof(xyz));
    p[24] = static_cast<std::uint8_t>(i * 37);
    const std::int16_t t = static_cast<std::int16_t>(i % 2 ? -32768 + i : 32767 - i);
    std::memcpy(p + 26, &t, 2);
    const std::uint32_t label = i == 0 ? 0xFFFFFFFFu : next_random(state);
    std::memcpy(p + 28, &label, 4);
    const float normal[3] = {random_float(state, 2.f), i == 5 ? -0.f : 1.f,
                             i == 6 ? std::numeric_limits<float>::quiet_NaN() : 0.5f};
    std::memcpy(p + 32, normal, sizeof(normal));
    const std::int8_t i8 = static_cast<std::int8_t>(i % 3 == 0 ? -128 : 127 - i);
    std::memcpy(p + 44, &i8, 1);
    const std::uint16_t u16[2] = {static_cast<std::uint16_t>(65535 - i),
                                  static_cast<std::uint16_t>(i)};
    std::memcpy(p + 48, u16, 4);
    const std::int32_t i32 = i % 2 ? std::numeric_limits<std::int32_t>::min() + 1 : 123456789;
    std::memcpy(p + 52, &i32, 4);
    const std::int64_t i64 = i % 2 ? std::numeric_limits<std::int64_t>::min() : -42;
    std::memcpy(p + 56, &i64, 8);
    // PCL's ascii reader parses all but a file's first value with atof() (its stream keeps the
    // eofbit of the first): 64-bit integers above 2^53 would not compare. Ours reads those
    // exactly (BadAsciiBodiesAreErrors).
    const std::uint64_t u64 = (std::uint64_t{1} << 53) - static_cast<std::uint64_t>(i);
    std::memcpy(p + 64, &u64, 8);
  }
  expect_blob_round_trips(blob, "every_type");

  // The binary file carries the padding as "_" fields, and both readers keep them.
  const pcl::PCLPointCloud2 back = read_pcd(path("every_type_b.pcd"));
  int padding = 0;
  for (const auto& f : back.fields) padding += f.name == "_";
  EXPECT_EQ(padding, 3);  // after ring, after i8, and the tail
  EXPECT_EQ(back.point_step, 80u);
  // The compressed and ascii files have no padding: the points come back packed.
  EXPECT_EQ(read_pcd(path("every_type_c.pcd")).point_step, 68u);
}

TEST_F(PcdReader, LargeAndRepetitiveCloudsDecompressAsPclDoes) {
  // Long LZF back-references (a constant cloud) and many short ones (a random cloud).
  pcl::PointCloud<pcl::PointXYZI> constant;
  fill_xyz(constant, 1, 9);
  constant.resize(5000, constant[0]);
  expect_round_trips(constant, "constant");
  pcl::PointCloud<pcl::PointXYZI> random;
  fill_xyz(random, 20000, 10);
  expect_round_trips(random, "random");
}

TEST_F(PcdReader, EmptyCloudsReadAsPclReadsThem) {
  pcl::PointCloud<pcl::PointXYZ> empty;
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeASCII(path("empty_a.pcd"), empty), 0);
  ASSERT_EQ(writer.writeBinary(path("empty_b.pcd"), empty), 0);
  ASSERT_EQ(writer.writeBinaryCompressed(path("empty_c.pcd"), empty), 0);
  for (const char* name : {"empty_a.pcd", "empty_b.pcd", "empty_c.pcd"}) {
    expect_same_as_pcl(path(name));
    // read_cloud() itself refuses a cloud without points.
    expect_error([&] { plane_ground::io::read_cloud(path(name)); }, path(name), "holds no points");
  }
}

TEST_F(PcdReader, ViewpointIsReturnedAsPclReturnsIt) {
  // VIEWPOINT tx ty tz qw qx qy qz: origin (tx, ty, tz, 0), orientation (qw, qx, qy, qz).
  write("view.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
        "VIEWPOINT 0.5 -1 1.73 0.5 0.5 0.5 0.5\nPOINTS 1\nDATA ascii\n1 2 3\n");
  plane_ground::io::pcd::Viewpoint viewpoint;
  read_pcd(path("view.pcd"), viewpoint);
  EXPECT_EQ(viewpoint.origin, Eigen::Vector4f(0.5f, -1.f, 1.73f, 0.f));
  EXPECT_EQ(viewpoint.orientation.coeffs(), Eigen::Vector4f(0.5f, 0.5f, 0.5f, 0.5f));  // x y z w
  pcl::PCLPointCloud2 by_pcl;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  ASSERT_EQ(pcl::PCDReader().read(path("view.pcd"), by_pcl, origin, orientation, version), 0);
  EXPECT_EQ(viewpoint.origin, origin);
  EXPECT_EQ(viewpoint.orientation.coeffs(), orientation.coeffs());
  // Without a VIEWPOINT line: PCL's defaults.
  write("no_view.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
  viewpoint.origin.setOnes();
  read_pcd(path("no_view.pcd"), viewpoint);
  EXPECT_EQ(viewpoint.origin, Eigen::Vector4f::Zero());
  EXPECT_EQ(viewpoint.orientation.coeffs(), Eigen::Quaternionf::Identity().coeffs());
}

TEST_F(PcdReader, HandWrittenHeadersFollowTheFormat) {
  // No VERSION, VIEWPOINT or COUNT, comments, blank lines, CRLF line ends, tabs, nan and inf,
  // no WIDTH (WIDTH = POINTS, HEIGHT 1), trailing lines after the points.
  write("loose.pcd",
        "# a comment\r\n\r\nFIELDS x\ty z\r\nSIZE 4 4 8\r\nTYPE F F F\r\n  # another\r\n"
        "POINTS 3\r\nDATA ascii\r\n1 2 3\r\n\r\nnan -inf 1e-300\r\n4.5 inf -0\r\nextra line\r\n");
  const pcl::PCLPointCloud2 cloud = read_pcd(path("loose.pcd"));
  EXPECT_EQ(cloud.width, 3u);
  EXPECT_EQ(cloud.height, 1u);
  EXPECT_EQ(cloud.point_step, 16u);
  EXPECT_FALSE(cloud.is_dense);
  float x1, y1;
  double z1;
  std::memcpy(&x1, cloud.data.data() + 16, 4);
  std::memcpy(&y1, cloud.data.data() + 20, 4);
  std::memcpy(&z1, cloud.data.data() + 24, 8);
  EXPECT_TRUE(std::isnan(x1));
  EXPECT_EQ(y1, -std::numeric_limits<float>::infinity());
  EXPECT_EQ(z1, 1e-300);

  // WIDTH without POINTS; HEIGHT defaults to 1; DATA at the very end of the file (no newline)
  // with zero points.
  write("no_points_line.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA binary\n" +
                                  floats({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(read_pcd(path("no_points_line.pcd")).width, 2u);
  write("zero.pcd", "FIELDS x\nSIZE 4\nTYPE F\nWIDTH 0\nHEIGHT 0\nPOINTS 0\nDATA binary");
  EXPECT_EQ(read_pcd(path("zero.pcd")).data.size(), 0u);

  // No points, but 2000 fields of COUNT 1000000: nothing is allocated from the counts.
  std::string names, sizes, types, counts;
  for (int i = 0; i < 2000; ++i) {
    names += " x";
    sizes += " 1";
    types += " U";
    counts += " 1000000";
  }
  write("wide.pcd", "FIELDS" + names + "\nSIZE" + sizes + "\nTYPE" + types + "\nCOUNT" + counts +
                        "\nPOINTS 0\nDATA ascii\n");
  EXPECT_EQ(read_pcd(path("wide.pcd")).point_step, 2000000000u);

  // Bytes after the binary points (PCL's own PCLPointCloud2 writer leaves a page of them) are
  // ignored.
  write("tail.pcd", header("binary", 1) + floats({7, 8, 9}) + std::string(100, '\0'));
  EXPECT_EQ(read_pcd(path("tail.pcd")).data.size(), 12u);

  // A padding field in an ascii file: its values are skipped, its bytes stay zero.
  write("ascii_pad.pcd",
        "FIELDS x _ y\nSIZE 4 1 4\nTYPE F U F\nCOUNT 1 3 1\nPOINTS 1\nDATA ascii\n1 9 9 9 2\n");
  const pcl::PCLPointCloud2 pad = read_pcd(path("ascii_pad.pcd"));
  ASSERT_EQ(pad.point_step, 11u);
  EXPECT_EQ(pad.data[4] | pad.data[5] | pad.data[6], 0);
}

TEST_F(PcdReader, PaddingInACompressedBlockIsNotStored) {
  // PCL's writer never writes "_" fields in a compressed file; ours reads them as padding that is
  // not in the block: x, y stored field-major, the 2 padding bytes zero.
  const float xs[2] = {1.f, 2.f}, ys[2] = {3.f, 4.f};
  std::string planes(16, '\0');
  std::memcpy(planes.data(), xs, 8);
  std::memcpy(planes.data() + 8, ys, 8);
  const std::string block = std::string(1, '\x0f') + planes;  // one literal run of 16 bytes
  write("pad_c.pcd",
        "FIELDS x _ y\nSIZE 4 1 4\nTYPE F U F\nCOUNT 1 2 1\nPOINTS 2\n"
        "DATA binary_compressed\n" +
            u32(static_cast<std::uint32_t>(block.size())) + u32(16) + block);
  const pcl::PCLPointCloud2 cloud = read_pcd(path("pad_c.pcd"));
  ASSERT_EQ(cloud.point_step, 10u);
  ASSERT_EQ(cloud.data.size(), 20u);
  float x1, y1;
  std::memcpy(&x1, cloud.data.data() + 10, 4);
  std::memcpy(&y1, cloud.data.data() + 16, 4);
  EXPECT_EQ(x1, 2.f);
  EXPECT_EQ(y1, 4.f);
  EXPECT_EQ(cloud.data[14] | cloud.data[15], 0);
}

TEST(Lzf, DecodesLiteralsAndOverlappingBackReferences) {
  // "ab" literal, then a back-reference of 7 bytes from 2 back (overlapping): "ababababa".
  const std::uint8_t in[] = {0x01, 'a', 'b', (5 << 5) | 0, 0x01};
  std::uint8_t out[9];
  EXPECT_EQ(lzf_decompress(in, sizeof(in), out, sizeof(out)), "");
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 9), "ababababa");
  // A long back-reference: 7 + 250 + 2 = 259 copies of 'z'.
  const std::uint8_t long_in[] = {0x00, 'z', (7 << 5) | 0, 250, 0x00};
  std::vector<std::uint8_t> long_out(260);
  EXPECT_EQ(lzf_decompress(long_in, sizeof(long_in), long_out.data(), long_out.size()), "");
  EXPECT_EQ(long_out[259], 'z');
  // Nothing in, nothing out.
  EXPECT_EQ(lzf_decompress(nullptr, 0, nullptr, 0), "");
}

TEST(Lzf, RejectsEveryMalformedStream) {
  std::uint8_t out[16];
  auto error = [&](std::vector<std::uint8_t> in, std::size_t out_size) {
    return lzf_decompress(in.data(), in.size(), out, out_size);
  };
  // A back-reference reaching before the start of the output.
  EXPECT_NE(error({0x00, 'a', (1 << 5) | 0, 0x01}, 4).find("reaches 2 bytes back"),
            std::string::npos);
  EXPECT_NE(error({(1 << 5) | 0, 0x00}, 4).find("reaches 1 bytes back"), std::string::npos);
  // Output longer than declared: by a literal, by a back-reference.
  EXPECT_NE(error({0x03, 'a', 'b', 'c', 'd'}, 3).find("output longer"), std::string::npos);
  EXPECT_NE(error({0x00, 'a', (1 << 5) | 0, 0x00}, 3).find("output longer"), std::string::npos);
  // Output shorter than declared.
  EXPECT_NE(error({0x01, 'a', 'b'}, 4).find("shorter than the declared 4"), std::string::npos);
  // A literal run or a back-reference cut off by the end of the block.
  EXPECT_NE(error({0x05, 'a', 'b'}, 6).find("passes the end of the block"), std::string::npos);
  EXPECT_NE(error({0x00, 'a', (7 << 5) | 0}, 16).find("cut off"), std::string::npos);
  EXPECT_NE(error({0x00, 'a', (7 << 5) | 0, 3}, 16).find("cut off"), std::string::npos);
  EXPECT_NE(error({0x00, 'a', (2 << 5) | 0}, 16).find("cut off"), std::string::npos);
}

TEST_F(PcdReader, BadHeaderLinesAreErrors) {
  struct Case {
    const char* name;
    std::string bytes;
    const char* problem;
  };
  const std::string f = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const std::string pts = "WIDTH 1\nHEIGHT 1\nPOINTS 1\n";
  const std::string body = "DATA ascii\n1 2 3\n";
  const std::vector<Case> cases = {
      {"no_data.pcd", f + pts, "no DATA line: the header ends with the file"},
      {"long_header.pcd", f + std::string(70000, '#'), "no DATA line in the first 65536 bytes"},
      {"long_comments.pcd", std::string(70000, '\n') + f + pts + body,
       "no DATA line in the first 65536 bytes"},
      {"unknown_key.pcd", f + "COLOUR red\n" + pts + body, "'COLOUR' is not a PCD header key"},
      {"key_prefix.pcd", "FIELDSX x\n" + pts + body, "'FIELDSX' is not a PCD header key"},
      {"two_widths.pcd", f + "WIDTH 1\n" + pts + body, "line 5: two WIDTH lines"},
      {"two_fields.pcd", f + "COLUMNS x y z\n" + pts + body, "two FIELDS lines"},
      {"two_versions.pcd", "VERSION 0.7\nVERSION .7\n" + f + pts + body, "two VERSION lines"},
      {"no_fields.pcd", "SIZE 4\nTYPE F\n" + pts + body, "no FIELDS line"},
      {"empty_fields.pcd", "FIELDS\n" + pts + body, "FIELDS lists no fields"},
      {"no_size.pcd", "FIELDS x\nTYPE F\n" + pts + body, "no SIZE line"},
      {"no_type.pcd", "FIELDS x\nSIZE 4\n" + pts + body, "no TYPE line"},
      {"short_type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F\n" + pts + body,
       "FIELDS, SIZE and TYPE list 3, 3, 2 entries"},
      {"long_count.pcd", f + "COUNT 1 1 1 1\n" + pts + body,
       "FIELDS, SIZE, TYPE and COUNT list 3, 3, 3, 4 entries"},
      {"size_3.pcd", "FIELDS x y z\nSIZE 4 3 4\nTYPE F F F\n" + pts + body,
       "SIZE of field 1 ('3') is not 1, 2, 4 or 8"},
      {"size_sign.pcd", "FIELDS x y z\nSIZE 4 +4 4\nTYPE F F F\n" + pts + body,
       "SIZE of field 1 ('+4')"},
      {"size_text.pcd", "FIELDS x y z\nSIZE 4 4x 4\nTYPE F F F\n" + pts + body,
       "SIZE of field 1 ('4x')"},
      {"float_2.pcd", "FIELDS x y z\nSIZE 4 2 4\nTYPE F F F\n" + pts + body,
       "field 'y' has TYPE F and SIZE 2"},
      {"type_b.pcd", "FIELDS x y z\nSIZE 4 1 4\nTYPE F B F\n" + pts + body,
       "TYPE of field 1 ('B') is not I, U or F"},
      {"type_word.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F Float F\n" + pts + body,
       "TYPE of field 1 ('Float')"},
      {"count_0.pcd", f + "COUNT 1 0 1\n" + pts + body, "COUNT of field 1 ('0') is not in"},
      {"count_big.pcd", f + "COUNT 1 1000001 1\n" + pts + body,
       "COUNT of field 1 ('1000001') is not in [1, 1000000]"},
      {"count_neg.pcd", f + "COUNT 1 -1 1\n" + pts + body, "COUNT of field 1 ('-1')"},
      {"width_overflow.pcd", f + "WIDTH 4294967296\nHEIGHT 1\nPOINTS 1\n" + body,
       "WIDTH '4294967296' is not a whole number in [0, 4294967295]"},
      {"width_neg.pcd", f + "WIDTH -1\nHEIGHT 1\nPOINTS 1\n" + body, "WIDTH '-1'"},
      {"width_two.pcd", f + "WIDTH 1 1\nHEIGHT 1\nPOINTS 1\n" + body,
       "WIDTH needs one value, found 2"},
      {"height_text.pcd", f + "WIDTH 1\nHEIGHT one\nPOINTS 1\n" + body, "HEIGHT 'one'"},
      {"points_overflow.pcd", f + "WIDTH 1\nHEIGHT 1\nPOINTS 18446744073709551616\n" + body,
       "POINTS '18446744073709551616' is not a whole number"},
      {"points_float.pcd", f + "WIDTH 1\nHEIGHT 1\nPOINTS 1.0\n" + body, "POINTS '1.0'"},
      {"points_mismatch.pcd", f + "WIDTH 2\nHEIGHT 3\nPOINTS 5\n" + body,
       "POINTS 5 is not WIDTH x HEIGHT = 2 x 3"},
      {"height_no_width.pcd", f + "HEIGHT 2\nPOINTS 2\n" + body, "HEIGHT 2 without a WIDTH"},
      {"no_points.pcd", f + "HEIGHT 1\n" + body, "neither POINTS nor WIDTH"},
      {"viewpoint_6.pcd", f + "VIEWPOINT 0 0 0 1 0 0\n" + pts + body,
       "VIEWPOINT needs 7 values (tx ty tz qw qx qy qz), found 6"},
      {"viewpoint_nan.pcd", f + "VIEWPOINT 0 0 nan 1 0 0 0\n" + pts + body,
       "VIEWPOINT value 'nan' is not a finite number"},
      {"viewpoint_zero_q.pcd", f + "VIEWPOINT 1 2 3 0 0 0 0\n" + pts + body,
       "VIEWPOINT orientation (qw qx qy qz) is zero, not a rotation"},
      {"data_two.pcd", f + pts + "DATA ascii binary\n1 2 3\n", "DATA needs one value, found 2"},
      {"data_kind.pcd", f + pts + "DATA Binary\n1 2 3\n",
       "DATA 'Binary' is not ascii, binary or binary_compressed"},
      {"binary_garbage.pcd", std::string("\x89PNG\r\n\x1a\n\0\0", 10),
       "'?PNG' is not a PCD header key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write(c.name, c.bytes);
    expect_error([&] { read_pcd(path(c.name)); }, path(c.name), "not a valid PCD file");
    expect_error([&] { read_pcd(path(c.name)); }, path(c.name), c.problem);
    // Through read_cloud() too: the same message.
    expect_error([&] { plane_ground::io::read_cloud(path(c.name)); }, path(c.name), c.problem);
  }
}

TEST_F(PcdReader, BadAsciiBodiesAreErrors) {
  struct Case {
    const char* name;
    std::string bytes;
    const char* problem;
  };
  const std::string ints =
      "FIELDS x a b c d\nSIZE 4 1 2 4 8\nTYPE F U I U I\nPOINTS 2\nDATA ascii\n";
  const std::vector<Case> cases = {
      {"few_lines.pcd", header("ascii", 3) + "1 2 3\n4 5 6\n" + std::string(10, ' '),
       "truncated: the ascii data ends after 2 of 3 points"},
      {"few_values.pcd", header("ascii", 2) + "1 2 3\n4 5\n",
       "ascii point 1 (line 13) has 2 values, expected 3"},
      {"many_values.pcd", header("ascii", 2) + "1 2 3 4\n4 5 6\n",
       "ascii point 0 (line 12) has 4 values, expected 3"},
      {"float_text.pcd", header("ascii", 1) + "1 two 3\n",
       "field 'y': 'two' is not a value of TYPE F SIZE 4"},
      {"float_hex.pcd", header("ascii", 1) + "1 0x10 3\n", "'0x10' is not a value of TYPE F"},
      {"float_overflow.pcd", header("ascii", 1) + "1 1e39 3\n", "'1e39' is not a value of TYPE F"},
      {"float_cut.pcd", header("ascii", 1) + "1 2e 3\n", "'2e' is not a value of TYPE F"},
      {"u8_big.pcd", ints + "0 256 0 0 0\n0 0 0 0 0\n",
       "field 'a': '256' is not a value of TYPE U"},
      {"u8_neg.pcd", ints + "0 -1 0 0 0\n0 0 0 0 0\n", "'-1' is not a value of TYPE U SIZE 1"},
      {"i16_big.pcd", ints + "0 0 32768 0 0\n0 0 0 0 0\n",
       "'32768' is not a value of TYPE I SIZE 2"},
      {"u32_big.pcd", ints + "0 0 0 4294967296 0\n0 0 0 0 0\n",
       "'4294967296' is not a value of TYPE U SIZE 4"},
      {"i64_big.pcd", ints + "0 0 0 0 9223372036854775808\n0 0 0 0 0\n",
       "'9223372036854775808' is not a value of TYPE I SIZE 8"},
      {"int_fraction.pcd", ints + "0 1.5 0 0 0\n0 0 0 0 0\n", "'1.5' is not a value of TYPE U"},
      {"int_nan.pcd", ints + "0 0 0 nan 0\n0 0 0 0 0\n", "'nan' is not a value of TYPE U SIZE 4"},
      {"billion.pcd", header("ascii", 1000000000) + "1 2 3\n",
       "1000000000 ascii points of 3 values cannot fit in a file of"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write(c.name, c.bytes);
    expect_error([&] { read_pcd(path(c.name)); }, path(c.name), "not a valid PCD file");
    expect_error([&] { read_pcd(path(c.name)); }, path(c.name), c.problem);
  }
  // The extremes of every integer size are values.
  write("int_limits.pcd", ints +
                              "0 255 -32768 4294967295 -9223372036854775808\n"
                              "-0 0 32767 0 9223372036854775807\n");
  const pcl::PCLPointCloud2 limits = read_pcd(path("int_limits.pcd"));
  std::int64_t low, high;
  std::memcpy(&low, limits.data.data() + 11, 8);
  std::memcpy(&high, limits.data.data() + 19 + 11, 8);
  EXPECT_EQ(low, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(high, std::numeric_limits<std::int64_t>::max());
  write("u64.pcd",
        "FIELDS u\nSIZE 8\nTYPE U\nPOINTS 2\nDATA ascii\n18446744073709551615\n"
        "9007199254740993\n");
  const pcl::PCLPointCloud2 u64 = read_pcd(path("u64.pcd"));
  std::uint64_t big[2];
  std::memcpy(big, u64.data.data(), 16);
  EXPECT_EQ(big[0], std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(big[1], 9007199254740993u);  // 2^53 + 1: no double in between
}

TEST_F(PcdReader, BadBinaryAndCompressedBodiesAreErrors) {
  const std::string c = header("binary_compressed", 4);  // 4 points, 48 bytes uncompressed
  // Field-major planes of 4 x, 4 y, 4 z as one literal run of 32 bytes plus one of 16.
  std::string planes(48, '\0');
  for (int i = 0; i < 48; ++i) planes[i] = static_cast<char>(i);
  const std::string good_block = "\x1f" + planes.substr(0, 32) + "\x0f" + planes.substr(32);
  write("good_c.pcd", c + u32(50) + u32(48) + good_block);
  const pcl::PCLPointCloud2 good = read_pcd(path("good_c.pcd"));
  ASSERT_EQ(good.data.size(), 48u);
  EXPECT_EQ(good.data[12], 4);   // point 1's x: the second value of the x plane
  EXPECT_EQ(good.data[16], 20);  // point 1's y: 16 (the y plane) + 4

  struct Case {
    const char* name;
    std::string bytes;
    const char* problem;
  };
  const std::vector<Case> cases = {
      {"binary_short.pcd", header("binary", 3) + floats({1, 2, 3, 4, 5, 6}),
       "truncated: 3 points of 12 bytes cannot fit in a file of"},
      {"binary_overflow.pcd",
       "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 4294967295\nHEIGHT 4294967295\n"
       "POINTS 18446744065119617025\nDATA binary\n" +
           floats({1, 2, 3}),
       "truncated: 18446744065119617025 points of 24 bytes cannot fit in a file of"},
      {"no_block.pcd", c + "abcdefg", "truncated: no compressed block after the header"},
      {"block_past_end.pcd", c + u32(51) + u32(48) + good_block,
       "corrupt compressed block: 51 bytes declared, 50 in the file"},
      {"wrong_uncompressed.pcd", c + u32(50) + u32(47) + good_block,
       "corrupt compressed block: 47 bytes uncompressed declared, 4 points of 12 stored bytes "
       "need 48"},
      {"lzf_long.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 3\nDATA binary_compressed\n" + u32(50) +
           u32(36) + good_block,
       "corrupt compressed block: output longer than the declared 36 bytes"},
      {"lzf_short.pcd", c + u32(33) + u32(48) + good_block.substr(0, 33),
       "corrupt compressed block: output of 32 bytes is shorter than the declared 48"},
      {"lzf_offset.pcd", c + u32(35) + u32(48) + "\x1f" + planes.substr(0, 32) + "\x3f\xff",
       "corrupt compressed block: back-reference at input byte 33 reaches 8192 bytes back from "
       "output byte 32"},
      {"lzf_ratio.pcd",
       "FIELDS x _\nSIZE 4 1\nTYPE F U\nCOUNT 1 1000000\nPOINTS 4\nDATA binary_compressed\n" +
           u32(17) + u32(16) + "\x0f" + planes.substr(0, 16),
       "4 points of 1000004 bytes cannot come out of 17 compressed bytes"},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    write(k.name, k.bytes);
    expect_error([&] { read_pcd(path(k.name)); }, path(k.name), k.problem);
  }
}

// The input that left fuzz_pcd out of CI (tests/fuzz/open/, now removed): a garbled FIELDS line
// made PCL 1.13's readHeader() free a bad pointer. Our reader stops at that line.
TEST_F(PcdReader, FuzzInputThatCrashedPclReadHeader) {
  const std::string bytes(
      "\x23\x09\x00\x00\x00\x00\x00\x00\x00\x20\x2e\x50\x43\x54\x20\x32\x0a\x46\x49\x45\x4c\x44\x53"
      "\x23\x20\x23\x20\x2e\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\x58\x44\x20\x35\x44"
      "\x41\x3e\x20\x30\x0a\x50\x4f\x49\x4e\x54\x53\x43\x20\x32\x0a\x46\x49\x45\x4c\x44\x53\x23\x20"
      "\x23\x20\x2e\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\x58\x44\x20\x32\x0d\x44\x31"
      "\x54\x41\x20\x61\x73\x63\x69\x69\x0a\x6e\x61\x6e\x20\x6e\x61\x6e\x22\x6e\x61\x6e\x0a\x31\x32"
      "\x20\x20\x33\x0a",
      119);
  write("bad_free.pcd", bytes);
  expect_error([&] { plane_ground::io::read_cloud(path("bad_free.pcd")); }, path("bad_free.pcd"),
               "not a valid PCD file (line 2: 'FIELDS#' is not a PCD header key)");
}

}  // namespace
