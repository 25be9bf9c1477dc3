// Madgwick's gradient-descent orientation filter (2010 report), IMU (6-axis) and MARG (9-axis).
//
// Frames: the filter runs in Madgwick's own earth frame NWU (x = magnetic north, z = up), as in
// the report; orientation() converts to the console's ENU. In 6-axis use the heading is whatever
// the gyro integrates from the start (the earth x axis is the sensor x axis at start).
// The MARG path implements the report's maths with the reference field b = (|h_xy|, 0, h_z);
// npm ahrs (and the original C code) use half of it (see docs/estimators.md).
#pragma once

#include "g2u/estimator_input.hpp"
#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u {

/// Madgwick tuning, in user units.
struct MadgwickParams {
  /// Gain of the gradient step, rad/s: beta = sqrt(3/4) * gyro error. Default 0.1 (a MEMS gyro
  /// with ~6.6 deg/s error: fast convergence, ~1 deg static noise); BROAD comparisons use 0.12.
  double beta = 0.1;
  /// Use the magnetometer (MARG) when a sample carries one. Default true.
  bool use_mag = true;
  /// Start from the first trusted sample's tilt (and heading, with mag) instead of identity.
  /// Default false (the report's and npm ahrs' behaviour: start at identity and converge).
  bool init_from_first_sample = false;
  /// Reproduce the original C code's (and npm ahrs') MARG slip, which uses half the reference
  /// field (b/2) and so weights the magnetometer half as much. For comparisons only. Default false.
  bool legacy_half_field = false;
  /// Screening limits for bad input.
  InputLimits limits;
};

/// Everything that evolves; get/set it to save, restore and replay.
struct MadgwickState {
  Quat q_nwu;                ///< sensor-to-earth, earth frame NWU, unit, scalar first
  bool initialised = false;  ///< the first trusted sample was seen (init_from_first_sample)
  /// Heading re-alignment made by the latest update or reacquire (earth turned about up, + ccw), rad.
  double heading_step_rad = 0.0;
  EstimatorCounters counters;  ///< what the screening rejected
};

class Madgwick {
 public:
  explicit Madgwick(const MadgwickParams& params = {}) : params_(params) {}

  /// One step from a sample in sensor units (deg/s, g, uT) over dt_s seconds. Bad samples are
  /// skipped and counted (see screen_sample); the result is always a finite unit quaternion.
  /// Returns orientation(). Allocation-free; any rate.
  Quat update(const ImuSample& s, double dt_s);
  /// Re-initialises from one sample after a gap or a persistent disagreement (Reacquisition):
  /// the inclination from the accelerometer by the smallest rotation (which keeps the heading);
  /// with a usable magnetometer the heading too, reported as heading_step_rad(). An unusable
  /// accelerometer (non-finite, zero, saturated) changes nothing. Returns orientation().
  Quat reacquire(const ImuSample& s);
  /// The heading step of the latest update or reacquire (only reacquire makes one), rad.
  double heading_step_rad() const { return state_.heading_step_rad; }

  /// Raw report maths, NWU. gyr in rad/s; acc and mag in any unit (normalised inside; a zero
  /// vector disables that correction). Inputs must be finite and dt_s > 0 (not checked here).
  static Quat step_imu(Quat q, Vec3 gyr_rad_s, Vec3 acc, double beta, double dt_s);
  static Quat step_marg(Quat q, Vec3 gyr_rad_s, Vec3 acc, Vec3 mag, double beta, double dt_s,
                        bool legacy_half_field = false);
  /// Orientation (NWU) that explains acc (and mag, when non-zero) exactly; heading 0 without mag.
  static Quat from_acc_mag(Vec3 acc, Vec3 mag);

  /// Sensor-to-earth, ENU, scalar first.
  Quat orientation() const;
  const MadgwickState& state() const { return state_; }
  void set_state(const MadgwickState& s);
  void reset() { state_ = MadgwickState{}; }
  const MadgwickParams& params() const { return params_; }
  /// beta must be finite and >= 0; others are ignored (returns false).
  bool set_beta(double beta);

 private:
  MadgwickParams params_;
  MadgwickState state_;
};

/// Earth-frame change NWU -> ENU: q_enu = kNwuToEnu * q_nwu (a +90 deg turn about up).
inline constexpr Quat kNwuToEnu{0.70710678118654752440, 0.0, 0.0, 0.70710678118654752440};

}  // namespace g2u
