// Finger flexion per finger: a first-order complementary filter of the finger IMU relative to the wrist.
//
// Flexion axis: the hand-frame +y axis (toward the thumb side). A finger closing toward the palm turns
// its x axis (fingertip) toward -z, which is a positive rotation about +y, so closing is positive.
// Both the gyro and the accelerometer are taken relative to the wrist IMU, so a tilted hand with
// straight fingers reads 0 flex and common linear acceleration of the hand cancels:
//   rate = gyr_finger.y - gyr_wrist.y                       (a hinge about y shares the y axis)
//   acc_flex = atan2(a_w.x, a_w.z) - atan2(a_f.x, a_f.z)    (gravity angle in the x-z plane)
//   flex = alpha * (flex + rate * dt) + (1 - alpha) * acc_flex,  alpha = tau / (tau + dt)
// (the rate is integrated with the trapezoidal rule over the previous and current sample). Before
// acc_flex is taken, the finger IMU's own acceleration from turning about the knuckle is removed:
// at lever r along the finger's x axis, a_finger = (-r rate^2, 0, -r d(rate)/dt) in m/s^2.
// The accelerometer weight (1 - alpha) is scaled down when it is untrustworthy: gravity nearly along
// y (hand rolled on its side), the two accelerometer norms disagree (finger accelerating), or either
// accelerometer saturates. The input frame must be calibrated (mounting rotation and gyro bias removed).
#pragma once

#include <array>
#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

struct FingerFilterParams {
  /// Complementary-filter time constant, s: alpha = tau / (tau + dt). Default 0.5 s.
  double tau_s = 0.5;
  /// Calibrated flex of the open finger per finger (thumb..little), deg; closure 0. Default 0 deg.
  std::array<double, kFingerCount> open_deg{0.0, 0.0, 0.0, 0.0, 0.0};
  /// Calibrated flex of the closed finger per finger (thumb..little), deg; closure 1. Default 70 deg.
  std::array<double, kFingerCount> closed_deg{70.0, 70.0, 70.0, 70.0, 70.0};
  /// A finger missing from the frames for longer than this reads present = false and is
  /// re-initialised from its accelerometer when it returns, ms. Default 200 ms.
  double present_timeout_ms = 200.0;
  /// A gap between two samples of one finger longer than this (or a backward jump of the glove
  /// clock larger than this) is a clock jump: no integration, re-initialise, ms. Default 100 ms.
  double max_dt_ms = 100.0;
  /// Accelerometer used only when gravity's component in the flexion (x-z) plane is at least this
  /// for both IMUs; full weight from twice this, g. Default 0.35 g.
  double min_plane_g = 0.35;
  /// Accelerometer weight falls linearly to 0 as | |a_finger| - |a_wrist| | grows to this, g.
  /// Default 0.25 g.
  double max_norm_mismatch_g = 0.25;
  /// Distance of the finger IMU from the knuckle along the finger, m; used to remove the centripetal
  /// and tangential acceleration of flexion from the finger accelerometer (0 disables). Default 0.03 m.
  double lever_m = 0.03;
  /// A gyro axis at or above this magnitude is saturated, deg/s. Default 1950 (2000 deg/s range).
  double gyro_saturation_deg_s = 1950.0;
  /// An accelerometer axis at or above this magnitude is saturated, g. Default 15.5 (16 g range).
  double acc_saturation_g = 15.5;
};

/// Counters of rejected or special samples (all fingers together).
struct FingerFilterCounters {
  std::uint64_t non_finite = 0;       ///< finger or wrist sample with NaN/Inf: sample ignored
  std::uint64_t non_positive_dt = 0;  ///< duplicate or reordered time stamp: sample ignored
  std::uint64_t clock_jumps = 0;      ///< gap > max_dt or large backward jump: re-initialised
  std::uint64_t gyro_saturated = 0;   ///< gyro saturated: angle taken from the accelerometer
  std::uint64_t timeouts = 0;         ///< finger went absent (present -> false)
  std::uint64_t restarts = 0;         ///< re-initialised on request (restart(): a gap in the stream)
};

/// Everything that evolves in the finger filter.
struct FingerFilterState {
  struct Finger {
    bool initialised = false;      ///< flex_deg holds an estimate
    bool present = false;          ///< reported presence
    std::uint64_t last_t_us = 0;   ///< glove time of the last accepted sample
    double flex_deg = 0.0;         ///< current flexion estimate, deg, in (-180, 180]
    double flex_rate_deg_s = 0.0;  ///< last relative flexion rate, deg/s
    bool restart_pending = false;  ///< re-initialise from the accelerometer at the next sample
  };
  std::array<Finger, kFingerCount> fingers{};
  FingerFilterCounters counters;
};

class FingerFilter {
 public:
  explicit FingerFilter(const FingerFilterParams& params = {});

  /// Processes one calibrated glove frame (time from frame.t_us) and returns the state of every
  /// finger (index i = ImuId(i + 1)). Frames are expected in glove-time order at any rate; a finger
  /// absent from a frame keeps its last estimate until present_timeout_ms passes.
  std::array<FingerState, kFingerCount> update(const GloveFrame& frame);

  /// Every finger re-initialises at its next sample from the accelerometers (or keeps its last
  /// estimate when they are unusable), as after a gap > max_dt_ms: the pipeline asks for it after
  /// a gap in the glove stream shorter than that (ReacquisitionParams::max_gap_ms).
  void restart();

  const FingerFilterParams& params() const { return params_; }
  void set_params(const FingerFilterParams& params) { params_ = params; }
  const FingerFilterState& state() const { return state_; }
  void set_state(const FingerFilterState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// Flex angle from the accelerometers alone (wrist and finger, any units), deg in (-180, 180].
  static double acc_flex_deg(Vec3 wrist_acc, Vec3 finger_acc);
  /// Closure 0..1 of a flex angle on the open..closed range (0 when the range is degenerate).
  static double closure_of(double flex_deg, double open_deg, double closed_deg);

 private:
  void update_finger(int i, const GloveFrame& frame);
  FingerState output_of(int i) const;
  /// Acceleration of the finger IMU from flexion about the knuckle, finger frame, g.
  Vec3 flexion_acc_g(double prev_rate_deg_s, double rate_deg_s, double dt_s) const;

  FingerFilterParams params_;
  FingerFilterState state_;
};

}  // namespace g2u
