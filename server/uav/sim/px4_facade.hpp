// A PX4-like autopilot facade around the simulated multicopter: a pure state machine (no sockets,
// no MAVLink encoding) fed decoded ground-station messages with their arrival time, enforcing
// PX4's rules: arming checks, OFFBOARD only with a live setpoint stream, offboard-loss and
// GCS-link-loss failsafes, and COMMAND_ACK results with real MAV_RESULT codes.
//
// Time: every input carries now_us (console monotonic microseconds, non-decreasing); the facade
// first advances the vehicle to now_us, then handles the input. The first call sets the epoch.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uav/sim/multicopter.hpp"

namespace g2u::sim {

/// MAV_RESULT (COMMAND_ACK.result).
enum class MavResult : std::uint8_t {
  accepted = 0,
  temporarily_rejected = 1,
  denied = 2,
  unsupported = 3,
  failed = 4,
  in_progress = 5,
};
const char* to_string(MavResult r);

/// MAV_CMD ids the facade understands.
inline constexpr std::uint16_t kCmdNavLand = 21;
inline constexpr std::uint16_t kCmdNavTakeoff = 22;
inline constexpr std::uint16_t kCmdDoSetMode = 176;
inline constexpr std::uint16_t kCmdDoGripper = 211;
inline constexpr std::uint16_t kCmdComponentArmDisarm = 400;
inline constexpr std::uint16_t kCmdSetMessageInterval = 511;
inline constexpr float kArmForceMagic = 21196.0f;  ///< ARM_DISARM param2: force

/// PX4 custom modes: custom_mode = main << 16 | sub << 24.
inline constexpr std::uint8_t kPx4MainManual = 1, kPx4MainAltctl = 2, kPx4MainPosctl = 3,
                              kPx4MainAuto = 4, kPx4MainAcro = 5, kPx4MainOffboard = 6,
                              kPx4MainStabilized = 7, kPx4MainRattitude = 8;
inline constexpr std::uint8_t kPx4AutoTakeoff = 2, kPx4AutoLoiter = 3, kPx4AutoLand = 6;
constexpr std::uint32_t px4_custom_mode(std::uint8_t main, std::uint8_t sub = 0) {
  return static_cast<std::uint32_t>(main) << 16 | static_cast<std::uint32_t>(sub) << 24;
}

/// MAV_MODE_FLAG bits used in HEARTBEAT.base_mode.
inline constexpr std::uint8_t kModeFlagCustomModeEnabled = 1;
inline constexpr std::uint8_t kModeFlagSafetyArmed = 128;

/// COMMAND_LONG as decoded by the codec (params as sent, float).
struct CommandLong {
  std::uint16_t command = 0;
  std::array<float, 7> param{};  ///< param1..param7
};

/// COMMAND_ACK to send back.
struct CommandAck {
  std::uint16_t command = 0;
  MavResult result = MavResult::accepted;
};

/// SET_POSITION_TARGET_LOCAL_NED as decoded (only velocity and yaw rate are used).
struct VelocityTarget {
  std::uint8_t coordinate_frame = 8;  ///< MAV_FRAME: 1 LOCAL_NED, 8 BODY_NED accepted
  std::uint16_t type_mask = 1479;     ///< bits set = ignore; velocity bits (8, 16, 32) must be clear
  float vx = 0, vy = 0, vz = 0;       ///< m/s in the frame (BODY_NED: forward, right, down)
  float yaw_rate = 0;                 ///< rad/s, + clockwise from above (ignored if bit 2048 set)
};

/// Why a setpoint was not used (it still does not count toward the stream when rejected).
enum class SetpointResult : std::uint8_t {
  accepted,          ///< counts toward the stream; drives the vehicle in OFFBOARD
  rejected_frame,    ///< coordinate frame not 1 or 8
  rejected_mask,     ///< velocity not enabled, or position/acceleration requested
  rejected_value,    ///< NaN or infinite
};
const char* to_string(SetpointResult r);

/// What the facade does when a failsafe triggers in the air.
enum class FailsafeAction : std::uint8_t { none, hold, land };

/// The facade's mode (what HEARTBEAT.custom_mode reports).
enum class FlightMode : std::uint8_t { auto_loiter, auto_takeoff, auto_land, offboard };
const char* to_string(FlightMode m);
std::uint32_t custom_mode_of(FlightMode m);

struct Px4FacadeParams {
  double offboard_max_gap_s = 0.5;    ///< setpoints must come at least this often (>= 2 Hz), s. Default 0.5.
  double offboard_warmup_s = 1.0;     ///< ... for this long before OFFBOARD is accepted, s. Default 1.
  double offboard_loss_s = 1.0;       ///< COM_OF_LOSS_T: no setpoint this long leaves OFFBOARD, s. Default 1.
  FailsafeAction offboard_loss_action = FailsafeAction::hold;  ///< Default hold (AUTO.LOITER).
  double gcs_loss_s = 10.0;           ///< COM_DL_LOSS_T: no GCS heartbeat this long is link loss, s. Default 10.
  FailsafeAction gcs_loss_action = FailsafeAction::hold;       ///< Default hold.
  bool require_gcs_for_arming = true; ///< refuse arming without a live GCS heartbeat (force bypasses). Default true.
  double default_takeoff_alt_m = 2.5; ///< MIS_TAKEOFF_ALT, used when NAV_TAKEOFF param7 is NaN, m. Default 2.5.
  int gripper_count = 1;              ///< DO_GRIPPER param1 accepts 1..count (0 is not valid). Default 1.
};

/// HEARTBEAT and EXTENDED_SYS_STATE fields plus link health, as the facade would publish them.
struct Px4Status {
  std::uint8_t type = 2;          ///< MAV_TYPE_QUADROTOR
  std::uint8_t autopilot = 12;    ///< MAV_AUTOPILOT_PX4
  std::uint8_t base_mode = kModeFlagCustomModeEnabled;  ///< | kModeFlagSafetyArmed when armed
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = 3; ///< MAV_STATE: 3 standby (disarmed), 4 active (armed)
  std::uint8_t landed_state = 1;  ///< MAV_LANDED_STATE: 1 on ground, 2 in air, 3 takeoff, 4 landing
  FlightMode mode = FlightMode::auto_loiter;
  bool armed = false;
  bool gcs_link_ok = false;       ///< a GCS heartbeat within gcs_loss_s
  bool offboard_stream_ok = false;///< setpoints streaming well enough to enter OFFBOARD
  TimeUs now_us = 0;
};

/// A message the autopilot would send as STATUSTEXT (severity per MAV_SEVERITY).
struct Px4Notice {
  TimeUs now_us = 0;
  std::uint8_t severity = 6;  ///< 4 warning, 6 info
  std::string text;           ///< <= 50 characters
};

/// Counters for tests and health.
struct Px4Counters {
  std::uint64_t heartbeats = 0, commands = 0, setpoints = 0, setpoints_rejected = 0;
  std::uint64_t offboard_losses = 0, gcs_losses = 0, late_inputs = 0;  ///< late: now_us went back
};

class Px4Facade {
 public:
  explicit Px4Facade(const Px4FacadeParams& p = {}, Multicopter vehicle = Multicopter{});

  /// A GCS HEARTBEAT arrived.
  void on_heartbeat(TimeUs now_us);
  /// A COMMAND_LONG arrived; returns the ack to send.
  CommandAck on_command(const CommandLong& cmd, TimeUs now_us);
  /// A SET_POSITION_TARGET_LOCAL_NED arrived.
  SetpointResult on_setpoint(const VelocityTarget& sp, TimeUs now_us);
  /// Advances the vehicle to now_us and runs the failsafes. Call at the telemetry rate (>= 50 Hz).
  void update(TimeUs now_us);

  Px4Status status() const;
  /// The vehicle's telemetry with now_us = the facade's time and mode = the PX4 mode name.
  Telemetry telemetry() const;
  std::vector<Px4Notice> take_notices();
  /// Interval requested by SET_MESSAGE_INTERVAL for msg_id, us (-1 disabled, 0 default); 0 if never set.
  std::int32_t message_interval_us(std::uint32_t msg_id) const;
  const Px4Counters& counters() const { return counters_; }
  Multicopter& vehicle() { return vehicle_; }
  const Multicopter& vehicle() const { return vehicle_; }

 private:
  void advance(TimeUs now_us);
  bool gcs_ok() const;
  bool stream_ok() const;
  MavResult handle_arm(const CommandLong& c);
  MavResult handle_takeoff(const CommandLong& c);
  MavResult handle_land();
  MavResult handle_set_mode(const CommandLong& c);
  MavResult handle_gripper(const CommandLong& c);
  MavResult enter_offboard();
  void apply_failsafe(FailsafeAction a);
  void follow_vehicle_phase();
  void notice(std::uint8_t severity, std::string text);

  Px4FacadeParams p_;
  Multicopter vehicle_;
  FlightMode mode_ = FlightMode::auto_loiter;
  bool started_ = false;
  TimeUs now_us_ = 0;
  TimeUs last_heartbeat_us_ = 0;
  bool heard_gcs_ = false;
  bool gcs_lost_ = false;
  TimeUs last_setpoint_us_ = 0;
  TimeUs stream_start_us_ = 0;
  bool have_setpoint_ = false;
  VelocitySetpoint setpoint_;
  std::vector<std::pair<std::uint32_t, std::int32_t>> intervals_;
  std::vector<Px4Notice> notices_;
  Px4Counters counters_;
};

}  // namespace g2u::sim
