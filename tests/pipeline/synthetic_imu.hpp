// Synthetic IMU motion for the estimator tests: exact strapdown truth, ideal sensors plus options.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u::test {

struct SynthSample {
  double t_s = 0.0;
  ImuSample s;
  Quat truth;  ///< sensor-to-ENU after this sample
};

struct SynthSpec {
  double rate_hz = 100.0;
  double duration_s = 10.0;
  Quat q0;                                         ///< initial sensor-to-ENU orientation
  std::function<Vec3(double)> omega_deg_s;         ///< true rate, sensor frame (null: still)
  std::function<Vec3(double)> lin_acc_enu_g;       ///< linear acceleration, earth frame (null: none)
  std::function<Vec3(double, Quat)> mag_extra_uT;  ///< extra field in the sensor frame (null: none)
  Vec3 gyr_bias_deg_s;                             ///< added to the gyro reading
  Vec3 field_enu_uT{0.0, 20.0, -40.0};             ///< earth field: north and down (dip ~63 deg)
  bool has_mag = true;
};

inline std::vector<SynthSample> synthesize(const SynthSpec& sp) {
  std::vector<SynthSample> out;
  const double dt = 1.0 / sp.rate_hz;
  const int n = static_cast<int>(std::lround(sp.duration_s * sp.rate_hz));
  out.reserve(static_cast<std::size_t>(n));
  Quat q = sp.q0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 1) * dt;
    const Vec3 w = sp.omega_deg_s ? sp.omega_deg_s(t - 0.5 * dt) : Vec3{};
    q = normalized(q * from_rotation_vector(w * (kDegToRad * dt)));
    const Quat qc = conj(q);
    const Vec3 lin = sp.lin_acc_enu_g ? sp.lin_acc_enu_g(t) : Vec3{};
    SynthSample s;
    s.t_s = t;
    s.truth = q;
    s.s.gyr_deg_s = w + sp.gyr_bias_deg_s;
    s.s.acc_g = rotate(qc, Vec3{0.0, 0.0, 1.0} + lin);
    s.s.mag_uT = rotate(qc, sp.field_enu_uT) + (sp.mag_extra_uT ? sp.mag_extra_uT(t, q) : Vec3{});
    s.s.has_mag = sp.has_mag;
    out.push_back(s);
  }
  return out;
}

/// Total angle between two orientations, deg.
inline double total_error_deg(Quat q, Quat r) { return angle_of(q * conj(r)) * kRadToDeg; }
/// Inclination (roll/pitch) part of the error, deg: 2 acos sqrt(e_w^2 + e_z^2).
inline double inclination_error_deg(Quat q, Quat r) {
  const Quat e = q * conj(r);
  const double c = std::sqrt(e.w * e.w + e.z * e.z);
  return 2.0 * std::acos(c > 1.0 ? 1.0 : c) * kRadToDeg;
}
/// Heading part of the error, deg: 2 atan |e_z / e_w|.
inline double heading_error_deg(Quat q, Quat r) {
  const Quat e = q * conj(r);
  return 2.0 * std::atan(std::fabs(e.z / e.w)) * kRadToDeg;
}

/// A busy hand: three incommensurate sinusoids per axis, peak ~amp_deg_s.
inline std::function<Vec3(double)> wobble(double amp_deg_s) {
  return [amp_deg_s](double t) {
    return Vec3{amp_deg_s * std::sin(2.0 * kPi * 0.31 * t) * 0.8,
                amp_deg_s * std::sin(2.0 * kPi * 0.53 * t + 1.0) * 0.7,
                amp_deg_s * std::sin(2.0 * kPi * 0.17 * t + 2.0)};
  };
}

}  // namespace g2u::test
