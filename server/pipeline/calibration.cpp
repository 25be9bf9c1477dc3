// Calibration application: value in, value out; no allocation, no Eigen (hot path, every frame).
#include "g2u/calibration.hpp"

#include <cmath>

namespace g2u {

namespace {

Vec3 mul(const std::array<double, 9>& m, Vec3 v) {
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}

double det3(const std::array<double, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
         m[2] * (m[3] * m[7] - m[4] * m[6]);
}

bool set_why(std::string* why, const char* text) {
  if (why != nullptr) *why = text;
  return false;
}

}  // namespace

ImuSample apply(const ImuCalibration& cal, const ImuSample& raw) {
  ImuSample out;
  const Vec3 a = raw.acc_g - cal.acc_offset_g;
  out.acc_g = rotate(cal.mounting, {a.x * cal.acc_scale.x, a.y * cal.acc_scale.y, a.z * cal.acc_scale.z});
  out.gyr_deg_s = rotate(cal.mounting, raw.gyr_deg_s - cal.gyro_bias_deg_s);
  out.has_mag = raw.has_mag;
  out.mag_uT = raw.has_mag ? rotate(cal.mounting, mul(cal.mag_soft_iron, raw.mag_uT - cal.mag_hard_iron_uT))
                           : raw.mag_uT;
  return out;
}

GloveFrame apply(const GloveCalibration& cal, const GloveFrame& frame) {
  GloveFrame out = frame;
  for (int i = 0; i < kImuCount; ++i) {
    if (frame.has(static_cast<ImuId>(i))) {
      const auto k = static_cast<std::size_t>(i);
      out.imu[k] = apply(cal.imu[k], frame.imu[k]);
    }
  }
  return out;
}

bool validate(const ImuCalibration& cal, std::string* why) {
  if (!is_finite(cal.mounting) || !is_finite(cal.gyro_bias_deg_s) || !is_finite(cal.acc_offset_g) ||
      !is_finite(cal.acc_scale) || !is_finite(cal.mag_hard_iron_uT)) {
    return set_why(why, "non-finite value");
  }
  for (double v : cal.mag_soft_iron) {
    if (!std::isfinite(v)) return set_why(why, "non-finite value in mag_soft_iron");
  }
  if (std::fabs(norm(cal.mounting) - 1.0) > 1e-3) return set_why(why, "mounting is not a unit quaternion");
  for (double s : {cal.acc_scale.x, cal.acc_scale.y, cal.acc_scale.z}) {
    if (s < 0.5 || s > 2.0) return set_why(why, "acc_scale outside [0.5, 2]");
  }
  if (std::fabs(det3(cal.mag_soft_iron)) <= 1e-6) return set_why(why, "mag_soft_iron is singular");
  return true;
}

bool validate(const GloveCalibration& cal, std::string* why) {
  for (const auto& imu : cal.imu) {
    if (!validate(imu, why)) return false;
  }
  for (const auto& f : cal.fingers) {
    if (!std::isfinite(f.flex_open_deg) || !std::isfinite(f.flex_closed_deg)) {
      return set_why(why, "non-finite finger range");
    }
  }
  if (!is_finite(cal.neutral.wrist_q) ||
      (cal.neutral.present && std::fabs(norm(cal.neutral.wrist_q) - 1.0) > 1e-3)) {
    return set_why(why, "neutral pose is not a unit quaternion");
  }
  return true;
}

}  // namespace g2u
