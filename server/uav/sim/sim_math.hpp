// Small maths shared by the multicopter model's translation units (internal to uav/sim).
#pragma once

#include <cmath>

#include "g2u/math.hpp"

namespace g2u::sim {

/// Scales the horizontal part of v down to at most max (z untouched).
inline Vec3 limit_horizontal(Vec3 v, double max) {
  const double n = std::sqrt(v.x * v.x + v.y * v.y);  // not hypot: 10x slower, no overflow here
  if (n > max && n > 0.0) {
    v.x *= max / n;
    v.y *= max / n;
  }
  return v;
}

/// Angle wrapped into (-pi, pi].
inline double wrap_pi(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace g2u::sim
