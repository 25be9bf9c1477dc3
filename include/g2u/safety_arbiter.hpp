// Safety arbiter: the only path from the operator's intent to a FlightCommand (docs/gestures.md, "Safety
// arbiter").
//
// Rules, whatever the input:
// - Only fresh glove data drives motion: an intent whose frame is older than stale_after_ms (or
//   none yet) gives a zero-velocity command (hover); after stale_action_after_ms in the air the
//   configured hold or land is requested through the alarms.
// - Glove gaps (the age of the last frame, from its arrival time frame_now_us to now_us): up to
//   ramp_after_ms nothing changes; from there forward, right and yaw rate are scaled down linearly
//   to exactly zero at zero_after_ms (altitude hold, steps and gripper are not scaled); the first
//   frame after the gap restores the full command at once.
// - Motion only while armed, in the air, with the UAV link alive and (by default) a reference pose.
// - Horizontal speed (vector norm), yaw rate, climb and descent rates never exceed the limits;
//   a non-finite intent is rejected whole (zero command) and counted.
// - Altitude: the target starts at the current altitude when motion becomes enabled, moves by the
//   intent's altitude steps, is clamped to [min_alt_m, max_alt_m], and is followed with
//   down_m_s = clamp(-alt_gain_1_s * (target - altitude), -max_climb_m_s, +max_descent_m_s).
// - Actions carried by an intent (altitude step, gripper) apply once per glove frame, identified by
//   (glove_t_us, frame_now_us): calling update again with the same intent does not repeat them.
#pragma once

#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

enum class StaleAction : std::uint8_t { hold, land };

struct SafetyArbiterParams {
  /// A glove gap up to this changes nothing, ms. Default 60 ms: 12 frames at 200 Hz, above the
  /// Wi-Fi jitter and short bursts a healthy link has (docs/gestures.md "Glove gaps").
  double ramp_after_ms = 60.0;
  /// From ramp_after_ms the velocity command falls linearly to zero at this gap, ms. Default 130 ms:
  /// with 50 Hz control ticks (20 ms apart) the command sent is zero at most 150 ms after the last frame.
  double zero_after_ms = 130.0;
  /// Glove data older than this is stale: motion disabled (hover, the altitude target re-taken when
  /// frames return), glove_stale alarm, takeoff refused, ms. Default 250 ms.
  double stale_after_ms = 250.0;
  /// Glove stale this long while flying -> the stale action is requested, ms. Default 3000 ms.
  double stale_action_after_ms = 3000.0;
  /// What the app should do then. Default hold.
  StaleAction stale_action = StaleAction::hold;
  /// Telemetry older than this (or link_ok false) means the UAV link is lost, ms. Default 1500 ms.
  double telemetry_timeout_ms = 1500.0;
  /// Horizontal speed limit (norm of forward, right), m/s. Default 4 m/s.
  double max_speed_m_s = 4.0;
  /// Yaw rate limit, deg/s. Default 45 deg/s.
  double max_yaw_rate_deg_s = 45.0;
  /// Climb rate limit, m/s. Default 1.0 m/s.
  double max_climb_m_s = 1.0;
  /// Descent rate limit, m/s. Default 0.7 m/s.
  double max_descent_m_s = 0.7;
  /// Altitude target limits, m above home. Default 0.5 .. 30 m.
  double min_alt_m = 0.5;
  double max_alt_m = 30.0;
  /// Proportional gain from altitude error to vertical speed, 1/s. Default 1.0.
  double alt_gain_1_s = 1.0;
  /// Motion requires a reference pose. Default true.
  bool require_reference = true;
};

/// The latest operator intent and the frame it came from.
struct SafetyInput {
  bool has_intent = false;       ///< an intent has been produced since start
  FlightIntent intent;           ///< from the control mapping
  std::uint64_t glove_t_us = 0;  ///< glove time of the intent's frame
  TimeUs frame_now_us = 0;       ///< console time that frame was received
  bool reference_set = false;    ///< HandPose::reference_set of that frame
};

/// Conditions the app must show (dashboard, glove) and act on.
struct SafetyAlarms {
  bool glove_stale = false;  ///< no fresh glove data: hovering
  bool glove_gap = false;    ///< fresh, but older than ramp_after_ms: velocity ramped down (or zero)
  double gap_scale = 1.0;    ///< factor on forward, right, yaw rate: 1 unchanged .. 0 (0 when stale)
  bool stale_action_requested = false;           ///< stale longer than stale_action_after_ms while flying
  bool stale_action_edge = false;                ///< stale_action_requested became true in this update
  StaleAction stale_action = StaleAction::hold;  ///< which action (from the params)
  bool uav_link_lost = false;                    ///< telemetry too old or link_ok false
  bool limited = false;                          ///< the intent was clamped to a limit
  bool rejected_input = false;                   ///< the intent was non-finite and replaced by zero
};

struct SafetyOutput {
  FlightCommand command;
  SafetyAlarms alarms;
};

struct SafetyArbiterState {
  bool have_applied = false;  ///< a frame's actions were applied
  std::uint64_t applied_glove_t_us = 0;
  TimeUs applied_frame_now_us = 0;
  bool target_valid = false;  ///< altitude_target_m is in use
  double altitude_target_m = 0.0;
  bool stale_action_active = false;
  std::uint64_t rejected_intents = 0;  ///< non-finite intents (per frame)
  std::uint64_t limited_commands = 0;  ///< updates in which a limit clamped the command
};

class SafetyArbiter {
 public:
  explicit SafetyArbiter(const SafetyArbiterParams& params = {});

  /// Decides the command to send now (call at the setpoint rate and on every new intent).
  SafetyOutput update(const SafetyInput& in, const Telemetry& telemetry, TimeUs now_us);

  const SafetyArbiterParams& params() const { return params_; }
  void set_params(const SafetyArbiterParams& params) { params_ = params; }
  const SafetyArbiterState& state() const { return state_; }
  void set_state(const SafetyArbiterState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// The one staleness rule (the engine, the snapshot and the pinned-glove check use it too): a
  /// glove frame received at frame_us is fresh at now_us while at most stale_after_ms old (and
  /// not from the future by as much: that is a bug, not fresh data).
  static bool glove_fresh(TimeUs frame_us, TimeUs now_us, const SafetyArbiterParams& params);
  /// True when an intent of that frame is fresh at now_us (glove_fresh of its frame's time).
  static bool glove_fresh(const SafetyInput& in, TimeUs now_us, const SafetyArbiterParams& params);
  /// The glove-gap factor on forward, right and yaw rate at now_us: 1 up to ramp_after_ms, linear
  /// to 0 at zero_after_ms, 0 beyond and when the intent is not fresh.
  static double gap_scale(const SafetyInput& in, TimeUs now_us, const SafetyArbiterParams& params);
  /// True when the UAV link counts as lost at now_us.
  static bool link_lost(const Telemetry& telemetry, TimeUs now_us, const SafetyArbiterParams& params);

 private:
  bool new_frame(const SafetyInput& in) const;
  void limit_motion(const FlightIntent& intent, double altitude_m, SafetyOutput& out);

  SafetyArbiterParams params_;
  SafetyArbiterState state_;
};

enum class TakeoffRefusal : std::uint8_t {
  none,
  no_reference,
  glove_stale,
  uav_link_lost,
  already_flying,
  altitude_out_of_limits
};

struct TakeoffCheck {
  bool allowed = false;
  TakeoffRefusal reason = TakeoffRefusal::none;
  const char* message = "";  ///< human-readable reason (static string), "" when allowed
};

/// Whether the console may send a takeoff to alt_m now: a reference pose must exist, the glove must
/// be fresh, the UAV link alive, the UAV not already flying, and alt_m within the altitude limits.
TakeoffCheck takeoff_allowed(bool reference_set, bool glove_fresh, double alt_m, const Telemetry& telemetry,
                             TimeUs now_us, const SafetyArbiterParams& params = {});

const char* to_string(TakeoffRefusal r);
const char* to_string(StaleAction a);

}  // namespace g2u
