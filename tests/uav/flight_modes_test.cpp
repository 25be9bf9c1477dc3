// Flight mode names and the control-mode test for PX4 and ArduCopter.
#include "uav/mavlink/flight_modes.hpp"

#include <gtest/gtest.h>

#include "uav/mavlink/messages.hpp"

namespace g2u::mavlink {
namespace {

TEST(FlightModes, Names) {
  struct Row {
    std::uint8_t autopilot;
    std::uint32_t custom;
    const char* name;
  };
  const Row rows[] = {{kAutopilotPx4, 0x00060000, "OFFBOARD"},
                      {kAutopilotPx4, 0x00030000, "POSCTL"},
                      {kAutopilotPx4, 0x06040000, "AUTO.LAND"},
                      {kAutopilotPx4, 0x02040000, "AUTO.TAKEOFF"},
                      {kAutopilotPx4, 0x00630000, "CUSTOM(6488064)"},
                      {kAutopilotArdupilot, 4, "GUIDED"},
                      {kAutopilotArdupilot, 5, "LOITER"},
                      {kAutopilotArdupilot, 9, "LAND"},
                      {kAutopilotArdupilot, 8, "CUSTOM(8)"},
                      {kAutopilotArdupilot, 99, "CUSTOM(99)"},
                      {kAutopilotGeneric, 4, "CUSTOM(4)"}};
  for (const Row& r : rows) {
    EXPECT_EQ(flight_mode_name(r.autopilot, kModeFlagCustomModeEnabled, r.custom), r.name);
  }
  EXPECT_EQ(flight_mode_name(kAutopilotPx4, 0, 0x00060000), "");
}

TEST(FlightModes, ControlMode) {
  EXPECT_EQ(control_mode_for(kAutopilotPx4), 6u);
  EXPECT_EQ(control_mode_for(kAutopilotArdupilot), 4u);
  EXPECT_EQ(control_mode_for(kAutopilotGeneric), 0u);
  EXPECT_TRUE(in_control_mode(kAutopilotPx4, 0x00060000));
  EXPECT_FALSE(in_control_mode(kAutopilotPx4, 6));
  EXPECT_TRUE(in_control_mode(kAutopilotArdupilot, 4));
  EXPECT_FALSE(in_control_mode(kAutopilotArdupilot, 0x00040000));
  EXPECT_FALSE(in_control_mode(kAutopilotGeneric, 4));
}

}  // namespace
}  // namespace g2u::mavlink
