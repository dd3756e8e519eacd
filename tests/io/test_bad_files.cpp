// Bad files never crash the readers (docs/ARCHITECTURE.md "Bad input", issue 7): every reader
// throws std::runtime_error naming the file and the problem, and write_pcd_binary() leaves no
// partial output behind. The tools' side (exit codes, one line naming the file) is
// tests/tools/test_bad_files_cli.cmake.
//
// | file                                         | outcome                                       |
// |----------------------------------------------|-----------------------------------------------|
// | .bin of 0 bytes                              | read_kitti_bin: 0 points; read_cloud: "file   |
// |                                              | is empty"                                     |
// | .bin of 17 bytes / a truncated last point    | "size N bytes is not a multiple of 16"        |
// | .label (uint32) of 6 bytes                   | "size 6 bytes is not a multiple of 4"         |
// | PCD whose POINTS exceed the binary data      | "truncated"                                   |
// | PCD whose POINTS exceed the ascii lines      | "not a valid PCD file"                        |
// | PCD whose points could not fit in the file   | "cannot fit in a file of" (checked before     |
// | (a billion ascii POINTS, WIDTH x HEIGHT      | anything is allocated)                        |
// | overflowing 64 bits)                         |                                               |
// | PCD with POINTS other than WIDTH x HEIGHT    | "is not WIDTH x HEIGHT"                       |
// | PCD with DATA of an unknown kind             | "not a valid PCD file"                        |
// | PCD header lines that disagree, repeat, or   | "not a valid PCD file" and what is wrong      |
// | hold bad numbers (fuzz_pcd's findings)       | (every check: tests/io/test_pcd_reader.cpp) | |
// binary_compressed PCD, corrupt LZF stream    | "not a valid PCD file"                        | |
// binary_compressed PCD, sizes larger than the | "compressed block" (checked before anything   | |
// file or the cloud                            | is allocated)                                 | |
// PLY without an x property                    | "has no 'x' field"                            | |
// a directory                                  | "is a directory"                              | |
// a missing file, a path under a regular file  | "no such file" / "cannot open"                | |
// write into a missing folder, under a file,   | std::runtime_error naming the target; no      | |
// or over a directory                          | target and no temporary file left              |
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <pcl/console/print.h>

#include <plane_ground/io/clouds.h>
#include <plane_ground/io/scans.h>

#include "scratch_dir_test.h"

namespace {

namespace fs = std::filesystem;

class BadFiles : public plane_ground::test::ScratchDirTest {
 protected:
  BadFiles() : ScratchDirTest("plane_ground_bad_files") {}

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
    return names;
  }
};

using plane_ground::test::expect_error;

std::string floats(const std::vector<float>& values) {
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

std::string pcd_header(const std::string& data_kind, int points) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data_kind + "\n";
}

std::string u32(std::uint32_t v) {
  std::string bytes(4, '\0');
  std::memcpy(bytes.data(), &v, 4);
  return bytes;
}

TEST_F(BadFiles, KittiBinSizes) {
  EXPECT_EQ(plane_ground::io::read_kitti_bin(write("zero.bin", "")).size(), 0u);
  expect_error([&] { plane_ground::io::read_cloud(path("zero.bin")); }, "zero.bin",
               "file is empty");
  expect_error([&] { plane_ground::io::read_kitti_bin(write("odd.bin", std::string(17, 'a'))); },
               "odd.bin", "size 17 bytes is not a multiple of 16");
  std::string three = floats({1, 2, 3, 0, 4, 5, 6, 0, 7, 8, 9, 0});
  three.pop_back();  // the last point's intensity cut short
  expect_error([&] { plane_ground::io::read_kitti_bin(write("cut.bin", three)); }, "cut.bin",
               "size 47 bytes is not a multiple of 16");
  expect_error([&] { plane_ground::io::read_cloud(path("cut.bin")); }, "cut.bin", "multiple of 16");
  // A whole number of points reads back exactly.
  const auto scan =
      plane_ground::io::read_kitti_bin(write("ok.bin", floats({1, 2, 3, 4, 5, 6, 7, 8})));
  ASSERT_EQ(scan.size(), 2u);
  EXPECT_EQ(scan.xyzi[6], 7.f);
}

TEST_F(BadFiles, LabelSizes) {
  expect_error(
      [&] {
        plane_ground::io::read_labels(write("six.label", "abcdef"),
                                      plane_ground::io::LabelFormat::kUint32);
      },
      "six.label", "size 6 bytes is not a multiple of 4");
  // uint8 labels have no size rule; the instance half of uint32 labels is stripped.
  EXPECT_EQ(plane_ground::io::read_labels(path("six.label"), plane_ground::io::LabelFormat::kUint8)
                .size(),
            6u);
  const auto labels = plane_ground::io::read_labels(write("one.label", u32(0x00050028u)),
                                                    plane_ground::io::LabelFormat::kUint32);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0], 40u);
}

TEST_F(BadFiles, PcdWithALyingHeader) {
  // Binary: POINTS 100 but 2 points of data.
  write("short_binary.pcd", pcd_header("binary", 100) + floats({1, 2, 3, 4, 5, 6}));
  expect_error([&] { plane_ground::io::read_cloud(path("short_binary.pcd")); }, "short_binary.pcd",
               "truncated");
  // Ascii: POINTS 10 but 2 lines.
  write("short_ascii.pcd", pcd_header("ascii", 10) + "1 2 3\n4 5 6\n");
  expect_error([&] { plane_ground::io::read_cloud(path("short_ascii.pcd")); }, "short_ascii.pcd",
               "not a valid PCD file");
  // Ascii with a billion POINTS in a few bytes: rejected before PCL allocates 12 GB for them.
  write("billion.pcd", pcd_header("ascii", 1000000000) + "1 2 3\n");
  expect_error([&] { plane_ground::io::read_cloud(path("billion.pcd")); }, "billion.pcd",
               "cannot fit in a file of");
  // WIDTH x HEIGHT x point_step overflows 64 bits: rejected, not a wrapped product.
  std::string overflow = pcd_header("binary", 1);
  overflow.replace(overflow.find("WIDTH 1\nHEIGHT 1"), 16, "WIDTH 4294967295\nHEIGHT 4294967295");
  overflow.replace(overflow.find("POINTS 1\n"), 9, "POINTS 18446744065119617025\n");
  write("overflow.pcd", overflow + floats({1, 2, 3}));
  expect_error([&] { plane_ground::io::read_cloud(path("overflow.pcd")); }, "overflow.pcd",
               "cannot fit in a file of");
  // The same WIDTH and HEIGHT with a POINTS that is not their product.
  overflow.replace(overflow.find("POINTS 18446744065119617025\n"), 28, "POINTS 1\n");
  write("mismatch.pcd", overflow + floats({1, 2, 3}));
  expect_error([&] { plane_ground::io::read_cloud(path("mismatch.pcd")); }, "mismatch.pcd",
               "is not WIDTH x HEIGHT");
  write("weird.pcd", pcd_header("weird", 2) + "1 2 3\n4 5 6\n");
  expect_error([&] { plane_ground::io::read_cloud(path("weird.pcd")); }, "weird.pcd",
               "not a valid PCD file");
  write("no_fields.pcd", "just some text\nthat is not a PCD header\n");
  expect_error([&] { plane_ground::io::read_cloud(path("no_fields.pcd")); }, "no_fields.pcd",
               "not a valid PCD file");
}

TEST_F(BadFiles, PcdWithCorruptLzf) {
  // 4 points x 12 bytes = 48 bytes uncompressed; the stream is garbage of the right sizes.
  std::string body = u32(20) + u32(48) + std::string(20, '\xff');
  write("corrupt_lzf.pcd", pcd_header("binary_compressed", 4) + body);
  expect_error([&] { plane_ground::io::read_cloud(path("corrupt_lzf.pcd")); }, "corrupt_lzf.pcd",
               "not a valid PCD file");
  // A compressed size beyond the end of the file: PCL would map past it.
  write("long_lzf.pcd", pcd_header("binary_compressed", 4) + u32(1u << 30) + u32(48) + "abc");
  expect_error([&] { plane_ground::io::read_cloud(path("long_lzf.pcd")); }, "long_lzf.pcd",
               "compressed block");
  // An uncompressed size far beyond what the header's points need: PCL would allocate it.
  write("huge_lzf.pcd", pcd_header("binary_compressed", 4) + u32(3) + u32(0xFFFFFFF0u) + "abc");
  expect_error([&] { plane_ground::io::read_cloud(path("huge_lzf.pcd")); }, "huge_lzf.pcd",
               "compressed block");
}

TEST_F(BadFiles, PlyWithoutX) {
  write("no_x.ply",
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float y\nproperty float z\n"
        "end_header\n1 2\n3 4\n");
  expect_error([&] { plane_ground::io::read_cloud(path("no_x.ply")); }, "no_x.ply",
               "has no 'x' field");
}

TEST_F(BadFiles, DirectoriesAndUnreadablePaths) {
  fs::create_directories(dir_ / "folder.pcd");
  fs::create_directories(dir_ / "folder.bin");
  expect_error([&] { plane_ground::io::read_cloud(path("folder.pcd")); }, "folder.pcd",
               "is a directory");
  expect_error([&] { plane_ground::io::read_kitti_bin(path("folder.bin")); }, "folder.bin",
               "is a directory");
  expect_error(
      [&] {
        plane_ground::io::read_labels(path("folder.bin"), plane_ground::io::LabelFormat::kUint8);
      },
      "folder.bin", "is a directory");
  expect_error([&] { plane_ground::io::read_cloud(path("missing.pcd")); }, "missing.pcd",
               "no such file");
  expect_error([&] { plane_ground::io::read_kitti_bin(path("missing.bin")); }, "missing.bin",
               "cannot open");
  write("plain.bin", floats({1, 2, 3, 4}));
  expect_error([&] { plane_ground::io::read_cloud(path("plain.bin/under.pcd")); },
               "plain.bin/under.pcd", "no such file");
  expect_error([&] { plane_ground::io::read_kitti_bin(path("plain.bin/under.bin")); },
               "plain.bin/under.bin", "cannot open");
  expect_error([&] { plane_ground::io::read_cloud(path("unknown.xyz")); }, "unknown.xyz",
               "unknown file type");
}

TEST_F(BadFiles, FailedWritesLeaveNothingBehind) {
  const plane_ground::io::LoadedCloud cloud =
      plane_ground::io::read_cloud(write("ok.bin", floats({1, 2, 3, 4, 5, 6, 7, 8})));
  const std::vector<std::string> before = listing();
  // Into a folder that does not exist, under a regular file, and over a directory (the rename of
  // the finished temporary fails last: the temporary must go too).
  expect_error([&] { plane_ground::io::write_pcd_binary(path("nowhere/out.pcd"), cloud.fields); },
               "nowhere/out.pcd", "cannot write");
  expect_error([&] { plane_ground::io::write_pcd_binary(path("ok.bin/out.pcd"), cloud.fields); },
               "ok.bin/out.pcd", "cannot write");
  fs::create_directories(dir_ / "taken.pcd");
  expect_error([&] { plane_ground::io::write_pcd_binary(path("taken.pcd"), cloud.fields); },
               "taken.pcd", "cannot move the written file into place");
  std::vector<std::string> after = listing();
  after.erase(std::remove(after.begin(), after.end(), "taken.pcd"), after.end());
  EXPECT_EQ(after, before);  // no out.pcd, no .out.pcd.tmp*, no .taken.pcd.tmp*
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
  // And a write that succeeds leaves exactly its target.
  plane_ground::io::write_pcd_binary(path("good.pcd"), cloud.fields);
  EXPECT_EQ(listing().size(), before.size() + 2);  // good.pcd and the taken.pcd folder
  EXPECT_EQ(plane_ground::io::read_cloud(path("good.pcd")).xyz.size(), 2u);
}

// fuzz_pcd's first finding: PCL's readHeader() let std::out_of_range escape on this header (a
// "DATA!binary" line and a stray SIZE after the data); read_cloud() must name the file instead.
TEST_F(BadFiles, PcdHeaderThatMadePclThrow) {
  const std::string bytes(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 8 4 4\nTYPE F F "
      "F\nCOUNT 1 1 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      "4\nDATA!binary\n\x00\x00\xa0@\x00\x00\x00?\xa4p\xdd\xbf\x00\x00\xc0@\x00\x00\x80\xbf\xf6("
      "\xdc\xbf\x00\x00 "
      "A\x00\x00@@\x9a\x99\xd9\xbf\x00\x00\x00\xc1\x00\x00\x00@\x00\x00\x00SIZE\xbf",
      199);
  write("pcl_throws.pcd", bytes);
  expect_error([&] { plane_ground::io::read_cloud(path("pcl_throws.pcd")); }, "pcl_throws.pcd",
               "not a valid PCD file");
}

// fuzz_pcd (CI): the FIELDS line swallowed the SIZE line, and PCL's readHeader() corrupted the
// heap indexing SIZE entries by the FIELDS count. Our reader checks the entries agree.
TEST_F(BadFiles, PcdWhoseFieldLinesDisagree) {
  const std::string bytes(
      "\x23\x20\x2e\x50\x43\x44\x20\x76\x30\x2e\x37\x20\x2d\x20\x50\x6f\x69\x6e\x74\x20\x43\x6c\x6f"
      "\x75\x64\x20\x44\x61\x74\x61\x20\x66\x69\x6c\x65\x20\x66\x6f\x72\x6d\x61\x74\x0a\x56\x45\x52"
      "\x53\x49\x4f\x4e\xe0\xcf\xd1\xcc\x0a\x46\x49\x45\x4c\x44\x53\x20\x78\x20\x79\x20\x86\xf5\xac"
      "\xbe\x5a\x45\x20\x34\x20\x34\x20\x34\x0a\x54\x59\x50\x45\x20\x46\x20\x46\x20\x46\x0a\x43\x4f"
      "\x55\x4e\x54\x20\x31\x20\x31\x20\x31\x0a\x57\x49\x44\x54\x48\x20\x34\x0a\x48\x45\x49\x47\x48"
      "\x54\x20\x31\x0a\x56\x49\x45\x57\x50\x4f\x49\x4e\x54\x20\x30\x20\x30\x20\x30\x20\x31\x20\x30"
      "\x20\x30\x20\x30\x0a\x50\x4f\x49\x4e\x54\x53\x20\x33\x0a\x44\x41\x54\x41\x20\x62\x69\x6e\x61"
      "\x72\x79\x5f\x63\x6f\x6d\x70\x72\x65\x73\x73\x65\x64\x0a\x32\x00\x00\x00\x00\x40\x40\x00\x00"
      "\x00\x40\x0f\xa4\x70\xdd\xbf\xf6\x28\xdc\xbf\x9a\x99\xd9\xbf\x00\x72\x6d\x61\x74\x0a\x56\x45"
      "\x52\x53\x49\x4f\x4e\x20\x30\x2e\x37\x0a\x46\x49\x45\x4c\x44\x53\x20\x78\x20\x79\x20\x7a\x0a"
      "\x00\x00\xbf",
      233);
  write("fields_disagree.pcd", bytes);
  expect_error([&] { plane_ground::io::read_cloud(path("fields_disagree.pcd")); },
               "fields_disagree.pcd", "not a valid PCD file");
  // A SIZE line shorter than FIELDS, written plainly.
  write("short_size.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error([&] { plane_ground::io::read_cloud(path("short_size.pcd")); }, "short_size.pcd",
               "FIELDS, SIZE, TYPE and COUNT");
}

// fuzz_pcd: a SIZE of 33 digits made PCL's readHeader() allocate 4 GB.
TEST_F(BadFiles, PcdWithAnAbsurdFieldSize) {
  const std::string bytes(
      "\x23\x20\x2e\x50\x43\x44\x20\x76\x30\x2e\x37\x20\x2d\x20\x50\x6f\x69\x6e\x74\x20\x43\x6c\x6f"
      "\x75\x64\x20\x52\x53\x49\x4f\x4e\x20\x30\x2e\x37\x0a\x46\x49\x45\x4c\x44\x53\x20\x78\x20\x79"
      "\x20\x7a\x20\x69\x6e\x74\x65\x6e\x73\x69\x74\x79\x0a\x53\x49\x5a\x45\x20\x38\x20\x38\x20\x38"
      "\x20\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34"
      "\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x34\x0a\x54\x59\x50\x45\x20\x46\x20\x46\x20\x46\x20"
      "\x46\x0a\x43\x4f\x55\x4e\x54\x20\x31\x20\x31\x20\x31\x20\x31\x0a\x57\x49\x44\x54\x48\x20\x32"
      "\x0a\x48\x45\x49\x47\x48\x54\x20\x31\x0a\x56\x49\x45\x57\x50\x4f\x49\x4e\x54\x20\x30\x20\x30"
      "\x20\x30\x20\x31\x20\x30\x20\x30\x20\x30\x0a\x50\x4f\x49\x4e\x54\x53\x20\x32\x0a\x44\x41\x54"
      "\x41\x20\x62\x69\x6e\x61\x72\x79\x0a\x00\x00\x00\x00\x00\x00\x14\x40\x00\x00\x00\x00\x00\x00"
      "\xe0\x3f\xae\x47\xe1\x7a\xae\x14\xbf\xfb\x00\x00\x80\x3f\x00\x00\x00\x00\x2f\x00\x00\x18\x40"
      "\x00\x00\x00\x00\x00\x00\xf0\xbf\x85\xeb\x51\xb8\x1e\x85\xfb\xbf\x00\x00\x80\x3f",
      250);
  write("absurd_size.pcd", bytes);
  expect_error([&] { plane_ground::io::read_cloud(path("absurd_size.pcd")); }, "absurd_size.pcd",
               "SIZE of field 3");
}

// fuzz_pcd: SIZE 5 and COUNT -1 in a header without a DATA line made readHeader() allocate 8 GB.
TEST_F(BadFiles, PcdWithBadFieldSizesAndNoData) {
  const std::string bytes(
      "\x23\x20\x2e\x50\x43\x44\x20\x76\x30\x2e\x37\x20\x61\x74\x61\x20\x66\x69\x6c\x65\x20\x66\x6f"
      "\x72\x6d\x61\x74\x0a\x56\x45\x52\x53\x49\x4f\x4e\x20\x30\x2e\x37\x0a\x46\x49\x45\x4c\x44\x53"
      "\x20\x78\x20\x79\x20\x7a\x0a\x53\x49\x5a\x45\x20\x35\x20\x34\x20\x34\x0a\x54\x59\x50\x45\x20"
      "\x46\x20\x46\x20\x46\x0a\x43\x4f\x55\x4e\x54\x20\x2d\x31\x20\x31\xae\x20\x31\x0a\x57\x49\x44"
      "\x54\x48\x20\x31\x0a\x48\x45\x49\x47\x48\x54\x20\x32\x0a\x56\x49\x45\x57\x50\x4f\x49\x4e\x54"
      "\x20\x30\x20\x30\x20\x30\x20\x31\x20\x30\x20\x30\x20\x30\x0a\x50\x4f\x49\x4e\x54\x53\x20\x32"
      "\x0a",
      139);
  write("no_data.pcd", bytes);
  expect_error([&] { plane_ground::io::read_cloud(path("no_data.pcd")); }, "no_data.pcd",
               "not a valid PCD file");
}

// fuzz_pcd: a second COUNT line hid a first COUNT of 111111111, which PCL allocated for. That
// COUNT is out of range on its own now; two COUNT lines of good values are rejected too.
TEST_F(BadFiles, PcdWithARepeatedFieldLine) {
  write("two_counts.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 111111111 1 1\n"
        "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error([&] { plane_ground::io::read_cloud(path("two_counts.pcd")); }, "two_counts.pcd",
               "COUNT of field 0 ('111111111') is not in [1, 1000000]");
  write("two_good_counts.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error([&] { plane_ground::io::read_cloud(path("two_good_counts.pcd")); },
               "two_good_counts.pcd", "two COUNT lines");
}

}  // namespace
