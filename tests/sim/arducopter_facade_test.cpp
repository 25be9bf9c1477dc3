// Tests of the ArduCopter-like facade with explicit time: EKF readiness and pre-arm texts, modes
// (refused without a position, then accepted), arming and DISARM_DELAY, GUIDED takeoff with a
// relative param7, velocity targets replacing a takeoff (the zero-velocity trap), GUID_TIMEOUT,
// LAND and RTL, the gripper, message requests and the absent GCS failsafe.
#include "uav/sim/arducopter_facade.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "sim/sim_helpers.hpp"

namespace g2u::sim {
namespace {

using namespace g2u::mavlink;

constexpr TimeUs kS = 1'000'000;
constexpr std::uint16_t kMaskVel = type_mask::kVelocityYawRate;  // vx, vy, vz and yaw rate used

using testing::cmd;
using testing::target;

CommandLong arm_cmd(bool arm, bool force = false) {
  return cmd(kCmdComponentArmDisarm, {arm ? 1.0f : 0.0f, force ? kArmDisarmForce : 0.0f});
}
CommandLong mode_cmd(CopterMode m) {
  return cmd(kCmdDoSetMode, {kModeFlagCustomModeEnabled, static_cast<float>(m)});
}
CommandLong takeoff_cmd(float alt) { return cmd(kCmdNavTakeoff, {0, 0, 0, 0, 0, 0, alt}); }

/// A scripted ground station: heartbeats at 1 Hz and (optionally) a 20 Hz setpoint stream, with
/// the facade updated every 20 ms. Notices are collected.
struct Gcs {
  ArduCopterFacade& f;
  TimeUs t_us = 0;
  bool heartbeats = true;
  bool streaming = false;
  PositionTargetFields sp = target(kFrameBodyNed, kMaskVel, 0, 0, 0, 0);
  TimeUs next_hb_us = 0, next_sp_us = 0;
  std::vector<AutopilotNotice> notices{};

  void tick() {
    t_us += 20'000;
    if (heartbeats && t_us >= next_hb_us) {
      f.on_heartbeat(t_us);
      next_hb_us = t_us + kS;
    }
    if (streaming && t_us >= next_sp_us) {
      f.on_setpoint(sp, t_us);
      next_sp_us = t_us + 50'000;
    }
    f.update(t_us);
    for (auto& n : f.take_notices()) notices.push_back(n);
  }
  void run(double seconds) {
    const TimeUs end = t_us + static_cast<TimeUs>(std::llround(seconds * kS));
    while (t_us < end) tick();
  }
  /// Runs until pred() or max_s; returns whether pred() held.
  bool run_until(const std::function<bool()>& pred, double max_s) {
    const TimeUs end = t_us + static_cast<TimeUs>(std::llround(max_s * kS));
    while (t_us < end && !pred()) tick();
    return pred();
  }
  MavResult send(const CommandLong& c) {
    const MavResult r = f.on_command(c, t_us);
    for (auto& n : f.take_notices()) notices.push_back(n);
    return r;
  }
  bool said(const std::string& text, int severity = -1) const {
    return std::any_of(notices.begin(), notices.end(), [&](const AutopilotNotice& n) {
      return n.text == text && (severity < 0 || n.severity == severity);
    });
  }
};

double alt(const ArduCopterFacade& f) { return f.telemetry().altitude_m(); }
double speed(const ArduCopterFacade& f) { return f.telemetry().ground_speed_m_s(); }

/// EKF ready, GUIDED, armed, hovering at 3 m with no setpoints.
void to_guided_hover(Gcs& g) {
  g.run(8.1);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(3.0f)), MavResult::accepted);
  ASSERT_TRUE(g.run_until([&] { return g.f.status().landed_state == kLandedInAir; }, 10.0));
  g.run(1.0);
}

TEST(ArduCopterFacade, HeartbeatFieldsAtBoot) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(0.5);
  const AutopilotStatus st = f.status();
  EXPECT_EQ(st.autopilot, kAutopilotArdupilot);
  EXPECT_EQ(st.type, kMavTypeQuadrotor);
  EXPECT_EQ(st.custom_mode, 0u);  // STABILIZE
  EXPECT_EQ(st.mode_name, "STABILIZE");
  EXPECT_EQ(st.base_mode & kModeFlagCustomModeEnabled, kModeFlagCustomModeEnabled);
  EXPECT_EQ(st.base_mode & kModeFlagSafetyArmed, 0);
  EXPECT_EQ(st.system_status, kStateStandby);
  EXPECT_EQ(st.landed_state, kLandedOnGround);
  EXPECT_TRUE(st.gcs_link_ok);
}

TEST(ArduCopterFacade, PreArmFailsWithTextUntilTheEkfHasAPosition) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(2.0);
  AutopilotStatus st = f.status();
  EXPECT_FALSE(st.prearm_ok);
  EXPECT_EQ(st.ekf_flags, kEkfFlagsNoPosition);
  EXPECT_EQ(st.ekf_flags & mavlink::ekf_flags::kPosHorizAbs, 0);
  EXPECT_FALSE(st.home_set);
  EXPECT_EQ(st.gps_fix_type, mavlink::kGpsNoFix);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::failed);
  EXPECT_TRUE(g.said("PreArm: Need Position Estimate", mavlink::kSeverityCritical));
  EXPECT_FALSE(f.status().armed);
  g.run(5.9);  // 7.9 s after boot: still not ready
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::failed);
  g.run(0.2);
  st = f.status();
  EXPECT_TRUE(st.prearm_ok);
  EXPECT_EQ(st.ekf_flags, 0x33F);
  EXPECT_TRUE(st.home_set);
  EXPECT_EQ(st.gps_fix_type, mavlink::kGpsFix3d);
  EXPECT_EQ(st.gps_satellites, 10);
  EXPECT_TRUE(g.said("EKF3 IMU0 is using GPS"));
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  EXPECT_TRUE(g.said("Arming motors", mavlink::kSeverityInfo));
  st = f.status();
  EXPECT_TRUE(st.armed);
  EXPECT_EQ(st.base_mode & kModeFlagSafetyArmed, kModeFlagSafetyArmed);
  EXPECT_EQ(st.system_status, kStateActive);
}

TEST(ArduCopterFacade, GuidedRefusedWithoutPositionThenAccepted) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(1.0);
  EXPECT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::failed);
  EXPECT_TRUE(g.said("Mode change to GUIDED failed: requires position", mavlink::kSeverityWarning));
  EXPECT_EQ(f.status().custom_mode, 0u);
  EXPECT_EQ(g.send(mode_cmd(CopterMode::loiter)), MavResult::failed);
  EXPECT_EQ(g.send(mode_cmd(CopterMode::land)), MavResult::accepted);  // LAND needs no position
  EXPECT_EQ(f.status().custom_mode, 9u);
  EXPECT_EQ(g.send(cmd(kCmdDoSetMode, {1.0f, 42.0f})), MavResult::failed);
  EXPECT_TRUE(g.said("No such mode 42"));
  EXPECT_EQ(g.send(cmd(kCmdDoSetMode, {0.0f, 4.0f})), MavResult::denied);  // no custom-mode flag
  g.run(7.5);
  EXPECT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  EXPECT_EQ(f.status().custom_mode, 4u);
  EXPECT_EQ(f.status().mode_name, "GUIDED");
  EXPECT_EQ(f.status().base_mode & kModeFlagGuidedEnabled, kModeFlagGuidedEnabled);
  EXPECT_EQ(g.send(mode_cmd(CopterMode::auto_mission)), MavResult::failed);  // no mission
  EXPECT_EQ(f.mode(), CopterMode::guided);
}

TEST(ArduCopterFacade, ArmingNeedsAnArmableModeUnlessForced) {
  ArduCopterFacade f;
  Gcs g{f};
  EXPECT_EQ(g.send(arm_cmd(true, true)), MavResult::accepted);  // forced before the EKF is ready
  EXPECT_EQ(g.send(arm_cmd(false)), MavResult::accepted);
  g.run(8.1);
  for (CopterMode m : {CopterMode::land, CopterMode::rtl}) {
    ASSERT_EQ(g.send(mode_cmd(m)), MavResult::accepted);
    EXPECT_EQ(g.send(arm_cmd(true)), MavResult::failed) << to_string(m);
    EXPECT_TRUE(
        g.said(std::string("Arm: ") + to_string(m) + " mode not armable", mavlink::kSeverityCritical));
  }
  for (CopterMode m : {CopterMode::stabilize, CopterMode::alt_hold, CopterMode::guided, CopterMode::loiter}) {
    ASSERT_EQ(g.send(mode_cmd(m)), MavResult::accepted);
    EXPECT_EQ(g.send(arm_cmd(true)), MavResult::accepted) << to_string(m);
    EXPECT_EQ(g.send(arm_cmd(false)), MavResult::accepted);
  }
  EXPECT_EQ(g.send(cmd(kCmdComponentArmDisarm, {2.0f})), MavResult::unsupported);
  // Forced in LAND: armed, then LAND disarms at once on the ground.
  ASSERT_EQ(g.send(mode_cmd(CopterMode::land)), MavResult::accepted);
  EXPECT_EQ(g.send(arm_cmd(true, true)), MavResult::accepted);
  g.run(0.1);
  EXPECT_FALSE(f.status().armed);
}

TEST(ArduCopterFacade, AutoDisarmAfterDisarmDelayOnTheGround) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(8.1);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  g.run(9.9);
  EXPECT_TRUE(f.status().armed);
  g.run(0.2);
  EXPECT_FALSE(f.status().armed);
  EXPECT_TRUE(g.said("Disarming motors", mavlink::kSeverityInfo));
  EXPECT_EQ(f.counters().auto_disarms, 1u);

  ArduCopterParams p;
  p.disarm_delay_s = 0;  // DISARM_DELAY 0: never
  ArduCopterFacade never(p);
  Gcs g2{never};
  g2.run(8.1);
  ASSERT_EQ(g2.send(arm_cmd(true)), MavResult::accepted);
  g2.run(30.0);
  EXPECT_TRUE(never.status().armed);
}

TEST(ArduCopterFacade, DisarmOnlyOnTheGroundUnlessForced) {
  ArduCopterFacade f;
  Gcs g{f};
  to_guided_hover(g);
  EXPECT_EQ(g.send(arm_cmd(false)), MavResult::failed);
  EXPECT_TRUE(f.status().armed);
  EXPECT_EQ(g.send(arm_cmd(false, true)), MavResult::accepted);
  g.run(2.0);
  EXPECT_FALSE(f.status().armed);
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  EXPECT_EQ(alt(f), 0.0);
}

TEST(ArduCopterFacade, TakeoffOnlyArmedInGuidedWithParam7AboveHome) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(8.1);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);  // STABILIZE
  EXPECT_EQ(g.send(takeoff_cmd(3.0f)), MavResult::failed);
  ASSERT_EQ(g.send(arm_cmd(false)), MavResult::accepted);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  EXPECT_EQ(g.send(takeoff_cmd(3.0f)), MavResult::failed);  // disarmed
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  EXPECT_EQ(g.send(takeoff_cmd(NAN)), MavResult::failed);
  EXPECT_EQ(g.send(takeoff_cmd(0.0f)), MavResult::failed);    // not upwards
  ASSERT_EQ(g.send(takeoff_cmd(3.0f)), MavResult::accepted);  // 3 m above home, not AMSL
  g.run(0.1);
  EXPECT_EQ(f.status().landed_state, kLandedTakeoff);
  EXPECT_EQ(g.send(takeoff_cmd(5.0f)), MavResult::failed);  // already flying
  ASSERT_TRUE(g.run_until([&] { return f.status().landed_state == kLandedInAir; }, 10.0));
  g.run(3.0);
  EXPECT_NEAR(alt(f), 3.0, 0.1);
  EXPECT_EQ(f.mode(), CopterMode::guided);
  EXPECT_TRUE(f.status().armed);
}

TEST(ArduCopterFacade, ZeroVelocitySetpointsDuringTakeoffKeepItOnTheGroundAndItDisarms) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(8.1);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(2.5f)), MavResult::accepted);
  g.streaming = true;  // a GCS streaming zero velocity from the next tick, as a hovering console does
  g.run(0.5);
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  EXPECT_LT(alt(f), 0.2);
  EXPECT_TRUE(f.status().armed);
  g.run(5.0);
  EXPECT_EQ(alt(f), 0.0);  // never climbs
  EXPECT_TRUE(f.status().armed);
  ASSERT_TRUE(g.run_until([&] { return !f.status().armed; }, 6.0));
  EXPECT_EQ(f.counters().auto_disarms, 1u);
  EXPECT_TRUE(g.said("Disarming motors"));
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
}

TEST(ArduCopterFacade, TheSameTakeoffWithSetpointsWithheldReachesTheTarget) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(8.1);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(2.5f)), MavResult::accepted);
  ASSERT_TRUE(g.run_until([&] { return f.status().landed_state == kLandedInAir; }, 10.0));
  EXPECT_NEAR(alt(f), 2.5, 0.15);
  g.streaming = true;  // now the zero-velocity stream holds it there
  g.run(15.0);
  EXPECT_NEAR(alt(f), 2.5, 0.15);
  EXPECT_TRUE(f.status().armed);
  EXPECT_EQ(f.status().landed_state, kLandedInAir);
  EXPECT_EQ(f.counters().auto_disarms, 0u);
}

TEST(ArduCopterFacade, AVelocityTargetAboveTheGroundStopsTheClimb) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(8.1);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::guided)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(6.0f)), MavResult::accepted);
  ASSERT_TRUE(g.run_until([&] { return alt(f) > 1.5; }, 5.0));
  g.streaming = true;
  g.run(5.0);
  EXPECT_EQ(f.status().landed_state, kLandedInAir);
  EXPECT_GT(alt(f), 1.4);
  EXPECT_LT(alt(f), 4.0);  // far below the 6 m target
}

TEST(ArduCopterFacade, GuidedTimeoutStopsTheVehicle) {
  ArduCopterFacade f;
  Gcs g{f};
  to_guided_hover(g);
  g.sp = target(kFrameBodyNed, kMaskVel, 2.0f, 0, 0, 0);
  g.streaming = true;
  g.run(4.0);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.x, 2.0, 0.05);
  g.streaming = false;
  g.run(2.9);
  EXPECT_NEAR(speed(f), 2.0, 0.05);  // the last target still holds
  EXPECT_EQ(f.counters().guided_timeouts, 0u);
  g.run(2.5);
  EXPECT_EQ(f.counters().guided_timeouts, 1u);
  EXPECT_LT(speed(f), 0.05);
  EXPECT_EQ(f.mode(), CopterMode::guided);
  EXPECT_EQ(f.status().landed_state, kLandedInAir);
}

TEST(ArduCopterFacade, SetpointFramesMasksAndModes) {
  ArduCopterFacade f;
  Gcs g{f};
  to_guided_hover(g);
  g.streaming = true;
  g.sp = target(kFrameLocalNed, kMaskVel, 1.0f, 0, 0, 0);  // LOCAL_NED north
  g.run(3.0);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.x, 1.0, 0.05);
  g.sp = target(kFrameBodyNed, kMaskVel, 0, 0, 0, static_cast<float>(90 * kDegToRad));
  g.run(1.0);
  g.sp = target(kFrameBodyNed, kMaskVel, 0, 0, 0, 0);
  g.run(2.0);
  EXPECT_NEAR(f.telemetry().yaw_rad, 90 * kDegToRad, 0.1);
  for (const std::uint8_t frame : {kFrameBodyNed, kFrameBodyOffsetNed}) {  // forward is now east
    g.sp = target(frame, kMaskVel, 1.5f, 0, 0, 0);
    g.run(3.0);
    EXPECT_NEAR(f.telemetry().vel_ned_m_s.y, 1.5, 0.05) << int(frame);
  }
  g.sp =
      target(kFrameLocalOffsetNed, kMaskVel, 1.0f, 0, 0, 0);  // LOCAL_OFFSET_NED: north whatever the heading
  g.run(3.0);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.x, 1.0, 0.05);
  g.streaming = false;
  // vz is used even when masked (vx, vy, vz go together); yaw rate is not when masked.
  const double a0 = alt(f);
  EXPECT_EQ(
      f.on_setpoint(target(kFrameBodyNed, kMaskVel | type_mask::kVz | type_mask::kYawRate, 0, 0, -1.0f, 1.0f),
                    g.t_us),
      SetpointResult::accepted);
  g.run(1.0);
  EXPECT_GT(alt(f), a0 + 0.5);
  EXPECT_LT(std::abs(f.vehicle().state().yaw_rate_deg_s), 1.0);
  EXPECT_EQ(f.on_setpoint(target(kFrameBodyNed, kMaskVel & ~type_mask::kX, 1.0f, 0, 0, 0), g.t_us),
            SetpointResult::rejected_mask);
  EXPECT_EQ(f.on_setpoint(target(kFrameBodyNed, kMaskVel, NAN, 0, 0, 0), g.t_us),
            SetpointResult::rejected_value);
  // An unsupported frame stops the vehicle.
  EXPECT_EQ(f.on_setpoint(target(kFrameGlobalRelativeAltInt, kMaskVel, 1.0f, 0, 0, 0), g.t_us),
            SetpointResult::rejected_frame);
  g.run(2.0);
  EXPECT_LT(std::hypot(speed(f), f.telemetry().vel_ned_m_s.z), 0.05);
  EXPECT_EQ(f.counters().setpoints_rejected, 3u);
  // Outside GUIDED: ignored and counted.
  ASSERT_EQ(g.send(mode_cmd(CopterMode::loiter)), MavResult::accepted);
  EXPECT_EQ(f.on_setpoint(target(kFrameBodyNed, kMaskVel, 2.0f, 0, 0, 0), g.t_us),
            SetpointResult::ignored_mode);
  g.run(2.0);
  EXPECT_LT(speed(f), 0.05);
  EXPECT_EQ(f.counters().setpoints_ignored, 1u);
}

TEST(ArduCopterFacade, LandDescendsAndDisarmsAtTouchdown) {
  for (const CommandLong& land : {cmd(kCmdNavLand), mode_cmd(CopterMode::land)}) {
    ArduCopterFacade f;
    Gcs g{f};
    to_guided_hover(g);
    ASSERT_EQ(g.send(land), MavResult::accepted);
    g.run(0.1);
    EXPECT_EQ(f.status().custom_mode, 9u);
    EXPECT_EQ(f.status().landed_state, kLandedLanding);
    ASSERT_TRUE(g.run_until([&] { return f.status().landed_state == kLandedOnGround; }, 12.0));
    EXPECT_FALSE(f.status().armed);  // at touchdown, not DISARM_DELAY later
    EXPECT_TRUE(g.said("Disarming motors"));
    EXPECT_EQ(f.mode(), CopterMode::land);
    EXPECT_EQ(f.counters().auto_disarms, 0u);
  }
}

TEST(ArduCopterFacade, RtlClimbsReturnsHomeAndLands) {
  ArduCopterFacade f;
  Gcs g{f};
  to_guided_hover(g);
  g.streaming = true;
  g.sp = target(kFrameLocalNed, kMaskVel, 2.0f, 0, 0, 0);
  g.run(6.0);
  g.streaming = false;
  ASSERT_GT(f.telemetry().pos_ned_m.x, 8.0);
  ASSERT_EQ(g.send(mode_cmd(CopterMode::rtl)), MavResult::accepted);
  ASSERT_TRUE(g.run_until([&] { return alt(f) > 14.0; }, 15.0));
  ASSERT_TRUE(g.run_until([&] { return !f.status().armed; }, 90.0));
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  EXPECT_LT(std::hypot(f.telemetry().pos_ned_m.x, f.telemetry().pos_ned_m.y), 0.5);
  EXPECT_EQ(f.mode(), CopterMode::rtl);
}

TEST(ArduCopterFacade, GripperFailsUnlessConfigured) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(1.0);
  EXPECT_EQ(g.send(cmd(kCmdDoGripper, {1.0f, 1.0f})), MavResult::failed);
  EXPECT_FALSE(f.vehicle().state().gripper_closed);
  ArduCopterParams p;
  p.gripper = true;
  ArduCopterFacade with(p);
  Gcs g2{with};
  g2.run(1.0);
  EXPECT_EQ(g2.send(cmd(kCmdDoGripper, {1.0f, 1.0f})), MavResult::accepted);
  EXPECT_TRUE(with.vehicle().state().gripper_closed);
  EXPECT_EQ(g2.send(cmd(kCmdDoGripper, {1.0f, 0.0f})), MavResult::accepted);
  EXPECT_FALSE(with.vehicle().state().gripper_closed);
  EXPECT_EQ(g2.send(cmd(kCmdDoGripper, {1.0f, 3.0f})), MavResult::failed);
}

TEST(ArduCopterFacade, MessageIntervalRequestMessageAndUnknownCommands) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(1.0);
  EXPECT_EQ(g.send(cmd(kCmdSetMessageInterval, {9999.0f, 20000.0f})), MavResult::accepted);
  EXPECT_EQ(f.message_interval_us(9999), 20000);
  EXPECT_EQ(f.message_interval_us(33), 0);
  EXPECT_EQ(g.send(cmd(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)})),
            MavResult::failed);  // no home yet
  EXPECT_EQ(g.send(cmd(kCmdRequestMessage, {static_cast<float>(GpsRawInt::kId)})), MavResult::accepted);
  g.run(7.5);
  EXPECT_EQ(g.send(cmd(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)})), MavResult::accepted);
  EXPECT_EQ(g.send(cmd(999)), MavResult::unsupported);
}

TEST(ArduCopterFacade, LosingTheGcsChangesNothingButTheLinkFlag) {
  ArduCopterFacade f;
  Gcs g{f};
  to_guided_hover(g);
  f.on_heartbeat(g.t_us);  // the last one
  g.heartbeats = false;
  g.run(4.5);
  EXPECT_TRUE(f.status().gcs_link_ok);
  g.run(1.5);  // FS_GCS_TIMEOUT 5 s
  EXPECT_FALSE(f.status().gcs_link_ok);
  g.run(20.0);  // FS_GCS_ENABLE 0: still hovering in GUIDED
  EXPECT_EQ(f.mode(), CopterMode::guided);
  EXPECT_EQ(f.status().landed_state, kLandedInAir);
  EXPECT_NEAR(alt(f), 3.0, 0.1);
  g.heartbeats = true;
  g.run(0.1);
  EXPECT_TRUE(f.status().gcs_link_ok);
}

TEST(ArduCopterFacade, NoticesFitOneStatustext) {
  ArduCopterFacade f;
  Gcs g{f};
  g.run(1.0);
  g.send(cmd(kCmdDoSetMode, {1.0f, 200.0f}));
  g.send(arm_cmd(true));
  ASSERT_FALSE(g.notices.empty());
  for (const auto& n : g.notices) EXPECT_LE(n.text.size(), 50u) << n.text;
}

}  // namespace
}  // namespace g2u::sim
