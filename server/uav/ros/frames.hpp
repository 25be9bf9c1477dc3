// ROS REP 103 frames (world ENU, body FLU) <-> the console's (world NED, body FRD): pure maths.
//
// Positions and world velocities: NED = (y, x, -z) of ENU. Body vectors: FRD = (x, -y, -z) of FLU.
// Attitude: roll is the same, pitch changes sign, yaw_ned = pi/2 - yaw_enu (yaw_enu 0 = facing
// east, counter-clockwise; yaw_ned 0 = facing north, clockwise).
#pragma once

#include <algorithm>
#include <cmath>

#include "g2u/math.hpp"

namespace g2u::uav::roslink {

struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

struct Euler {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

inline Vec3 enu_to_ned(const Vec3& v) { return {v.y, v.x, -v.z}; }
inline Vec3 ned_to_enu(const Vec3& v) { return {v.y, v.x, -v.z}; }
inline Vec3 flu_to_frd(const Vec3& v) { return {v.x, -v.y, -v.z}; }
inline Vec3 frd_to_flu(const Vec3& v) { return {v.x, -v.y, -v.z}; }

inline double wrap_pi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

/// Z-Y-X Euler angles of a unit quaternion (body to world).
inline Euler euler_of(const Quat& q) {
  Euler e;
  e.roll_rad = std::atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y));
  e.pitch_rad = std::asin(std::clamp(2 * (q.w * q.y - q.z * q.x), -1.0, 1.0));
  e.yaw_rad = std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
  return e;
}

/// The console's NED/FRD attitude of a REP 103 ENU/FLU orientation.
inline Euler ned_attitude_of_enu(const Quat& q_enu_flu) {
  const Euler e = euler_of(q_enu_flu);
  return {e.roll_rad, -e.pitch_rad, wrap_pi(kPi / 2 - e.yaw_rad)};
}

/// v rotated by the unit quaternion q (body -> world).
inline Vec3 rotate(const Quat& q, const Vec3& v) {
  // t = 2 q_vec x v; v' = v + w t + q_vec x t
  const double tx = 2 * (q.y * v.z - q.z * v.y), ty = 2 * (q.z * v.x - q.x * v.z),
               tz = 2 * (q.x * v.y - q.y * v.x);
  return {v.x + q.w * tx + (q.y * tz - q.z * ty), v.y + q.w * ty + (q.z * tx - q.x * tz),
          v.z + q.w * tz + (q.x * ty - q.y * tx)};
}

inline bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
         std::abs(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z - 1.0) < 0.1;
}

}  // namespace g2u::uav::roslink
