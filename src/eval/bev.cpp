#include <plane_ground/eval/bev.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <png.h>

namespace plane_ground::eval {

namespace {

constexpr double kPi = 3.14159265358979323846;

class Canvas {
 public:
  Canvas(RgbImage& image, const BevOptions& options) : image_(image), options_(options) {}

  void set(int col, int row, const std::uint8_t* colour) {
    if (col < 0 || row < 0 || col >= image_.width || row >= image_.height) return;
    std::uint8_t* p = &image_.rgb[(static_cast<std::size_t>(row) * image_.width + col) * 3];
    p[0] = colour[0];
    p[1] = colour[1];
    p[2] = colour[2];
  }
  // Sensor frame (x forward = up, y left = left) to pixel.
  int col_of(double y) const {
    return static_cast<int>(std::floor((options_.range_m - y) / mpp()));
  }
  int row_of(double x) const {
    return static_cast<int>(std::floor((options_.range_m - x) / mpp()));
  }
  void plot(double x, double y, const std::uint8_t* colour) { set(col_of(y), row_of(x), colour); }

  void line(double x0, double y0, double x1, double y1, const std::uint8_t* colour) {
    const double length_px = std::hypot(x1 - x0, y1 - y0) / mpp();
    const int steps = std::max(1, static_cast<int>(std::ceil(length_px * 1.5)));
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      plot(x0 + t * (x1 - x0), y0 + t * (y1 - y0), colour);
    }
  }
  void circle(double r, const std::uint8_t* colour) {
    const int steps = std::max(16, static_cast<int>(std::ceil(2 * kPi * r / mpp() * 1.5)));
    for (int s = 0; s < steps; ++s) {
      const double a = 2 * kPi * s / steps;
      plot(r * std::cos(a), r * std::sin(a), colour);
    }
  }
  void rect(int col0, int row0, int cols, int rows, const std::uint8_t* colour) {
    for (int r = row0; r < row0 + rows; ++r)
      for (int c = col0; c < col0 + cols; ++c) set(c, r, colour);
  }

 private:
  double mpp() const { return options_.metres_per_pixel; }
  RgbImage& image_;
  const BevOptions& options_;
};

// A 3 x 5 pixel font for the scale bar's label: the digits and 'm' (rows top-down, 3 bits each).
const std::uint8_t* glyph(char c) {
  static const std::uint8_t digits[10][5] = {
      {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
      {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  static const std::uint8_t m[5] = {0, 0, 7, 7, 5};
  static const std::uint8_t dot[5] = {0, 0, 0, 0, 2};
  if (c >= '0' && c <= '9') return digits[c - '0'];
  if (c == 'm') return m;
  if (c == '.') return dot;
  return nullptr;
}

void text(Canvas& canvas, int col, int row, const std::string& s, int scale,
          const std::uint8_t* colour) {
  for (char c : s) {
    if (const std::uint8_t* g = glyph(c)) {
      for (int r = 0; r < 5; ++r)
        for (int b = 0; b < 3; ++b)
          if (g[r] & (4 >> b)) canvas.rect(col + b * scale, row + r * scale, scale, scale, colour);
    }
    col += 4 * scale;
  }
}

void draw_grid(Canvas& canvas, const AreaLayout& layout) {
  const AreaGrid grid(layout);
  if (grid.rings().empty()) return;
  canvas.circle(grid.rings().front().inner_radius_m, bev_colour::kGrid);
  for (const Ring& ring : grid.rings()) {
    canvas.circle(ring.outer_radius_m, bev_colour::kGrid);
    for (std::uint32_t s = 0; s < ring.sectors; ++s) {
      const double a = 2 * kPi * s / ring.sectors;  // sector boundaries, as AreaGrid::sector_of
      canvas.line(ring.inner_radius_m * std::cos(a), ring.inner_radius_m * std::sin(a),
                  ring.outer_radius_m * std::cos(a), ring.outer_radius_m * std::sin(a),
                  bev_colour::kGrid);
    }
  }
}

void draw_scale_bar(Canvas& canvas, const RgbImage& image, const BevOptions& options) {
  const int margin = std::max(4, image.width / 50);
  const int length_px =
      static_cast<int>(std::lround(options.scale_bar_m / options.metres_per_pixel));
  if (length_px < 2 || length_px > image.width - 2 * margin) return;  // would not fit: leave it out
  const int thickness = std::max(2, image.height / 300);
  const int row = image.height - margin - thickness;
  canvas.rect(margin, row, length_px + 1, thickness, bev_colour::kScale);
  // A tick every metre (every 5 m when metres would crowd under 4 pixels), taller at the ends.
  const double step_m = 1.0 / options.metres_per_pixel >= 4 ? 1.0 : 5.0;
  for (double m = 0; m <= options.scale_bar_m + 1e-6; m += step_m) {
    const bool end = m == 0 || std::fabs(m - options.scale_bar_m) < 1e-6;
    const int tick = end ? 3 * thickness : 2 * thickness;
    const int col = margin + static_cast<int>(std::lround(m / options.metres_per_pixel));
    canvas.rect(col, row - tick, 1, tick, bev_colour::kScale);
  }
  char label[32];
  std::snprintf(label, sizeof(label), "%gm", static_cast<double>(options.scale_bar_m));
  const int scale = std::max(1, image.height / 250);
  text(canvas, margin + length_px + 3 * scale, row - 4 * scale, label, scale, bev_colour::kScale);
}

// libpng reports errors by longjmp: keep this function free of objects with destructors.
bool write_png_rows(std::FILE* file, const RgbImage& image, png_bytep* rows, std::string& error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) {
    error = "cannot initialise libpng";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    error = "cannot initialise libpng";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    error = "libpng failed while writing (disk full?)";
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

RgbImage render_bev(const PointView& points, const std::vector<std::uint8_t>& ground,
                    const BevOptions& options) {
  if (ground.size() != points.size())
    throw std::invalid_argument("render_bev: " + std::to_string(ground.size()) + " labels for " +
                                std::to_string(points.size()) + " points");
  if (!(options.range_m > 0.f) || !(options.metres_per_pixel > 0.f) ||
      !std::isfinite(options.range_m) || !std::isfinite(options.metres_per_pixel))
    throw std::invalid_argument("render_bev: range_m and metres_per_pixel must be finite and > 0");
  const double side = std::ceil(2.0 * options.range_m / options.metres_per_pixel);
  if (side < 16 || side > 16384)
    throw std::invalid_argument(
        "render_bev: image side of " + std::to_string(side) +
        " pixels is outside [16, 16384] (check range_m and metres_per_pixel)");
  RgbImage image;
  image.width = image.height = static_cast<int>(side);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0; i < image.rgb.size(); i += 3)
    std::memcpy(&image.rgb[i], bev_colour::kBackground, 3);

  Canvas canvas(image, options);
  if (options.layout) draw_grid(canvas, *options.layout);
  // Ground first, then non-ground over it: an obstacle standing on the road stays visible.
  for (int pass = 0; pass < 2; ++pass) {
    const bool want_ground = pass == 0;
    const std::uint8_t* colour = want_ground ? bev_colour::kGround : bev_colour::kNonGround;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if ((ground[i] != 0) != want_ground) continue;
      const float* p = points.xyz(i);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
      canvas.plot(p[0], p[1], colour);
    }
  }
  draw_scale_bar(canvas, image, options);
  return image;
}

void write_png(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::runtime_error(path + ": image is empty or its pixel buffer has the wrong size");
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    throw std::runtime_error(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int r = 0; r < image.height; ++r)
    rows[r] = const_cast<png_bytep>(image.at(0, r));  // libpng's API is not const-correct
  std::string error;
  const bool ok = write_png_rows(file, image, rows.data(), error);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) {
    std::remove(path.c_str());
    throw std::runtime_error(path + ": " + (ok ? "cannot finish writing" : error));
  }
}

}  // namespace plane_ground::eval
