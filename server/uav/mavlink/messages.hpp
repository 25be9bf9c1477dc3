// The MAVLink v2 messages the console sends and reads: plain structs with units in field names.
//
// Each struct carries its wire facts (kId, kCrcExtra, kMinLen = v1/base length, kMaxLen = length
// with the v2 extension fields) and two functions: encode() writes the full kMaxLen payload (the
// codec truncates trailing zeros), decode() reads a zero-filled kMaxLen payload. Field offsets
// follow the MAVLink XML definitions (sorted by type size, extensions last; docs/mavlink.md). Float
// fields stay `float` as on the wire so a round trip is exact. Sentinels ("unknown") are the ones the
// MAVLink spec defines. The enumerations (MAV_CMD, MAV_RESULT, MAV_FRAME, ...) are in enums.hpp,
// included here: one header set owns every MAVLink number.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "uav/mavlink/enums.hpp"

namespace g2u::mavlink {

// ---- Messages ----

/// HEARTBEAT (0): presence, vehicle type, autopilot, mode and arming state; sent by everyone at 1
/// Hz.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kCrcExtra = 50;
  static constexpr std::size_t kMinLen = 9, kMaxLen = 9;
  static constexpr const char* kName = "HEARTBEAT";

  std::uint32_t custom_mode = 0;     ///< autopilot-specific mode (PX4: main mode in bits 16..23)
  std::uint8_t type = 0;             ///< MAV_TYPE (6 = GCS, 2 = quadrotor)
  std::uint8_t autopilot = 0;        ///< MAV_AUTOPILOT (3 ArduPilot, 12 PX4, 8 invalid = not a vehicle)
  std::uint8_t base_mode = 0;        ///< MAV_MODE_FLAG bits (128 = armed, 1 = custom mode enabled)
  std::uint8_t system_status = 0;    ///< MAV_STATE (4 = active)
  std::uint8_t mavlink_version = 3;  ///< protocol version field, always 3

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static Heartbeat decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const Heartbeat&) const = default;
};

/// SYS_STATUS (1): sensor health, CPU load, main battery.
struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::uint8_t kCrcExtra = 124;
  static constexpr std::size_t kMinLen = 31, kMaxLen = 43;
  static constexpr const char* kName = "SYS_STATUS";

  std::uint32_t sensors_present = 0;  ///< MAV_SYS_STATUS_SENSOR bits
  std::uint32_t sensors_enabled = 0;
  std::uint32_t sensors_health = 0;           ///< bit set = healthy
  std::uint16_t load_permille = 0;            ///< main loop load, 0..1000 (0.1 %)
  std::uint16_t voltage_battery_mV = 0xFFFF;  ///< mV, UINT16_MAX = unknown
  std::int16_t current_battery_cA = -1;       ///< centi-amperes (10 mA), -1 = unknown
  std::uint16_t drop_rate_comm_cpct = 0;      ///< communication drop rate, 0.01 %
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0, errors_count2 = 0, errors_count3 = 0, errors_count4 = 0;
  std::int8_t battery_remaining_pct = -1;  ///< 0..100 %, -1 = unknown
  // v2 extensions:
  std::uint32_t sensors_present_extended = 0;
  std::uint32_t sensors_enabled_extended = 0;
  std::uint32_t sensors_health_extended = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static SysStatus decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const SysStatus&) const = default;
};

/// ATTITUDE (30): Euler angles of the vehicle body relative to local NED (aeronautical, FRD body).
struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::uint8_t kCrcExtra = 39;
  static constexpr std::size_t kMinLen = 28, kMaxLen = 28;
  static constexpr const char* kName = "ATTITUDE";

  std::uint32_t time_boot_ms = 0;  ///< autopilot time since boot, ms
  float roll_rad = 0;              ///< -pi..pi, + right wing down
  float pitch_rad = 0;             ///< -pi/2..pi/2, + nose up
  float yaw_rad = 0;               ///< -pi..pi, + clockwise from north seen from above
  float rollspeed_rad_s = 0;       ///< body rate about x (forward)
  float pitchspeed_rad_s = 0;      ///< body rate about y (right)
  float yawspeed_rad_s = 0;        ///< body rate about z (down), + clockwise seen from above

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static Attitude decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const Attitude&) const = default;
};

/// LOCAL_POSITION_NED (32): position and velocity in the local NED frame (origin: EKF origin/home).
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kCrcExtra = 185;
  static constexpr std::size_t kMinLen = 28, kMaxLen = 28;
  static constexpr const char* kName = "LOCAL_POSITION_NED";

  std::uint32_t time_boot_ms = 0;  ///< ms since autopilot boot
  float x_m = 0;                   ///< + north
  float y_m = 0;                   ///< + east
  float z_m = 0;                   ///< + down (altitude is -z)
  float vx_m_s = 0;                ///< + north
  float vy_m_s = 0;                ///< + east
  float vz_m_s = 0;                ///< + down

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static LocalPositionNed decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const LocalPositionNed&) const = default;
};

/// GLOBAL_POSITION_INT (33): fused global position (integer-scaled).
struct GlobalPositionInt {
  static constexpr std::uint32_t kId = 33;
  static constexpr std::uint8_t kCrcExtra = 104;
  static constexpr std::size_t kMinLen = 28, kMaxLen = 28;
  static constexpr const char* kName = "GLOBAL_POSITION_INT";

  std::uint32_t time_boot_ms = 0;    ///< ms since autopilot boot
  std::int32_t lat_degE7 = 0;        ///< latitude, degrees * 1e7, + north
  std::int32_t lon_degE7 = 0;        ///< longitude, degrees * 1e7, + east
  std::int32_t alt_mm = 0;           ///< altitude above MSL, mm, + up
  std::int32_t relative_alt_mm = 0;  ///< altitude above home, mm, + up
  std::int16_t vx_cm_s = 0;          ///< ground speed north, cm/s
  std::int16_t vy_cm_s = 0;          ///< ground speed east, cm/s
  std::int16_t vz_cm_s = 0;          ///< ground speed down, cm/s (+ down)
  std::uint16_t hdg_cdeg = 0xFFFF;   ///< heading 0..35999 cdeg, UINT16_MAX = unknown

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static GlobalPositionInt decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const GlobalPositionInt&) const = default;
};

/// MANUAL_CONTROL (69): joystick-style control (QGroundControl sends it at 25 Hz).
struct ManualControl {
  static constexpr std::uint32_t kId = 69;
  static constexpr std::uint8_t kCrcExtra = 243;
  static constexpr std::size_t kMinLen = 11, kMaxLen = 30;
  static constexpr const char* kName = "MANUAL_CONTROL";

  std::int16_t x = 0;         ///< pitch axis, -1000..1000, + forward; INT16_MAX = invalid
  std::int16_t y = 0;         ///< roll axis, -1000..1000, + right
  std::int16_t z = 0;         ///< thrust, 0..1000 (or -1000..1000 by convention), + up
  std::int16_t r = 0;         ///< yaw axis, -1000..1000, + clockwise
  std::uint16_t buttons = 0;  ///< button bits 0..15
  std::uint8_t target = 0;    ///< target system
  // v2 extensions:
  std::uint16_t buttons2 = 0;           ///< button bits 16..31
  std::uint8_t enabled_extensions = 0;  ///< bit 0: s valid, bit 1: t valid, bits 2..7: aux1..6
  std::int16_t s = 0, t = 0;            ///< pitch/roll-only axes, -1000..1000
  std::array<std::int16_t, 6> aux{};    ///< aux1..aux6, -1000..1000

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static ManualControl decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const ManualControl&) const = default;
};

/// VFR_HUD (74): head-up display values.
struct VfrHud {
  static constexpr std::uint32_t kId = 74;
  static constexpr std::uint8_t kCrcExtra = 20;
  static constexpr std::size_t kMinLen = 20, kMaxLen = 20;
  static constexpr const char* kName = "VFR_HUD";

  float airspeed_m_s = 0;
  float groundspeed_m_s = 0;
  float alt_m = 0;                 ///< altitude (MSL), m, + up
  float climb_m_s = 0;             ///< + up
  std::int16_t heading_deg = 0;    ///< 0..359, compass
  std::uint16_t throttle_pct = 0;  ///< 0..100 %

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static VfrHud decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const VfrHud&) const = default;
};

/// COMMAND_LONG (76): a command with up to seven float parameters; answered by COMMAND_ACK.
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kCrcExtra = 152;
  static constexpr std::size_t kMinLen = 33, kMaxLen = 33;
  static constexpr const char* kName = "COMMAND_LONG";

  std::array<float, 7> param{};  ///< param1..param7 (param[0] is param1); meaning per command
  std::uint16_t command = 0;     ///< MAV_CMD
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;  ///< 0 first transmission, incremented on each retry

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static CommandLong decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const CommandLong&) const = default;
};

/// COMMAND_ACK (77): the result of a COMMAND_LONG.
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kMinLen = 3, kMaxLen = 10;
  static constexpr const char* kName = "COMMAND_ACK";

  std::uint16_t command = 0;  ///< MAV_CMD being acknowledged
  std::uint8_t result = 0;    ///< MAV_RESULT (0 accepted .. 5 in progress)
  // v2 extensions:
  std::uint8_t progress_pct = 0;   ///< with result 5: 0..100 %, 255 = unknown
  std::int32_t result_param2 = 0;  ///< command-specific extra result
  std::uint8_t target_system = 0;  ///< the system that sent the command
  std::uint8_t target_component = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static CommandAck decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const CommandAck&) const = default;
};

/// Fields shared by SET_POSITION_TARGET_LOCAL_NED and POSITION_TARGET_LOCAL_NED. The frame decides
/// what x/y/z mean: LOCAL_NED (1) = north/east/down; BODY_NED (8) = forward/right/down rotated by
/// the vehicle's heading only. Fields whose type_mask bit is set are ignored by the receiver.
struct PositionTargetFields {
  std::uint32_t time_boot_ms = 0;                  ///< sender time, ms
  float x_m = 0, y_m = 0, z_m = 0;                 ///< position, m (z + down)
  float vx_m_s = 0, vy_m_s = 0, vz_m_s = 0;        ///< velocity, m/s (vz + down)
  float afx_m_s2 = 0, afy_m_s2 = 0, afz_m_s2 = 0;  ///< acceleration (or force), m/s^2
  float yaw_rad = 0;                               ///< + clockwise seen from above
  float yaw_rate_rad_s = 0;                        ///< + clockwise seen from above
  std::uint16_t type_mask = 0;  ///< POSITION_TARGET_TYPEMASK, set bit = ignore (1479: vel + yaw rate)
  std::uint8_t coordinate_frame = kFrameLocalNed;  ///< MAV_FRAME (1 LOCAL_NED, 8 BODY_NED)
  bool operator==(const PositionTargetFields&) const = default;
};

/// SET_POSITION_TARGET_LOCAL_NED (84): the setpoint the console streams (>= 20 Hz).
struct SetPositionTargetLocalNed : PositionTargetFields {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kMinLen = 53, kMaxLen = 53;
  static constexpr const char* kName = "SET_POSITION_TARGET_LOCAL_NED";

  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static SetPositionTargetLocalNed decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const SetPositionTargetLocalNed&) const = default;
};

/// POSITION_TARGET_LOCAL_NED (85): the setpoint the autopilot is following (its echo of ours).
struct PositionTargetLocalNed : PositionTargetFields {
  static constexpr std::uint32_t kId = 85;
  static constexpr std::uint8_t kCrcExtra = 140;
  static constexpr std::size_t kMinLen = 51, kMaxLen = 51;
  static constexpr const char* kName = "POSITION_TARGET_LOCAL_NED";

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static PositionTargetLocalNed decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const PositionTargetLocalNed&) const = default;
};

/// BATTERY_STATUS (147): one battery's state.
struct BatteryStatus {
  static constexpr std::uint32_t kId = 147;
  static constexpr std::uint8_t kCrcExtra = 154;
  static constexpr std::size_t kMinLen = 36, kMaxLen = 54;
  static constexpr const char* kName = "BATTERY_STATUS";
  static constexpr std::uint16_t kCellUnused = 0xFFFF;  ///< voltages_mV entry not present

  std::int32_t current_consumed_mAh = -1;       ///< -1 = unknown
  std::int32_t energy_consumed_hJ = -1;         ///< hecto-joules (100 J), -1 = unknown
  std::int16_t temperature_cdegC = 0x7FFF;      ///< 0.01 degC, INT16_MAX = unknown
  std::array<std::uint16_t, 10> voltages_mV{};  ///< cells 1..10, mV; UINT16_MAX = not present
  std::int16_t current_battery_cA = -1;         ///< 10 mA, -1 = unknown
  std::uint8_t id = 0;                          ///< battery instance
  std::uint8_t battery_function = 0;            ///< MAV_BATTERY_FUNCTION
  std::uint8_t type = 0;                        ///< MAV_BATTERY_TYPE
  std::int8_t battery_remaining_pct = -1;       ///< 0..100 %, -1 = unknown
  // v2 extensions:
  std::int32_t time_remaining_s = 0;               ///< 0 = unknown
  std::uint8_t charge_state = 0;                   ///< MAV_BATTERY_CHARGE_STATE
  std::array<std::uint16_t, 4> voltages_ext_mV{};  ///< cells 11..14, mV; 0 = not present
  std::uint8_t mode = 0;                           ///< MAV_BATTERY_MODE
  std::uint32_t fault_bitmask = 0;                 ///< MAV_BATTERY_FAULT bits

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static BatteryStatus decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const BatteryStatus&) const = default;
};

/// EXTENDED_SYS_STATE (245): VTOL and landed state.
struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr std::uint8_t kCrcExtra = 130;
  static constexpr std::size_t kMinLen = 2, kMaxLen = 2;
  static constexpr const char* kName = "EXTENDED_SYS_STATE";

  std::uint8_t vtol_state = 0;    ///< MAV_VTOL_STATE (0 undefined)
  std::uint8_t landed_state = 0;  ///< MAV_LANDED_STATE (0 undefined, 1 on ground, 2 in air,
                                  ///< 3 taking off, 4 landing)

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static ExtendedSysState decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const ExtendedSysState&) const = default;
};

/// STATUSTEXT (253): a human-readable message from the autopilot.
struct Statustext {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::uint8_t kCrcExtra = 83;
  static constexpr std::size_t kMinLen = 51, kMaxLen = 54;
  static constexpr const char* kName = "STATUSTEXT";

  std::uint8_t severity = kSeverityInfo;  ///< MAV_SEVERITY, 0 emergency .. 7 debug
  std::array<char, 50> text{};            ///< not NUL-terminated when all 50 characters are used
  // v2 extensions:
  std::uint16_t id = 0;        ///< non-zero: chunks of one long message share it
  std::uint8_t chunk_seq = 0;  ///< chunk index within id

  /// The text up to the first NUL (at most 50 characters).
  std::string text_string() const;
  /// Sets text from s, truncated to 50 characters, zero-filled.
  void set_text(std::string_view s);

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static Statustext decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const Statustext&) const = default;
};

/// GPS_RAW_INT (24): the raw GNSS fix (not the fused position).
struct GpsRawInt {
  static constexpr std::uint32_t kId = 24;
  static constexpr std::uint8_t kCrcExtra = 24;
  static constexpr std::size_t kMinLen = 30, kMaxLen = 52;
  static constexpr const char* kName = "GPS_RAW_INT";
  static constexpr std::uint8_t kSatellitesUnknown = 255;  ///< satellites_visible: UINT8_MAX = unknown

  std::uint64_t time_usec = 0;
  std::int32_t lat_degE7 = 0, lon_degE7 = 0;
  std::int32_t alt_mm = 0;                   ///< MSL
  std::uint16_t eph = 0xFFFF, epv = 0xFFFF;  ///< dilution x100, UINT16_MAX = unknown
  std::uint16_t vel_cm_s = 0xFFFF;           ///< ground speed, UINT16_MAX = unknown
  std::uint16_t cog_cdeg = 0xFFFF;           ///< course over ground, UINT16_MAX = unknown
  std::uint8_t fix_type = 0;                 ///< GPS_FIX_TYPE: 0 no GPS, 1 no fix, 2 2D, 3 3D, 4+ better
  std::uint8_t satellites_visible = kSatellitesUnknown;
  // v2 extensions:
  std::int32_t alt_ellipsoid_mm = 0;
  std::uint32_t h_acc_mm = 0, v_acc_mm = 0, vel_acc_mm_s = 0, hdg_acc_degE5 = 0;
  std::uint16_t yaw_cdeg = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static GpsRawInt decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const GpsRawInt&) const = default;
};

/// EKF_STATUS_REPORT (193, ArduPilot dialect): which solutions the EKF has (ekf_flags bits).
struct EkfStatusReport {
  static constexpr std::uint32_t kId = 193;
  static constexpr std::uint8_t kCrcExtra = 71;
  static constexpr std::size_t kMinLen = 22, kMaxLen = 26;
  static constexpr const char* kName = "EKF_STATUS_REPORT";

  float velocity_variance = 0, pos_horiz_variance = 0, pos_vert_variance = 0;
  float compass_variance = 0, terrain_alt_variance = 0;
  std::uint16_t flags = 0;  ///< ekf_flags bits
  // v2 extensions:
  float airspeed_variance = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static EkfStatusReport decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const EkfStatusReport&) const = default;
};

/// HOME_POSITION (242): where the vehicle will return to; its presence means home is set.
struct HomePosition {
  static constexpr std::uint32_t kId = 242;
  static constexpr std::uint8_t kCrcExtra = 104;
  static constexpr std::size_t kMinLen = 52, kMaxLen = 60;
  static constexpr const char* kName = "HOME_POSITION";

  std::int32_t latitude_degE7 = 0, longitude_degE7 = 0;
  std::int32_t altitude_mm = 0;     ///< MSL
  float x_m = 0, y_m = 0, z_m = 0;  ///< local NED position of home
  std::array<float, 4> q{1, 0, 0, 0};
  float approach_x_m = 0, approach_y_m = 0, approach_z_m = 0;
  // v2 extensions:
  std::uint64_t time_usec = 0;

  void encode(std::span<std::uint8_t, kMaxLen> out) const;
  static HomePosition decode(std::span<const std::uint8_t, kMaxLen> in);
  bool operator==(const HomePosition&) const = default;
};

}  // namespace g2u::mavlink
