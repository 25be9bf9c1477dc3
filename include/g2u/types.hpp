// Value types that flow through the Glove2UAV pipeline, from glove frame to haptic cue.
//
// Conventions (see docs/architecture.md):
// - Time: glove time is `t_us` (glove clock, microseconds, monotonic, uint64). Console time is
//   `now_us` (console monotonic clock, microseconds, int64), read once at the edge and passed in.
// - Hand frame (docs/gestures.md, "Frames and signs"): x toward the fingertips, y toward the thumb side of a
// right hand (left),
//   z out of the back of the hand. Flat and palm down reads acc = (0, 0, +1 g).
// - Earth frame: ENU. Orientation quaternions map sensor vectors to earth (scalar first).
// - Vehicle commands are in the body frame of the UAV: forward, right, down (MAVLink BODY_NED);
//   a positive yaw rate turns clockwise seen from above (to the right).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "g2u/math.hpp"

namespace g2u {

/// Console monotonic time in microseconds.
using TimeUs = std::int64_t;

/// The IMUs a glove may carry. The wrist (back of the hand) is mandatory.
enum class ImuId : std::uint8_t { wrist = 0, thumb, index, middle, ring, little };
inline constexpr int kImuCount = 6;
inline constexpr int kFingerCount = 5;  ///< thumb..little; finger i is ImuId(i + 1)
inline constexpr std::array<const char*, kImuCount> kImuNames = {"wrist",  "thumb", "index",
                                                                 "middle", "ring",  "little"};
inline constexpr int index_of(ImuId id) { return static_cast<int>(id); }

/// One inertial sample of one IMU, in sensor units.
struct ImuSample {
  Vec3 acc_g;      ///< specific force, g (reads +1 g up at rest)
  Vec3 gyr_deg_s;  ///< angular rate, deg/s
  Vec3 mag_uT;     ///< magnetic field, uT; meaningful only when has_mag
  bool has_mag = false;
};

/// A decoded glove frame (protocol v1, docs/protocol.md).
struct GloveFrame {
  std::string glove_id;    ///< "glove" field
  std::uint32_t seq = 0;   ///< frame counter, wraps
  std::uint64_t t_us = 0;  ///< glove clock, microseconds
  std::array<ImuSample, kImuCount> imu{};
  std::uint8_t present_mask = 0;  ///< bit index_of(id) set when imu[id] was in the frame
  double bat_v = std::numeric_limits<double>::quiet_NaN();  ///< battery voltage, NaN if absent
  std::uint32_t btn = 0;                                    ///< button bits; bit 0 = Reset pose
  std::uint32_t boot = 0;  ///< boot counter of an authenticated frame (docs/protocol.md); 0 if absent
  bool has_boot = false;   ///< the frame carried "boot"

  bool has(ImuId id) const { return (present_mask >> index_of(id)) & 1u; }
};

/// State of one finger after estimation and referencing.
struct FingerState {
  bool present = false;   ///< this finger's IMU is in the current frame and not stale
  double flex_deg = 0.0;  ///< flexion relative to the wrist; 0 = open (as calibrated), + = closing
  double flex_rate_deg_s = 0.0;
  double closure = 0.0;  ///< flex mapped onto the calibrated open..closed range, 0..1
};

/// Hand attitude after estimation and the reference pose, the input of gesture recognition.
struct HandPose {
  std::uint64_t t_us = 0;      ///< glove time of the frame this pose comes from
  Quat wrist_q;                ///< wrist orientation, sensor-to-earth (ENU)
  Quat wrist_rel_q;            ///< wrist orientation relative to the reference pose
  bool reference_set = false;  ///< a reference pose exists (Reset pose or calibration)
  /// Attitude relative to the reference, with the signs of the mapping (docs/gestures.md):
  double tilt_forward_deg = 0.0;  ///< fingertips down is positive
  double tilt_right_deg = 0.0;    ///< right side down is positive
  double yaw_left_deg = 0.0;      ///< counter-clockwise seen from above is positive
  Vec3 wrist_rate_deg_s;          ///< calibrated wrist gyro, hand frame
  std::array<FingerState, kFingerCount> fingers{};
  bool quasi_static = false;  ///< the hand is nearly still
  bool finger_lock = false;   ///< finger gestures are suppressed (Finger Lock)
};

/// A discrete gesture recognised from the fingers.
enum class GestureKind : std::uint8_t { gripper_close, gripper_open, altitude_up, altitude_down };

/// The gesture's name in the API, the recording and the ROS gesture topic (docs/gestures.md).
inline const char* to_string(GestureKind kind) {
  switch (kind) {
    case GestureKind::gripper_close:
      return "gripper_close";
    case GestureKind::gripper_open:
      return "gripper_open";
    case GestureKind::altitude_up:
      return "altitude_up";
    case GestureKind::altitude_down:
      return "altitude_down";
  }
  return "unknown";
}

struct GestureEvent {
  GestureKind kind = GestureKind::gripper_close;
  std::uint64_t t_us = 0;  ///< glove time at which it was recognised
};

enum class GripperAction : std::uint8_t { none, close, open };

/// What the operator's hand asks for, before the safety arbiter.
struct FlightIntent {
  double forward_m_s = 0.0;      ///< body frame, + forward
  double right_m_s = 0.0;        ///< body frame, + right
  double yaw_rate_deg_s = 0.0;   ///< + clockwise seen from above
  double altitude_step_m = 0.0;  ///< requested change of the altitude target (0 = none)
  GripperAction gripper = GripperAction::none;
  bool motion_requested = false;  ///< attitude is outside the deadzone
};

/// Flight state as reported by the UAV link.
enum class LandedState : std::uint8_t { unknown, on_ground, in_air, taking_off, landing };

/// A message severity, 0 emergency .. 7 debug (RFC 5424 syslog levels, as MAVLink's MAV_SEVERITY):
/// "emergency", "alert", "critical", "error", "warning", "notice", "info", "debug".
inline const char* severity_name(int severity) {
  constexpr const char* kNames[] = {"emergency", "alert",  "critical", "error",
                                    "warning",   "notice", "info",     "debug"};
  return severity >= 0 && severity < 8 ? kNames[severity] : "unknown";
}

/// Telemetry from the UAV, as received by the console.
struct Telemetry {
  TimeUs now_us = 0;     ///< console time of reception
  bool link_ok = false;  ///< the link has heard the UAV recently
  bool armed = false;
  LandedState landed = LandedState::unknown;
  std::string mode;  ///< e.g. "OFFBOARD", "GUIDED", "SIM"
  Vec3 pos_ned_m;    ///< local position, NED, m
  Vec3 vel_ned_m_s;  ///< local velocity, NED, m/s
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double battery_v = std::numeric_limits<double>::quiet_NaN();
  double battery_pct = std::numeric_limits<double>::quiet_NaN();
  bool gripper_closed = false;

  double altitude_m() const { return -pos_ned_m.z; }
  double ground_speed_m_s() const { return std::hypot(vel_ned_m_s.x, vel_ned_m_s.y); }
};

/// Velocity setpoint and actions after the safety arbiter, the only thing sent to the UAV.
struct FlightCommand {
  TimeUs now_us = 0;
  double forward_m_s = 0.0;     ///< body frame
  double right_m_s = 0.0;       ///< body frame
  double down_m_s = 0.0;        ///< body frame, + down
  double yaw_rate_deg_s = 0.0;  ///< + clockwise seen from above
  double altitude_target_m = 0.0;
  GripperAction gripper = GripperAction::none;  ///< an action to send once, or none
  bool motion_enabled = false;                  ///< false: the setpoint is zero velocity (hover)
  bool glove_fresh = false;                     ///< derived from a glove frame younger than the stale limit
};

enum class HapticPattern : std::uint8_t { off, pulse, continuous };

/// A vibrotactile cue to send to the glove (docs/protocol.md, "Console -> glove: haptic command").
struct HapticCue {
  int level = 0;           ///< 0 = off, 1..N graded
  double intensity = 0.0;  ///< 0..1
  HapticPattern pattern = HapticPattern::off;
  std::uint32_t period_ms = 0;  ///< pulse period
  std::uint32_t ttl_ms = 0;     ///< motors stop when no refresh arrives within this time
};

inline const char* to_string(HapticPattern p) {
  switch (p) {
    case HapticPattern::off:
      return "off";
    case HapticPattern::pulse:
      return "pulse";
    case HapticPattern::continuous:
      return "continuous";
  }
  return "off";
}

}  // namespace g2u
