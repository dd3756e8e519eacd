// Dev-only (not installed, not built by default): renders a scenario's bird's-eye and side views to
// PNG so a change to the simulator can be looked at.
//   plane_ground_sim_render SCENARIO OUT_PREFIX [SEED]   ->  OUT_PREFIX_top.png,
//   OUT_PREFIX_side.png
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "plane_ground/sim/simulator.h"

namespace {

using plane_ground::sim::label::kBuilding;

std::uint32_t crc32(const std::uint8_t* p, std::size_t n, std::uint32_t c = 0xffffffffu) {
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c;
}

// A minimal PNG writer: RGB8, zlib "stored" blocks (no compression), so no dependency.
bool write_png(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + 3 * w * y, rgb.begin() + 3 * w * (y + 1));
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  for (std::size_t off = 0; off < raw.size() || off == 0;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - off);
    const bool last = off + n == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(n & 0xff);
    z.push_back(n >> 8);
    z.push_back(~n & 0xff);
    z.push_back((~n >> 8) & 0xff);
    z.insert(z.end(), raw.begin() + off, raw.begin() + off + n);
    off += n;
    if (last) break;
  }
  const std::uint32_t adler = (b << 16) | a;
  for (int s = 24; s >= 0; s -= 8) z.push_back((adler >> s) & 0xff);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  auto be32 = [&](std::uint32_t v) {
    const std::uint8_t q[4] = {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8),
                               std::uint8_t(v)};
    std::fwrite(q, 1, 4, f);
  };
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    be32(static_cast<std::uint32_t>(data.size()));
    std::vector<std::uint8_t> td(type, type + 4);
    td.insert(td.end(), data.begin(), data.end());
    std::fwrite(td.data(), 1, td.size(), f);
    be32(crc32(td.data(), td.size()) ^ 0xffffffffu);
  };
  const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  std::fwrite(sig, 1, 8, f);
  std::vector<std::uint8_t> ihdr = {std::uint8_t(w >> 24),
                                    std::uint8_t(w >> 16),
                                    std::uint8_t(w >> 8),
                                    std::uint8_t(w),
                                    std::uint8_t(h >> 24),
                                    std::uint8_t(h >> 16),
                                    std::uint8_t(h >> 8),
                                    std::uint8_t(h),
                                    8,
                                    2,
                                    0,
                                    0,
                                    0};
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
  return std::fclose(f) == 0;
}

std::array<std::uint8_t, 3> colour(std::uint32_t l) {
  static const std::map<std::uint32_t, std::array<std::uint8_t, 3>> k = {
      {1, {255, 0, 255}},         {10, {100, 150, 245}}, {18, {80, 30, 180}}, {30, {255, 30, 30}},
      {40, {160, 160, 160}},      {44, {255, 150, 255}}, {48, {75, 0, 75}},   {49, {175, 0, 75}},
      {kBuilding, {255, 200, 0}}, {51, {255, 120, 50}},  {70, {0, 175, 0}},   {71, {135, 60, 0}},
      {72, {150, 240, 80}},       {80, {255, 240, 150}}};
  const auto it = k.find(l);
  return it == k.end() ? std::array<std::uint8_t, 3>{255, 255, 255} : it->second;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO OUT_PREFIX [SEED]\n", argv[0]);
    return 2;
  }
  const auto sc = plane_ground::sim::scenario(argv[1]);
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const auto scan = plane_ground::sim::simulate(sc, seed);
  const int w = 1000, h = 1000;  // top: 100 m x 100 m, 0.1 m per pixel; side: x vs z, 0.1 m/px
  std::vector<std::uint8_t> top(3 * w * h, 0), side(3 * w * 400, 0);
  std::map<std::uint32_t, std::size_t> counts;
  std::size_t ground_near = 0, ground_far = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float x = scan.xyz[3 * i], y = scan.xyz[3 * i + 1], z = scan.xyz[3 * i + 2];
    if (!std::isfinite(x)) continue;
    ++counts[scan.labels[i]];
    if (plane_ground::sim::is_ground_label(scan.labels[i]))
      ++(std::hypot(x, y) > 40.f ? ground_far : ground_near);
    const auto c = colour(scan.labels[i]);
    const int u = static_cast<int>(std::floor(w / 2 - y * 10)),
              v = static_cast<int>(h / 2 - x * 10);
    if (u >= 0 && u < w && v >= 0 && v < h)
      for (int k = 0; k < 3; ++k) top[3 * (v * w + u) + k] = c[k];
    // Side view: the |y| < 12 m slice, x horizontal, z up (z = +10 m at the top row).
    const int su = static_cast<int>(w / 2 + x * 10), sv = static_cast<int>(200 - z * 20);
    if (std::fabs(y) < 12.f && su >= 0 && su < w && sv >= 0 && sv < 400)
      for (int k = 0; k < 3; ++k) side[3 * (sv * w + su) + k] = c[k];
  }
  const std::string prefix = argv[2];
  if (!write_png(prefix + "_top.png", w, h, top) ||
      !write_png(prefix + "_side.png", w, 400, side)) {
    std::fprintf(stderr, "cannot write %s_*.png\n", prefix.c_str());
    return 1;
  }
  std::printf("%s: %zu points (%u x %u)\n", argv[1], scan.size(), scan.width, scan.height);
  std::printf("  ground within 40 m: %zu, beyond: %zu\n", ground_near, ground_far);
  for (const auto& [l, n] : counts) std::printf("  label %3u: %zu\n", l, n);
  return 0;
}
