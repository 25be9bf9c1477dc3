// The MAVLink enumerations the console and drone-sim use, with their values from the common and
// minimal dialects (docs/mavlink.md): the one place these numbers are spelled. Included by
// messages.hpp; header only, so the simulator can use it without linking the codec.
#pragma once

#include <cstdint>

namespace g2u::mavlink {

/// MAV_TYPE values we use.
inline constexpr std::uint8_t kMavTypeGeneric = 0, kMavTypeQuadrotor = 2, kMavTypeGcs = 6;
/// MAV_AUTOPILOT values.
inline constexpr std::uint8_t kAutopilotGeneric = 0, kAutopilotArdupilot = 3, kAutopilotInvalid = 8,
                              kAutopilotPx4 = 12;
/// MAV_COMPONENT: the (first) autopilot, MAV_COMP_ID_AUTOPILOT1.
inline constexpr std::uint8_t kCompIdAutopilot1 = 1;
/// MAV_COMPONENT: a ground station, MAV_COMP_ID_MISSIONPLANNER.
inline constexpr std::uint8_t kCompIdMissionPlanner = 190;
/// MAV_STATE values.
inline constexpr std::uint8_t kStateUninit = 0, kStateBoot = 1, kStateStandby = 3, kStateActive = 4;
/// MAV_MODE_FLAG bits of HEARTBEAT.base_mode.
inline constexpr std::uint8_t kModeFlagCustomModeEnabled = 1, kModeFlagGuidedEnabled = 8,
                              kModeFlagStabilizeEnabled = 16, kModeFlagManualInputEnabled = 64,
                              kModeFlagSafetyArmed = 128;
/// MAV_FRAME values for SET_POSITION_TARGET_LOCAL_NED.
inline constexpr std::uint8_t kFrameLocalNed = 1, kFrameLocalOffsetNed = 7, kFrameBodyNed = 8,
                              kFrameBodyOffsetNed = 9;
/// MAV_FRAME: global, altitude relative to home, integer lat/lon, MAV_FRAME_GLOBAL_RELATIVE_ALT_INT.
inline constexpr std::uint8_t kFrameGlobalRelativeAltInt = 6;
/// MAV_CMD values (COMMAND_LONG.command).
inline constexpr std::uint16_t kCmdNavLand = 21, kCmdNavTakeoff = 22, kCmdDoSetMode = 176,
                               kCmdDoGripper = 211, kCmdComponentArmDisarm = 400,
                               kCmdSetMessageInterval = 511, kCmdRequestMessage = 512;
/// MAV_CMD_COMPONENT_ARM_DISARM param2 that forces arming or disarming (checks bypassed, in the air).
inline constexpr float kArmDisarmForce = 21196.0f;

/// MAV_RESULT values (COMMAND_ACK.result, the wire byte).
inline constexpr std::uint8_t kResultAccepted = 0, kResultTemporarilyRejected = 1, kResultDenied = 2,
                              kResultUnsupported = 3, kResultFailed = 4, kResultInProgress = 5;
/// MAV_RESULT as a type, for code that decides a result (the simulated autopilots); the values are
/// the wire constants above, so static_cast<std::uint8_t> gives COMMAND_ACK.result.
enum class MavResult : std::uint8_t {
  accepted = kResultAccepted,
  temporarily_rejected = kResultTemporarilyRejected,
  denied = kResultDenied,
  unsupported = kResultUnsupported,
  failed = kResultFailed,
  in_progress = kResultInProgress,
};
/// "accepted", "temporarily_rejected", "denied", "unsupported", "failed", "in_progress"; "unknown".
constexpr const char* to_string(MavResult r) {
  switch (r) {
    case MavResult::accepted:
      return "accepted";
    case MavResult::temporarily_rejected:
      return "temporarily_rejected";
    case MavResult::denied:
      return "denied";
    case MavResult::unsupported:
      return "unsupported";
    case MavResult::failed:
      return "failed";
    case MavResult::in_progress:
      return "in_progress";
  }
  return "unknown";
}

/// MAV_LANDED_STATE values (EXTENDED_SYS_STATE.landed_state).
inline constexpr std::uint8_t kLandedUndefined = 0, kLandedOnGround = 1, kLandedInAir = 2, kLandedTakeoff = 3,
                              kLandedLanding = 4;

/// MAV_SEVERITY values (STATUSTEXT.severity): 0 emergency .. 7 debug.
inline constexpr std::uint8_t kSeverityEmergency = 0, kSeverityAlert = 1, kSeverityCritical = 2,
                              kSeverityError = 3, kSeverityWarning = 4, kSeverityNotice = 5,
                              kSeverityInfo = 6, kSeverityDebug = 7;

/// MAV_SYS_STATUS_SENSOR bit: 3D gyroscope, MAV_SYS_STATUS_SENSOR_3D_GYRO.
inline constexpr std::uint32_t kSensor3dGyro = 1u;
/// MAV_SYS_STATUS_SENSOR bit: 3D accelerometer, MAV_SYS_STATUS_SENSOR_3D_ACCEL.
inline constexpr std::uint32_t kSensor3dAccel = 2u;
/// MAV_SYS_STATUS_SENSOR bit: 3D magnetometer, MAV_SYS_STATUS_SENSOR_3D_MAG.
inline constexpr std::uint32_t kSensor3dMag = 4u;
/// MAV_SYS_STATUS_SENSOR bit: barometer, MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE.
inline constexpr std::uint32_t kSensorAbsolutePressure = 8u;
/// MAV_SYS_STATUS_SENSOR bit: GPS, MAV_SYS_STATUS_SENSOR_GPS.
inline constexpr std::uint32_t kSensorGps = 32u;
/// MAV_SYS_STATUS_SENSOR bit: the autopilot's pre-arm checks (health bit set = they pass),
/// MAV_SYS_STATUS_PREARM_CHECK.
inline constexpr std::uint32_t kSensorPrearmCheck = 0x10000000u;

/// MAV_BATTERY_FUNCTION: the battery supplies everything, MAV_BATTERY_FUNCTION_ALL.
inline constexpr std::uint8_t kBatteryFunctionAll = 1;
/// MAV_BATTERY_TYPE: lithium polymer, MAV_BATTERY_TYPE_LIPO.
inline constexpr std::uint8_t kBatteryTypeLipo = 1;

/// GPS_FIX_TYPE values (GPS_RAW_INT.fix_type).
inline constexpr std::uint8_t kGpsNoGps = 0, kGpsNoFix = 1, kGpsFix2d = 2, kGpsFix3d = 3;
/// ESTIMATOR_STATUS_FLAGS bits (ArduPilot EKF_STATUS_REPORT.flags).
namespace ekf_flags {
inline constexpr std::uint16_t kAttitude = 1, kVelocityHoriz = 2, kVelocityVert = 4, kPosHorizRel = 8,
                               kPosHorizAbs = 16, kPosVertAbs = 32, kPosVertAgl = 64, kConstPosMode = 128,
                               kPredPosHorizRel = 256, kPredPosHorizAbs = 512, kUninitialized = 1024,
                               kGpsGlitching = 32768;
}  // namespace ekf_flags

/// POSITION_TARGET_TYPEMASK bits: a set bit means "ignore this field".
namespace type_mask {
inline constexpr std::uint16_t kX = 1, kY = 2, kZ = 4, kVx = 8, kVy = 16, kVz = 32, kAx = 64, kAy = 128,
                               kAz = 256, kForce = 512, kYaw = 1024, kYawRate = 2048;
/// All three position bits (position ignored when all are set).
inline constexpr std::uint16_t kPosition = kX | kY | kZ;
/// All three velocity bits.
inline constexpr std::uint16_t kVelocity = kVx | kVy | kVz;
/// All three acceleration bits.
inline constexpr std::uint16_t kAcceleration = kAx | kAy | kAz;
/// Velocity and yaw rate used, everything else ignored: 1479 (0x05C7), as MAVSDK set_velocity_body.
inline constexpr std::uint16_t kVelocityYawRate = kPosition | kAcceleration | kYaw;
static_assert(kVelocityYawRate == 1479);
}  // namespace type_mask

}  // namespace g2u::mavlink
