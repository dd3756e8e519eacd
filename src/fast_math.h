// Internal helpers shared by the core's translation units; not installed.
#pragma once

#include <cmath>

namespace plane_ground::detail {

/// Azimuth of (x, y) as a fraction of a full turn, in [0, 1). A polynomial arctangent (max error
/// 1.7e-6 rad, 0.13 mm at 80 m) instead of std::atan2: the area lookup runs once per point and
/// atan2 alone would cost more than the rest of it. Deterministic: pure float arithmetic.
inline float azimuth_turns(float x, float y) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float big = ax > ay ? ax : ay;
  if (big == 0.f) return 0.f;
  const float small = ax > ay ? ay : ax;
  const float t = small / big;  // in [0, 1]
  const float t2 = t * t;
  // atan(t) on [0, 1] as an odd polynomial (max error 1.7e-6 rad), then in turns.
  const float atan_t =
      t * (0.99997726f +
           t2 * (-0.33262347f +
                 t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
  float a = atan_t * 0.15915494f;  // 1 / (2 pi)
  if (ay > ax) a = 0.25f - a;
  if (x < 0.f) a = 0.5f - a;
  if (y < 0.f) a = 1.f - a;
  return a >= 1.f ? 0.f : a;
}

}  // namespace plane_ground::detail
