// What `g2u drone-sim` needs from a simulated autopilot, whatever its personality (PX4 or
// ArduCopter): decoded ground-station inputs in, COMMAND_ACK results, HEARTBEAT/status fields,
// readiness facts (pre-arm, EKF, home, GPS), telemetry and STATUSTEXT notices out. Pure state
// machines: no sockets and no MAVLink encoding. Every MAVLink number, the typed mavlink::MavResult
// and the decoded message structs (mavlink::CommandLong, mavlink::PositionTargetFields) come from
// uav/mavlink/messages.hpp, header only; the autopilots' own mode numbers from flight_modes.hpp.
//
// Time: every input carries now_us (monotonic microseconds, non-decreasing); a facade first
// advances its vehicle to now_us, then handles the input. The first call sets the epoch.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "uav/mavlink/flight_modes.hpp"
#include "uav/mavlink/messages.hpp"
#include "uav/sim/multicopter.hpp"

namespace g2u::sim {

/// Why a setpoint was not used (a rejected one never counts toward a stream).
enum class SetpointResult : std::uint8_t {
  accepted,        ///< counts toward the stream / drives the vehicle
  rejected_frame,  ///< coordinate frame not supported
  rejected_mask,   ///< velocity not enabled, or position/acceleration requested
  rejected_value,  ///< NaN or infinite
  ignored_mode,    ///< not in the mode that takes setpoints (ArduCopter: outside GUIDED)
};
const char* to_string(SetpointResult r);

/// HEARTBEAT, EXTENDED_SYS_STATE and readiness fields, as the autopilot would publish them.
struct AutopilotStatus {
  std::uint8_t type = mavlink::kMavTypeQuadrotor;
  std::uint8_t autopilot = mavlink::kAutopilotPx4;               ///< MAV_AUTOPILOT: PX4 or ArduPilot
  std::uint8_t base_mode = mavlink::kModeFlagCustomModeEnabled;  ///< | kModeFlagSafetyArmed when armed
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = mavlink::kStateStandby;   ///< MAV_STATE: standby (disarmed), active
  std::uint8_t landed_state = mavlink::kLandedOnGround;  ///< MAV_LANDED_STATE
  std::string mode_name;  ///< "AUTO.LOITER", "OFFBOARD" (PX4); "STABILIZE", "GUIDED" (ArduCopter)
  bool armed = false;
  bool gcs_link_ok = false;  ///< a GCS heartbeat within the autopilot's loss timeout
  // Readiness (SYS_STATUS pre-arm bit, EKF_STATUS_REPORT, HOME_POSITION, GPS_RAW_INT):
  bool prearm_ok = false;       ///< arming without force would pass the pre-arm checks now
  std::uint16_t ekf_flags = 0;  ///< mavlink::ekf_flags bits
  bool home_set = false;
  Vec3 home_ned_m;                                 ///< home in the local frame (valid when home_set)
  std::uint8_t gps_fix_type = mavlink::kGpsNoFix;  ///< GPS_FIX_TYPE
  std::uint8_t gps_satellites = 0;
  TimeUs now_us = 0;
};

/// A message the autopilot would send as STATUSTEXT (severity per MAV_SEVERITY).
struct AutopilotNotice {
  TimeUs now_us = 0;
  std::uint8_t severity = mavlink::kSeverityInfo;
  std::string text;  ///< ArduPilot: <= 50 characters; PX4: <= 127 (drone-sim sends it in chunks)
};

/// EKF flags of a full 3D solution (attitude, velocities, absolute and relative positions).
inline constexpr std::uint16_t kEkfFlagsReady =
    mavlink::ekf_flags::kAttitude | mavlink::ekf_flags::kVelocityHoriz | mavlink::ekf_flags::kVelocityVert |
    mavlink::ekf_flags::kPosHorizRel | mavlink::ekf_flags::kPosHorizAbs | mavlink::ekf_flags::kPosVertAbs |
    mavlink::ekf_flags::kPredPosHorizRel | mavlink::ekf_flags::kPredPosHorizAbs;
/// EKF flags while aligning without a position (attitude and velocities, constant-position mode).
inline constexpr std::uint16_t kEkfFlagsNoPosition =
    mavlink::ekf_flags::kAttitude | mavlink::ekf_flags::kVelocityHoriz | mavlink::ekf_flags::kVelocityVert |
    mavlink::ekf_flags::kConstPosMode;

/// The interface drone-sim's MAVLink endpoint (uav::DroneSim) drives.
class AutopilotFacade {
 public:
  virtual ~AutopilotFacade() = default;

  /// A GCS HEARTBEAT arrived.
  virtual void on_heartbeat(TimeUs now_us) = 0;
  /// A COMMAND_LONG arrived (NAV_TAKEOFF param7 already in metres above home); returns the
  /// COMMAND_ACK result (the caller sends the ack, for cmd.command).
  virtual mavlink::MavResult on_command(const mavlink::CommandLong& cmd, TimeUs now_us) = 0;
  /// A SET_POSITION_TARGET_LOCAL_NED arrived (its frame, type_mask, velocity and yaw rate are used).
  virtual SetpointResult on_setpoint(const mavlink::PositionTargetFields& sp, TimeUs now_us) = 0;
  /// Advances the vehicle to now_us and runs the autopilot's timers. Call at >= 50 Hz.
  virtual void update(TimeUs now_us) = 0;
  /// A pilot's RC mode switch: the vehicle leaves the ground station's mode for the pilot's
  /// position-holding mode (PX4 POSCTL, ArduCopter LOITER; no sticks: it holds), with a notice.
  virtual void pilot_takeover(TimeUs now_us) = 0;

  virtual AutopilotStatus status() const = 0;
  /// The vehicle's telemetry with now_us = the facade's time and mode = the mode name.
  virtual Telemetry telemetry() const = 0;
  virtual std::vector<AutopilotNotice> take_notices() = 0;
  /// Interval requested by SET_MESSAGE_INTERVAL for msg_id, us (-1 disabled, 0 default); 0 if never set.
  virtual std::int32_t message_interval_us(std::uint32_t msg_id) const = 0;
  virtual Multicopter& vehicle() = 0;
  virtual const Multicopter& vehicle() const = 0;

 protected:
  AutopilotFacade() = default;
  AutopilotFacade(const AutopilotFacade&) = default;
  AutopilotFacade(AutopilotFacade&&) = default;
  AutopilotFacade& operator=(const AutopilotFacade&) = default;
  AutopilotFacade& operator=(AutopilotFacade&&) = default;
};

/// SET_MESSAGE_INTERVAL bookkeeping shared by the facades.
class MessageIntervals {
 public:
  /// Records param1 (msg id) / param2 (interval us, -1 off, 0 default); false if not valid.
  bool set(float msg_id, float interval_us);
  std::int32_t get(std::uint32_t msg_id) const;

 private:
  std::vector<std::pair<std::uint32_t, std::int32_t>> entries_;
};

/// Advances a vehicle from *now_us to now_us in chunks the model never clamps; false (and no
/// change) when now_us is earlier (late input).
bool advance_vehicle(Multicopter& v, TimeUs& now_us_state, TimeUs now_us);

/// Seconds to microseconds, rounded.
TimeUs seconds_to_us(double s);

}  // namespace g2u::sim
