// Autopilot flight modes as carried in HEARTBEAT.custom_mode: the numbers, names and the control
// mode we need. These numbers are the autopilots' own (PX4's px4_custom_mode.h, ArduCopter's
// Mode::Number), not MAVLink's: this header is the one place they live, for the console and for
// drone-sim's simulated autopilots alike (the constants are header only).
#pragma once

#include <cstdint>
#include <string>

namespace g2u::mavlink {

/// PX4 main modes (custom_mode bits 16..23), PX4_CUSTOM_MAIN_MODE.
inline constexpr std::uint8_t kPx4MainManual = 1, kPx4MainAltctl = 2, kPx4MainPosctl = 3, kPx4MainAuto = 4,
                              kPx4MainAcro = 5, kPx4MainOffboard = 6, kPx4MainStabilized = 7,
                              kPx4MainRattitude = 8;
/// PX4 AUTO sub modes (custom_mode bits 24..31), PX4_CUSTOM_SUB_MODE_AUTO.
inline constexpr std::uint8_t kPx4AutoReady = 1, kPx4AutoTakeoff = 2, kPx4AutoLoiter = 3, kPx4AutoMission = 4,
                              kPx4AutoRtl = 5, kPx4AutoLand = 6;
/// PX4 custom_mode from main and sub mode: main << 16 | sub << 24.
constexpr std::uint32_t px4_custom_mode(std::uint8_t main, std::uint8_t sub = 0) {
  return static_cast<std::uint32_t>(main) << 16 | static_cast<std::uint32_t>(sub) << 24;
}
/// The PX4 main mode of a custom_mode (bits 16..23).
constexpr std::uint8_t px4_main_mode(std::uint32_t custom_mode) {
  return static_cast<std::uint8_t>((custom_mode >> 16) & 0xFFu);
}
/// The PX4 sub mode of a custom_mode (bits 24..31).
constexpr std::uint8_t px4_sub_mode(std::uint32_t custom_mode) {
  return static_cast<std::uint8_t>((custom_mode >> 24) & 0xFFu);
}

/// ArduCopter custom_mode values (Mode::Number).
inline constexpr std::uint32_t kCopterStabilize = 0, kCopterAltHold = 2, kCopterAuto = 3, kCopterGuided = 4,
                               kCopterLoiter = 5, kCopterRtl = 6, kCopterLand = 9, kCopterBrake = 17;

/// Human-readable mode: "OFFBOARD", "POSCTL", "AUTO.LAND" (PX4), "GUIDED", "LOITER" (ArduCopter),
/// "CUSTOM(<n>)" when unknown, "" when the custom-mode flag of base_mode is clear.
std::string flight_mode_name(std::uint8_t autopilot, std::uint8_t base_mode, std::uint32_t custom_mode);

/// The custom main mode that lets the console fly by velocity setpoints: PX4 OFFBOARD (6) or
/// ArduCopter GUIDED (4); 0 when the autopilot is neither (no mode support).
std::uint32_t control_mode_for(std::uint8_t autopilot);

/// Whether a HEARTBEAT's custom_mode shows the control mode of control_mode_for(autopilot).
bool in_control_mode(std::uint8_t autopilot, std::uint32_t custom_mode);

}  // namespace g2u::mavlink
