// Small, inline 3-vector and quaternion maths shared by every pipeline stage (no Eigen in hot paths).
#pragma once

#include <cmath>

namespace g2u {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
/// Standard gravity in m/s^2 (accelerometers report in g).
inline constexpr double kGravity_m_s2 = 9.80665;

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline constexpr Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline constexpr Vec3 operator*(double s, Vec3 a) { return a * s; }
inline constexpr Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline constexpr bool operator==(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
/// Unit vector along a; returns a unchanged when its norm is zero.
inline Vec3 normalized(Vec3 a) {
  const double n = norm(a);
  return n > 0.0 ? a / n : a;
}
inline bool is_finite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

/// Unit quaternion, scalar first. As an orientation it maps sensor-frame vectors into the earth
/// frame: v_earth = q * v_sensor * conj(q).
struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline constexpr Quat operator*(Quat a, Quat b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline constexpr bool operator==(Quat a, Quat b) {
  return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z;
}
inline constexpr Quat conj(Quat q) { return {q.w, -q.x, -q.y, -q.z}; }
inline double norm(Quat q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }
inline Quat normalized(Quat q) {
  const double n = norm(q);
  return n > 0.0 ? Quat{q.w / n, q.x / n, q.y / n, q.z / n} : Quat{};
}
inline bool is_finite(Quat q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
/// Rotates v by the unit quaternion q (q v q*).
inline constexpr Vec3 rotate(Quat q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
/// Quaternion of a rotation by angle_rad about a unit axis.
inline Quat from_axis_angle(Vec3 axis, double angle_rad) {
  const double h = 0.5 * angle_rad;
  const double s = std::sin(h);
  return {std::cos(h), axis.x * s, axis.y * s, axis.z * s};
}
/// Quaternion of the rotation vector r (axis * angle, rad).
inline Quat from_rotation_vector(Vec3 r) {
  const double angle = norm(r);
  if (angle < 1e-12) return normalized(Quat{1.0, 0.5 * r.x, 0.5 * r.y, 0.5 * r.z});
  return from_axis_angle(r / angle, angle);
}
/// Rotation angle of q in rad, in [0, pi].
inline double angle_of(Quat q) {
  const double w = std::fabs(q.w) > 1.0 ? 1.0 : std::fabs(q.w);
  return 2.0 * std::acos(w);
}

/// Intrinsic Z-Y'-X'' (yaw, pitch, roll) angles in rad.
struct Euler {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

inline Euler to_euler(Quat q) {
  Euler e;
  e.roll_rad = std::atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
  double sp = 2.0 * (q.w * q.y - q.z * q.x);
  sp = sp > 1.0 ? 1.0 : (sp < -1.0 ? -1.0 : sp);
  e.pitch_rad = std::asin(sp);
  e.yaw_rad = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return e;
}
inline Quat from_euler(Euler e) {
  return from_axis_angle({0, 0, 1}, e.yaw_rad) * from_axis_angle({0, 1, 0}, e.pitch_rad) *
         from_axis_angle({1, 0, 0}, e.roll_rad);
}

inline constexpr double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace g2u
