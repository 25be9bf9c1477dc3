// Autopilot flight modes as carried in HEARTBEAT.custom_mode: names and the control mode we need.
#pragma once

#include <cstdint>
#include <string>

namespace g2u::mavlink {

/// PX4 custom_mode: main mode in bits 16..23, sub mode in bits 24..31.
inline constexpr std::uint8_t kPx4MainModeOffboard = 6;
/// ArduCopter custom_mode values.
inline constexpr std::uint32_t kCopterGuided = 4, kCopterLoiter = 5, kCopterRtl = 6, kCopterLand = 9;

/// Human-readable mode: "OFFBOARD", "POSCTL", "AUTO.LAND" (PX4), "GUIDED", "LOITER" (ArduCopter),
/// "CUSTOM(<n>)" when unknown, "" when the custom-mode flag of base_mode is clear.
std::string flight_mode_name(std::uint8_t autopilot, std::uint8_t base_mode, std::uint32_t custom_mode);

/// The custom main mode that lets the console fly by velocity setpoints: PX4 OFFBOARD (6) or
/// ArduCopter GUIDED (4); 0 when the autopilot is neither (no mode support).
std::uint32_t control_mode_for(std::uint8_t autopilot);

/// Whether a HEARTBEAT's custom_mode shows the control mode of control_mode_for(autopilot).
bool in_control_mode(std::uint8_t autopilot, std::uint32_t custom_mode);

}  // namespace g2u::mavlink
