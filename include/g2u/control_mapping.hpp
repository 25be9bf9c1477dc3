// Control mapping: wrist attitude (relative to the reference) and gesture events -> FlightIntent.
//
// Each axis: |angle| <= deadzone -> 0; beyond it u = (|angle| - deadzone) / (full_scale - deadzone)
// clamped to 0..1, shaped by expo (out = (1 - expo) u + expo u^3), signed, times the axis maximum.
//   forward_m_s     = + shape(tilt_forward)  * max_speed    (fingertips down -> forward)
//   right_m_s       = + shape(tilt_right)    * max_speed    (right side down -> right)
//   yaw_rate_deg_s  = - shape(yaw_left)      * max_yaw_rate (hand counter-clockwise -> yaw left;
//                                                           FlightIntent's yaw rate is + clockwise)
// The horizontal vector is then scaled down, keeping its direction, so its norm <= max_speed.
// No reference pose (or a non-finite attitude) -> zero velocities, motion_requested = false; the
// gesture actions (altitude step, gripper) still pass: the safety arbiter decides what is allowed.
#pragma once

#include <cmath>
#include <cstdint>

#include "g2u/gestures.hpp"
#include "g2u/types.hpp"

namespace g2u {

/// Deadzone, full scale and expo of one attitude axis.
struct AxisShape {
  double deadzone_deg = 5.0;     ///< no output within +-deadzone, deg
  double full_scale_deg = 30.0;  ///< full output at and beyond this angle, deg (> deadzone)
  double expo = 0.3;             ///< 0 linear .. 1 cubic: finer control near the deadzone
};

struct ControlMappingParams {
  /// Fingertips down/up -> forward/backward. Default deadzone 5, full scale 30 deg, expo 0.3.
  AxisShape forward{5.0, 30.0, 0.3};
  /// Right/left side down -> right/left. Default deadzone 5, full scale 30 deg, expo 0.3.
  AxisShape right{5.0, 30.0, 0.3};
  /// Counter-clockwise/clockwise -> yaw left/right. Default deadzone 8, full scale 45 deg, expo 0.3.
  AxisShape yaw{8.0, 45.0, 0.3};
  /// Horizontal speed at full scale (per axis and for the vector), m/s. Default 4 m/s.
  double max_speed_m_s = 4.0;
  /// Yaw rate at full scale, deg/s. Default 45 deg/s.
  double max_yaw_rate_deg_s = 45.0;
  /// Altitude change per altitude_up / altitude_down gesture, m. Default 0.5 m.
  double step_m = 0.5;
};

struct ControlMappingState {
  std::uint64_t rejected = 0;  ///< poses with a non-finite attitude (zero intent)
};

class ControlMapping {
 public:
  explicit ControlMapping(const ControlMappingParams& params = {});

  /// Maps one pose and the gesture events recognised from it. Stateless apart from counters.
  FlightIntent update(const HandPose& pose, const GestureEvents& events = {});

  const ControlMappingParams& params() const { return params_; }
  void set_params(const ControlMappingParams& params) { params_ = params; }
  const ControlMappingState& state() const { return state_; }
  void set_state(const ControlMappingState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// Shaped axis output in -1..1 (0 inside the deadzone, 0 for a non-finite angle).
  static double shape(double angle_deg, const AxisShape& axis);
  /// True when the angle is outside the axis deadzone.
  static bool outside(double angle_deg, const AxisShape& axis) {
    return std::fabs(angle_deg) > axis.deadzone_deg;
  }

 private:
  ControlMappingParams params_;
  ControlMappingState state_;
};

}  // namespace g2u
