// Cloud files: every PCD encoding written by pcl::io reads back point for point, PLY and KITTI .bin
// too; the labelled output keeps every input field; bad files are errors naming the file.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <plane_ground/io/clouds.h>

namespace fs = std::filesystem;

namespace {

class CloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("plane_ground_test_cloud_io_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A small seeded cloud with intensities; organized 4 x 3 with a NaN return when asked.
  static pcl::PointCloud<pcl::PointXYZI> sample(bool organized) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    std::uint32_t state = 12345u;
    auto next = [&state] {
      state = state * 1664525u + 1013904223u;
      return static_cast<float>(state >> 8) / static_cast<float>(1u << 24) * 40.f - 20.f;
    };
    for (int i = 0; i < 12; ++i) {
      pcl::PointXYZI p;
      p.x = next();
      p.y = next();
      p.z = next() / 10.f;
      p.intensity = static_cast<float>(i);
      cloud.push_back(p);
    }
    if (organized) {
      cloud.width = 4;
      cloud.height = 3;
      cloud[5].x = cloud[5].y = cloud[5].z = std::numeric_limits<float>::quiet_NaN();
      cloud.is_dense = false;
    }
    return cloud;
  }

  static void expect_same_xyz(const pcl::PointCloud<pcl::PointXYZI>& expected,
                              const pcl::PointCloud<pcl::PointXYZ>& actual, float tolerance) {
    ASSERT_EQ(actual.size(), expected.size());
    EXPECT_EQ(actual.width, expected.width);
    EXPECT_EQ(actual.height, expected.height);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (std::isnan(expected[i].x)) {
        EXPECT_TRUE(std::isnan(actual[i].x)) << i;
        continue;
      }
      EXPECT_NEAR(actual[i].x, expected[i].x, tolerance) << i;
      EXPECT_NEAR(actual[i].y, expected[i].y, tolerance) << i;
      EXPECT_NEAR(actual[i].z, expected[i].z, tolerance) << i;
    }
  }

  static std::string error_of(const std::string& file) {
    try {
      plane_ground::io::read_cloud(file);
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos)
          << "message does not name the file: " << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error reading " << file;
    return {};
  }

  fs::path dir_;
};

TEST_F(CloudIo, EveryPcdEncodingReadsBack) {
  for (const bool organized : {false, true}) {
    const auto cloud = sample(organized);
    pcl::PCDWriter writer;
    ASSERT_EQ(writer.writeASCII(path("a.pcd"), cloud, 9), 0);
    ASSERT_EQ(writer.writeBinary(path("b.pcd"), cloud), 0);
    ASSERT_EQ(writer.writeBinaryCompressed(path("c.pcd"), cloud), 0);
    for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
      SCOPED_TRACE(std::string(name) + (organized ? " organized" : ""));
      const plane_ground::io::LoadedCloud loaded = plane_ground::io::read_cloud(path(name));
      expect_same_xyz(cloud, loaded.xyz, name[0] == 'a' ? 1e-5f : 0.f);
      // The other fields are kept: intensity is there and holds what was written.
      pcl::PointCloud<pcl::PointXYZI> back;
      pcl::fromPCLPointCloud2(loaded.fields, back);
      ASSERT_EQ(back.size(), cloud.size());
      EXPECT_EQ(back[7].intensity, 7.f);
      EXPECT_EQ(loaded.xyz.is_dense, !organized);
    }
  }
}

TEST_F(CloudIo, PlyAndKittiBinReadBack) {
  const auto cloud = sample(false);
  ASSERT_EQ(pcl::io::savePLYFileBinary(path("p.ply"), cloud), 0);
  expect_same_xyz(cloud, plane_ground::io::read_cloud(path("p.ply")).xyz, 0.f);
  ASSERT_EQ(pcl::io::savePLYFileASCII(path("q.PLY"), cloud), 0);
  expect_same_xyz(cloud, plane_ground::io::read_cloud(path("q.PLY")).xyz, 1e-4f);

  {
    std::ofstream out(path("k.bin"), std::ios::binary);
    for (const auto& p : cloud) {
      const float v[4] = {p.x, p.y, p.z, p.intensity};
      out.write(reinterpret_cast<const char*>(v), sizeof(v));
    }
  }
  const plane_ground::io::LoadedCloud bin = plane_ground::io::read_cloud(path("k.bin"));
  expect_same_xyz(cloud, bin.xyz, 0.f);
  // Exactly the file's fields, packed as in the file: no padding fields in a labelled copy.
  ASSERT_EQ(bin.fields.fields.size(), 4u);
  EXPECT_EQ(bin.fields.fields[3].name, "intensity");
  EXPECT_EQ(bin.fields.point_step, 16u);
  pcl::PointCloud<pcl::PointXYZI> back;
  pcl::fromPCLPointCloud2(bin.fields, back);
  EXPECT_EQ(back[3].intensity, 3.f);
}

TEST_F(CloudIo, DoubleCoordinatesAreRead) {
  // x, y, z stored as float64 (PCD type F, size 8), as some mapping tools write them.
  std::ofstream(path("d.pcd"))
      << "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
         "1.5 2.5 -1.75\n-3 4 0.125\n";
  const auto loaded = plane_ground::io::read_cloud(path("d.pcd"));
  ASSERT_EQ(loaded.xyz.size(), 2u);
  EXPECT_EQ(loaded.xyz[0].x, 1.5f);
  EXPECT_EQ(loaded.xyz[0].z, -1.75f);
  EXPECT_EQ(loaded.xyz[1].y, 4.f);
}

TEST_F(CloudIo, ViewpointBecomesTheSensorPose) {
  // VIEWPOINT tx ty tz qw qx qy qz: a sensor 1.73 m above a base_link origin, pitched 10 degrees
  // about y (qw = cos 5 deg, qy = sin 5 deg).
  const float qw = std::cos(5.f * static_cast<float>(M_PI) / 180.f);
  const float qy = std::sin(5.f * static_cast<float>(M_PI) / 180.f);
  std::ofstream(path("v.pcd")) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                  "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0.5 -0.25 1.73 "
                               << std::to_string(qw) << " 0 " << std::to_string(qy)
                               << " 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  const plane_ground::io::LoadedCloud loaded = plane_ground::io::read_cloud(path("v.pcd"));
  EXPECT_EQ(loaded.xyz.sensor_origin_, Eigen::Vector4f(0.5f, -0.25f, 1.73f, 0.f));
  EXPECT_NEAR(loaded.xyz.sensor_orientation_.w(), qw, 1e-6f);
  EXPECT_NEAR(loaded.xyz.sensor_orientation_.x(), 0.f, 1e-6f);
  EXPECT_NEAR(loaded.xyz.sensor_orientation_.y(), qy, 1e-6f);
  EXPECT_NEAR(loaded.xyz.sensor_orientation_.z(), 0.f, 1e-6f);
  EXPECT_NEAR(loaded.xyz.sensor_orientation_.norm(), 1.f, 1e-6f);

  // A quaternion written unnormalized is normalized (PCL keeps it as written, which is no
  // rotation); one of norm 0 is an error.
  std::ofstream(path("scaled.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"
                                       "VIEWPOINT 0 0 0 2 0 0 2\nDATA ascii\n1 2 3\n";
  const auto scaled = plane_ground::io::read_cloud(path("scaled.pcd")).xyz.sensor_orientation_;
  EXPECT_NEAR(scaled.w(), std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(scaled.z(), std::sqrt(0.5f), 1e-6f);
  std::ofstream(path("zero_q.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"
                                       "VIEWPOINT 0 0 0 0 0 0 0\nDATA ascii\n1 2 3\n";
  EXPECT_NE(error_of(path("zero_q.pcd")).find("VIEWPOINT orientation"), std::string::npos);

  // Written back (binary) with the pose, it reads back the same; PCL's reader agrees.
  const std::string out = path("out.pcd");
  plane_ground::io::write_pcd_binary(out, loaded.fields, loaded.xyz.sensor_origin_,
                                     loaded.xyz.sensor_orientation_);
  const plane_ground::io::LoadedCloud again = plane_ground::io::read_cloud(out);
  EXPECT_EQ(again.xyz.sensor_origin_, loaded.xyz.sensor_origin_);
  EXPECT_TRUE(again.xyz.sensor_orientation_.coeffs().isApprox(
      loaded.xyz.sensor_orientation_.coeffs(), 1e-6f));
  pcl::PointCloud<pcl::PointXYZ> by_pcl;
  ASSERT_EQ(pcl::io::loadPCDFile(out, by_pcl), 0);
  EXPECT_EQ(by_pcl.sensor_origin_, loaded.xyz.sensor_origin_);
  EXPECT_TRUE(
      by_pcl.sensor_orientation_.coeffs().isApprox(loaded.xyz.sensor_orientation_.coeffs(), 1e-6f));

  // No VIEWPOINT, and KITTI .bin: PCL's defaults (which the filter reads as "no pose given").
  std::ofstream(path("plain.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"
                                      "DATA ascii\n1 2 3\n";
  const auto plain = plane_ground::io::read_cloud(path("plain.pcd")).xyz;
  EXPECT_EQ(plain.sensor_origin_, Eigen::Vector4f::Zero());
  EXPECT_TRUE(plain.sensor_orientation_.coeffs().isApprox(Eigen::Quaternionf::Identity().coeffs()));
  {
    std::ofstream bin(path("k.bin"), std::ios::binary);
    const float v[4] = {1.f, 2.f, 3.f, 0.f};
    bin.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  EXPECT_EQ(plane_ground::io::read_cloud(path("k.bin")).xyz.sensor_origin_,
            Eigen::Vector4f::Zero());
}

TEST_F(CloudIo, BadFilesAreErrorsNamingTheFile) {
  EXPECT_NE(error_of(path("missing.pcd")).find("no such file"), std::string::npos);
  std::ofstream(path("empty.pcd")).close();
  EXPECT_NE(error_of(path("empty.pcd")).find("empty"), std::string::npos);
  std::ofstream(path("cloud.txt")) << "1 2 3\n";
  EXPECT_NE(error_of(path("cloud.txt")).find("unknown file type"), std::string::npos);
  fs::create_directories(path("dir.pcd"));
  EXPECT_NE(error_of(path("dir.pcd")).find("directory"), std::string::npos);

  // KITTI .bin whose size is not a whole number of points.
  std::ofstream(path("odd.bin"), std::ios::binary) << std::string(18, '\0');
  EXPECT_NE(error_of(path("odd.bin")).find("multiple of 16"), std::string::npos);

  // Truncated binary and compressed PCDs.
  const auto cloud = sample(false);
  pcl::PCDWriter writer;
  for (const bool compressed : {false, true}) {
    const std::string full = path(compressed ? "full_c.pcd" : "full_b.pcd");
    ASSERT_EQ(
        compressed ? writer.writeBinaryCompressed(full, cloud) : writer.writeBinary(full, cloud),
        0);
    const auto size = fs::file_size(full);
    const std::string cut = path(compressed ? "cut_c.pcd" : "cut_b.pcd");
    fs::copy_file(full, cut);
    fs::resize_file(cut, size - 20);
    error_of(cut);
  }

  // A header promising more ascii points than there are, and garbage text.
  std::ofstream(path("short.pcd"))
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
         "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n";
  error_of(path("short.pcd"));
  std::ofstream(path("garbage.pcd")) << "this is not a point cloud\n";
  error_of(path("garbage.pcd"));
  std::ofstream(path("garbage.ply")) << "ply\nformat nonsense\n";
  error_of(path("garbage.ply"));

  // No z field.
  std::ofstream(path("xy.pcd")) << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                   "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_NE(error_of(path("xy.pcd")).find("'z'"), std::string::npos);
  // Integer coordinates.
  std::ofstream(path("int.pcd")) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE I I I\n"
                                    "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(error_of(path("int.pcd")).find("float32 or float64"), std::string::npos);
}

TEST_F(CloudIo, LabelledPcdKeepsInputFieldsAndAddsLabel) {
  const auto cloud = sample(true);
  pcl::PCLPointCloud2 fields;
  pcl::toPCLPointCloud2(cloud, fields);
  std::vector<std::uint32_t> labels(cloud.size(), 0u);
  labels[1] = labels[4] = labels[11] = 1u;
  for (const auto type :
       {plane_ground::io::LabelFieldType::kUint8, plane_ground::io::LabelFieldType::kUint32}) {
    const std::string out = path("labelled.pcd");
    plane_ground::io::write_labeled_pcd(out, fields, labels, type);
    // Nothing but the output is left in the folder (the temporary file was renamed).
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) files += entry.is_regular_file();
    EXPECT_EQ(files, 1u);

    pcl::PCLPointCloud2 back;
    ASSERT_EQ(pcl::io::loadPCDFile(out, back), 0);
    EXPECT_EQ(back.width, 4u);
    EXPECT_EQ(back.height, 3u);
    ASSERT_EQ(back.fields.back().name, "label");
    EXPECT_EQ(back.fields.back().datatype, type == plane_ground::io::LabelFieldType::kUint8
                                               ? pcl::PCLPointField::UINT8
                                               : pcl::PCLPointField::UINT32);
    pcl::PointCloud<pcl::PointXYZI> xyzi;
    pcl::fromPCLPointCloud2(back, xyzi);
    EXPECT_EQ(xyzi[9].intensity, 9.f);
    EXPECT_EQ(xyzi[2].x, cloud[2].x);
    const auto& label = back.fields.back();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      std::uint32_t v = 0;
      const std::uint8_t* p = back.data.data() + i * back.point_step + label.offset;
      if (label.datatype == pcl::PCLPointField::UINT8) {
        v = *p;
      } else {
        std::memcpy(&v, p, 4);
      }
      EXPECT_EQ(v, labels[i]) << i;
    }
    // The writer's own reader gets it back too.
    EXPECT_EQ(plane_ground::io::read_cloud(out).xyz.size(), cloud.size());
  }
}

TEST_F(CloudIo, ExistingLabelFieldIsKeptUnderAnotherName) {
  pcl::PointCloud<pcl::PointXYZL> cloud;
  cloud.push_back(pcl::PointXYZL());
  cloud[0].label = 40;
  pcl::PCLPointCloud2 fields;
  pcl::toPCLPointCloud2(cloud, fields);
  const pcl::PCLPointCloud2 out = plane_ground::io::with_label_field(fields, {1u});
  int input_label = -1, label = -1;
  for (std::size_t i = 0; i < out.fields.size(); ++i) {
    if (out.fields[i].name == "input_label") input_label = static_cast<int>(i);
    if (out.fields[i].name == "label") label = static_cast<int>(i);
  }
  ASSERT_GE(input_label, 0);
  ASSERT_GE(label, 0);
  std::uint32_t original = 0;
  std::memcpy(&original, out.data.data() + out.fields[input_label].offset, 4);
  EXPECT_EQ(original, 40u);
  EXPECT_EQ(out.data[out.fields[label].offset], 1u);
  EXPECT_THROW(plane_ground::io::with_label_field(fields, {1u, 0u}), std::invalid_argument);
}

TEST_F(CloudIo, SelectPointsKeepsAllFields) {
  const auto cloud = sample(false);
  pcl::PCLPointCloud2 fields;
  pcl::toPCLPointCloud2(cloud, fields);
  const pcl::PCLPointCloud2 picked = plane_ground::io::select_points(fields, {10, 2});
  pcl::PointCloud<pcl::PointXYZI> back;
  pcl::fromPCLPointCloud2(picked, back);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].intensity, 10.f);
  EXPECT_EQ(back[1].x, cloud[2].x);
  EXPECT_THROW(plane_ground::io::select_points(fields, {12}), std::invalid_argument);
  EXPECT_THROW(plane_ground::io::select_points(fields, {-1}), std::invalid_argument);
}

TEST_F(CloudIo, WriteFailureNamesTheFileAndLeavesNothing) {
  const auto cloud = sample(false);
  pcl::PCLPointCloud2 fields;
  pcl::toPCLPointCloud2(cloud, fields);
  const std::string out = path("no_such_dir/out.pcd");
  try {
    plane_ground::io::write_pcd_binary(out, fields);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
