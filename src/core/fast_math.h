// Internal helpers shared by the core's translation units; not installed.
//
// Written without branches (selects only, and no division that could trap on a lane the result
// does not use), so that the compiler vectorises the loops that call them; a scalar call gives the
// same bits as a vector lane.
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
  const bool beyond_one = a > 1.f;
  const float unit = atan_unit(beyond_one ? 1.f / a : a);  // 1 / a only where a > 1
  const float result = beyond_one ? 1.57079633f - unit : unit;
  return t < 0.f ? -result : result;
}

/// Azimuth of (x, y) as a fraction of a full turn, in [0, 1); 0 at the origin. A polynomial
/// arctangent (max error 1.7e-6 rad, 0.13 mm at 80 m) instead of std::atan2: the area lookup runs
/// once per point and atan2 alone would cost more than the rest of it. Deterministic: pure float
/// arithmetic.
inline float azimuth_turns(float x, float y) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const bool steep = ay > ax;
  const float big = steep ? ay : ax;
  const float small = steep ? ax : ay;
  // At the origin small = big = 0: divide by 1 rather than 0, giving t = 0.
  const float t = small / (big > 0.f ? big : 1.f);  // in [0, 1]
  float a = atan_unit(t) * 0.15915494f;             // in turns: 1 / (2 pi)
  a = steep ? 0.25f - a : a;
  a = x < 0.f ? 0.5f - a : a;
  a = y < 0.f ? 1.f - a : a;
  return a >= 1.f ? 0.f : a;
}

}  // namespace plane_ground::detail
