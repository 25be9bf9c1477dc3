// Flight mode names and control-mode tests for PX4 and ArduCopter custom modes.
#include "uav/mavlink/flight_modes.hpp"

#include <array>

#include "uav/mavlink/messages.hpp"

namespace g2u::mavlink {

namespace {

std::string px4_name(std::uint32_t custom_mode) {
  const std::size_t main_mode = px4_main_mode(custom_mode);
  const std::size_t sub_mode = px4_sub_mode(custom_mode);
  static constexpr std::array<const char*, 9> kMain = {"",     "MANUAL",   "ALTCTL",     "POSCTL",   "AUTO",
                                                       "ACRO", "OFFBOARD", "STABILIZED", "RATTITUDE"};
  static constexpr std::array<const char*, 11> kAuto = {
      "",     "READY", "TAKEOFF",       "LOITER",   "MISSION",     "RTL",
      "LAND", "RTGS",  "FOLLOW_TARGET", "PRECLAND", "VTOL_TAKEOFF"};
  if (main_mode == kPx4MainAuto && sub_mode > 0 && sub_mode < kAuto.size()) {
    return std::string("AUTO.") + kAuto[sub_mode];
  }
  if (main_mode > 0 && main_mode < kMain.size()) return kMain[main_mode];
  return "CUSTOM(" + std::to_string(custom_mode) + ")";
}

std::string copter_name(std::uint32_t custom_mode) {
  static constexpr std::array<const char*, 28> kNames = {
      "STABILIZE", "ACRO",     "ALT_HOLD", "AUTO",   "GUIDED",   "LOITER",     "RTL",
      "CIRCLE",    "",         "LAND",     "",       "DRIFT",    "",           "SPORT",
      "FLIP",      "AUTOTUNE", "POSHOLD",  "BRAKE",  "THROW",    "AVOID_ADSB", "GUIDED_NOGPS",
      "SMART_RTL", "FLOWHOLD", "FOLLOW",   "ZIGZAG", "SYSTEMID", "AUTOROTATE", "AUTO_RTL"};
  if (custom_mode < kNames.size() && kNames[custom_mode][0] != '\0') return kNames[custom_mode];
  return "CUSTOM(" + std::to_string(custom_mode) + ")";
}

}  // namespace

std::string flight_mode_name(std::uint8_t autopilot, std::uint8_t base_mode, std::uint32_t custom_mode) {
  if ((base_mode & kModeFlagCustomModeEnabled) == 0) return "";
  if (autopilot == kAutopilotPx4) return px4_name(custom_mode);
  if (autopilot == kAutopilotArdupilot) return copter_name(custom_mode);
  return "CUSTOM(" + std::to_string(custom_mode) + ")";
}

std::uint32_t control_mode_for(std::uint8_t autopilot) {
  if (autopilot == kAutopilotPx4) return kPx4MainOffboard;
  if (autopilot == kAutopilotArdupilot) return kCopterGuided;
  return 0;
}

bool in_control_mode(std::uint8_t autopilot, std::uint32_t custom_mode) {
  if (autopilot == kAutopilotPx4) return px4_main_mode(custom_mode) == kPx4MainOffboard;
  if (autopilot == kAutopilotArdupilot) return custom_mode == kCopterGuided;
  return false;
}

}  // namespace g2u::mavlink
