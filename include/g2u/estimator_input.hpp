// Input screening shared by the wrist estimators: finite values, a sane time step, saturated sensors.
#pragma once

#include <cmath>
#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

/// Limits beyond which an input sample is not trusted.
struct InputLimits {
  /// A step longer than this is a clock jump or a long gap: nothing is integrated. Default 0.5 s.
  double max_dt_s = 0.5;
  /// |acc component| at or above this: the accelerometer is saturated (a +-16 g part). Default 15.9 g.
  double acc_saturation_g = 15.9;
  /// |gyr component| at or above this: the gyro is saturated (a +-2000 deg/s part). Default 1990 deg/s.
  double gyr_saturation_deg_s = 1990.0;
  /// A field norm above this is no magnetometer reading (parts measure up to ~4900 uT). Default 5000 uT.
  double mag_max_uT = 5000.0;
};

/// What the screening rejected, cumulative since construction or reset.
struct EstimatorCounters {
  std::uint64_t updates = 0;         ///< samples that were integrated
  std::uint64_t nonfinite = 0;       ///< skipped: NaN or inf in gyro, acc or dt
  std::uint64_t bad_dt = 0;          ///< skipped: dt <= 0 or dt > max_dt_s
  std::uint64_t saturated = 0;       ///< integrated without accelerometer correction (saturation)
  std::uint64_t mag_nonfinite = 0;   ///< mag flagged present but not finite or beyond mag_max_uT: 6-axis
  std::uint64_t numeric_resets = 0;  ///< the state went non-finite (never expected) and was reset
};

/// How one sample may be used.
struct ScreenedSample {
  bool integrate = false;    ///< false: skip the sample entirely (counted)
  bool acc_trusted = false;  ///< the accelerometer may correct the attitude
  bool mag_usable = false;   ///< the sample carries a finite magnetometer reading
};

/// Screens one sample and counts what it rejects. Pure, allocation-free.
inline ScreenedSample screen_sample(const ImuSample& s, double dt_s, const InputLimits& lim,
                                    EstimatorCounters& c) {
  ScreenedSample out;
  if (!is_finite(s.gyr_deg_s) || !is_finite(s.acc_g) || !std::isfinite(dt_s)) {
    ++c.nonfinite;
    return out;
  }
  if (!(dt_s > 0.0) || dt_s > lim.max_dt_s) {
    ++c.bad_dt;
    return out;
  }
  out.integrate = true;
  const Vec3& a = s.acc_g;
  const Vec3& g = s.gyr_deg_s;
  const bool acc_sat = std::fabs(a.x) >= lim.acc_saturation_g || std::fabs(a.y) >= lim.acc_saturation_g ||
                       std::fabs(a.z) >= lim.acc_saturation_g;
  const bool gyr_sat = std::fabs(g.x) >= lim.gyr_saturation_deg_s ||
                       std::fabs(g.y) >= lim.gyr_saturation_deg_s ||
                       std::fabs(g.z) >= lim.gyr_saturation_deg_s;
  out.acc_trusted = !(acc_sat || gyr_sat);
  if (!out.acc_trusted) ++c.saturated;
  if (s.has_mag) {
    const Vec3& m = s.mag_uT;
    out.mag_usable = is_finite(m) && std::fabs(m.x) <= lim.mag_max_uT && std::fabs(m.y) <= lim.mag_max_uT &&
                     std::fabs(m.z) <= lim.mag_max_uT;
    if (!out.mag_usable) ++c.mag_nonfinite;
  }
  ++c.updates;
  return out;
}

}  // namespace g2u
