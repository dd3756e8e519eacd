/// @file eval/bev.h
/// @brief Bird's-eye view of a segmented scan as a PNG: ground and non-ground in two colours, the
/// area grid's rings and sector lines faintly, a metre scale bar. For eyeballing a result, not for
/// measuring it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/point_view.h>

namespace plane_ground::eval {

/// What the picture shows and at what scale. The sensor sits at the image centre, its +x axis
/// (forward) points up in the image and +y (left) to the left.
struct BevOptions {
  float range_m = 40.f;            ///< half the side of the square shown (m)
  float metres_per_pixel = 0.08f;  ///< ground resolution (m per pixel); image side = 2 range / this
  std::optional<AreaLayout> layout;  ///< rings and sector lines drawn faintly when set
  float scale_bar_m = 10.f;          ///< length of the scale bar (m), ticked every metre
};

/// An 8-bit RGB image, row-major, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes a pixel

  /// Colour of pixel (col, row); no bounds check.
  const std::uint8_t* at(int col, int row) const {
    return &rgb[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(col)) *
                3];
  }
};

/// Colours of the picture (RGB), public so tests and legends can name them.
namespace bev_colour {
constexpr std::uint8_t kBackground[3] = {16, 16, 20};
constexpr std::uint8_t kGrid[3] = {58, 58, 66};
constexpr std::uint8_t kGround[3] = {70, 200, 90};
constexpr std::uint8_t kNonGround[3] = {235, 80, 60};
constexpr std::uint8_t kScale[3] = {240, 240, 240};
}  // namespace bev_colour

/// Renders `points` coloured by `ground` (non-zero = ground, one per point). Non-finite points and
/// points outside the square are left out.
/// @throws std::invalid_argument if ground.size() != points.size() or the options give an image
///         side outside [16, 16384] pixels.
RgbImage render_bev(const PointView& points, const std::vector<std::uint8_t>& ground,
                    const BevOptions& options);

/// Writes an 8-bit RGB PNG (libpng). @throws std::runtime_error naming the file on failure.
void write_png(const std::string& path, const RgbImage& image);

}  // namespace plane_ground::eval
