// Bird's-eye pictures: points land where the sensor frame says, in their class colour; the PNG is a
// PNG of the right size.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval/bev.h>

namespace {

using plane_ground::PointView;
using plane_ground::eval::BevOptions;
namespace colour = plane_ground::eval::bev_colour;

bool is(const std::uint8_t* pixel, const std::uint8_t* expected) {
  return std::memcmp(pixel, expected, 3) == 0;
}

TEST(Bev, PointsLandInTheirColourWithForwardUp) {
  plane_ground::eval::BevOptions options;
  options.range_m = 10.f;
  options.metres_per_pixel = 0.1f;  // 200 x 200, sensor at pixel (100, 100)
  // Points at pixel centres, so the test does not hinge on rounding at a pixel's edge.
  const std::vector<float> xyz = {5.05f,
                                  0.05f,
                                  -1.7f,  // 5 m ahead: ground, above the centre
                                  0.05f,
                                  5.05f,
                                  0.5f,  // 5 m left: non-ground, left of it
                                  50.f,
                                  0.f,
                                  0.f,  // outside the picture: ignored
                                  std::numeric_limits<float>::quiet_NaN(),
                                  0.f,
                                  0.f};
  const std::vector<std::uint8_t> ground = {1, 0, 1, 1};
  const auto image =
      plane_ground::eval::render_bev(PointView::packed(xyz.data(), 4), ground, options);
  ASSERT_EQ(image.width, 200);
  ASSERT_EQ(image.height, 200);
  EXPECT_TRUE(is(image.at(99, 49), colour::kGround));
  EXPECT_TRUE(is(image.at(49, 99), colour::kNonGround));
  EXPECT_TRUE(is(image.at(150, 100), colour::kBackground));  // nothing to the right
  EXPECT_THROW(plane_ground::eval::render_bev(PointView::packed(xyz.data(), 4), {1}, options),
               std::invalid_argument);
}

TEST(Bev, GridAndScaleBarAreDrawn) {
  plane_ground::eval::BevOptions options;
  options.range_m = 20.f;
  options.metres_per_pixel = 0.1f;
  options.layout = plane_ground::AreaLayout{};
  const auto image = plane_ground::eval::render_bev(PointView(), {}, options);
  // The first ring's inner circle (2.7 m) crosses the forward axis 27 pixels above the centre.
  EXPECT_TRUE(is(image.at(200, 200 - 27), colour::kGrid) ||
              is(image.at(200, 200 - 28), colour::kGrid));
  // The scale bar sits in the bottom-left corner.
  std::size_t scale_pixels = 0;
  for (int r = image.height - 40; r < image.height; ++r)
    for (int c = 0; c < image.width / 2; ++c) scale_pixels += is(image.at(c, r), colour::kScale);
  EXPECT_GT(scale_pixels, 100u);  // a 10 m bar is 100 pixels long
}

TEST(Bev, WritesAPng) {
  const auto path = std::filesystem::temp_directory_path() / "plane_ground_test_bev.png";
  plane_ground::eval::BevOptions options;
  options.range_m = 4.f;
  options.metres_per_pixel = 0.25f;  // 32 x 32
  plane_ground::eval::write_png(path.string(),
                                plane_ground::eval::render_bev(PointView(), {}, options));
  std::ifstream in(path, std::ios::binary);
  char header[24] = {};
  in.read(header, sizeof(header));
  EXPECT_EQ(std::memcmp(header, "\x89PNG\r\n\x1a\n", 8), 0);
  EXPECT_EQ(static_cast<unsigned char>(header[19]), 32u);  // IHDR width, big-endian
  EXPECT_EQ(static_cast<unsigned char>(header[23]), 32u);  // IHDR height
  std::filesystem::remove(path);
  EXPECT_THROW(
      plane_ground::eval::write_png("/nonexistent/dir/x.png",
                                    plane_ground::eval::render_bev(PointView(), {}, options)),
      std::runtime_error);
}

}  // namespace
