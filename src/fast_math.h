// Internal helpers shared by the core's translation units; not installed.
#pragma once

#include <cmath>

namespace plane_ground::detail {

/// atan(t) on [0, 1] as an odd polynomial (max error 1.7e-6 rad).
inline float atan_unit(float t) {
  const float t2 = t * t;
  return t *
         (0.99997726f +
          t2 * (-0.33262347f +
                t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
}

/// atan(t) for any finite t (radians), same accuracy: atan(t) = pi/2 - atan(1/t) beyond 1.
inline float atan_fast(float t) {
  const float a = std::fabs(t);
  const float result = a <= 1.f ? atan_unit(a) : 1.57079633f - atan_unit(1.f / a);
  return t < 0.f ? -result : result;
}

/// Azimuth of (x, y) as a fraction of a full turn, in [0, 1). A polynomial arctangent (max error
/// 1.7e-6 rad, 0.13 mm at 80 m) instead of std::atan2: the area lookup runs once per point and
/// atan2 alone would cost more than the rest of it. Deterministic: pure float arithmetic.
inline float azimuth_turns(float x, float y) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float big = ax > ay ? ax : ay;
  if (big == 0.f) return 0.f;
  const float small = ax > ay ? ay : ax;
  const float t = small / big;           // in [0, 1]
  float a = atan_unit(t) * 0.15915494f;  // in turns: 1 / (2 pi)
  if (ay > ax) a = 0.25f - a;
  if (x < 0.f) a = 0.5f - a;
  if (y < 0.f) a = 1.f - a;
  return a >= 1.f ? 0.f : a;
}

}  // namespace plane_ground::detail
