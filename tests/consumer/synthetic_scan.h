// The consumers' scan: flat ground 1.73 m below the sensor (rings every 0.5 m from 3 m to 30 m, a
// point every 2 degrees, with a deterministic ripple), then a 2 m box face 8 m ahead. Plain
// floats, x y z per point: no library type, so that every layer's consumer can use it.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

struct SyntheticScan {
  std::vector<float> xyz;
  std::size_t box_begin = 0;  // the box's first point
  std::size_t size() const { return xyz.size() / 3; }
};

inline SyntheticScan synthetic_scan() {
  SyntheticScan scan;
  auto add = [&](float x, float y, float z) { scan.xyz.insert(scan.xyz.end(), {x, y, z}); };
  for (int ring = 0; ring < 55; ++ring) {
    const float r = 3.f + 0.5f * static_cast<float>(ring);
    for (int step = 0; step < 180; ++step) {
      const float a = static_cast<float>(step) * 3.14159265f / 90.f;
      add(r * std::cos(a), r * std::sin(a),
          -1.73f + 0.01f * std::sin(7.f * a + static_cast<float>(ring)));
    }
  }
  scan.box_begin = scan.size();
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 15; ++j)
      add(8.f, -1.f + 0.1f * static_cast<float>(i), -1.4f + 0.1f * static_cast<float>(j));
  return scan;
}

// Whether a segmentation of the scan looks right: most of the ground found, most of the box not.
inline bool plausible(std::size_t ground, std::size_t box_ground, const SyntheticScan& scan) {
  return ground > scan.box_begin / 2 && box_ground < (scan.size() - scan.box_begin) / 2;
}
