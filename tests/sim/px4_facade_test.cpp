// Tests of the PX4-like facade with explicit time: arming checks, offboard stream rules,
// failsafes, MAV_RESULT codes and the published mode fields.
#include "uav/sim/px4_facade.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_helpers.hpp"

namespace g2u::sim {
namespace {

using namespace g2u::mavlink;

constexpr TimeUs kS = 1'000'000;
constexpr std::uint16_t kVyr = type_mask::kVelocityYawRate;  // vx, vy, vz and yaw rate used
constexpr std::uint32_t kOffboard = 0x00060000u;
constexpr std::uint32_t kLoiter = 0x03040000u;
constexpr std::uint32_t kLand = 0x06040000u;
constexpr std::uint32_t kTakeoff = 0x02040000u;

using testing::cmd;
using testing::target;

CommandLong arm_cmd(bool arm, bool force = false) {
  return cmd(kCmdComponentArmDisarm, {arm ? 1.0f : 0.0f, force ? kArmDisarmForce : 0.0f});
}
CommandLong mode_cmd(int main, int sub = 0) {
  return cmd(kCmdDoSetMode, {kModeFlagCustomModeEnabled, static_cast<float>(main), static_cast<float>(sub)});
}
CommandLong takeoff_cmd(float alt) { return cmd(kCmdNavTakeoff, {0, 0, 0, 0, 0, 0, alt}); }

/// A scripted ground station: heartbeats at 1 Hz and (optionally) a setpoint stream, with the
/// facade updated every 20 ms.
struct Gcs {
  Px4Facade& f;
  TimeUs t_us = 0;
  bool heartbeats = true;
  double setpoint_hz = 0.0;  // 0: no stream
  PositionTargetFields sp = target(kFrameBodyNed, type_mask::kVelocityYawRate, 0, 0, 0, 0);
  TimeUs next_hb_us = 0, next_sp_us = 0;

  void run(double seconds) {
    const TimeUs end = t_us + static_cast<TimeUs>(std::llround(seconds * kS));
    while (t_us < end) {
      t_us += 20'000;
      if (heartbeats && t_us >= next_hb_us) {
        f.on_heartbeat(t_us);
        next_hb_us = t_us + kS;
      }
      if (setpoint_hz > 0 && t_us >= next_sp_us) {
        f.on_setpoint(sp, t_us);
        next_sp_us = t_us + static_cast<TimeUs>(std::llround(kS / setpoint_hz));
      }
      f.update(t_us);
    }
  }
  MavResult send(const CommandLong& c) { return f.on_command(c, t_us); }
};

/// Armed, 3 m up, in OFFBOARD with a 20 Hz zero-velocity stream.
void to_offboard_hover(Gcs& g) {
  g.setpoint_hz = 20;
  g.run(1.5);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(3.0f)), MavResult::accepted);
  g.run(8.0);
  ASSERT_EQ(g.f.status().landed_state, kLandedInAir);
  ASSERT_EQ(g.send(mode_cmd(kPx4MainOffboard)), MavResult::accepted);
  ASSERT_EQ(g.f.status().custom_mode, kOffboard);
}

TEST(Px4Facade, CustomModeEncoding) {
  EXPECT_EQ(px4_custom_mode(kPx4MainOffboard), kOffboard);
  EXPECT_EQ(custom_mode_of(FlightMode::auto_loiter), kLoiter);
  EXPECT_EQ(custom_mode_of(FlightMode::auto_land), kLand);
  EXPECT_EQ(custom_mode_of(FlightMode::auto_takeoff), kTakeoff);
}

TEST(Px4Facade, ArmingNeedsAGcsHeartbeatUnlessForced) {
  Px4Facade f;
  Gcs g{f};
  g.heartbeats = false;
  g.run(2.0);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::temporarily_rejected);
  EXPECT_FALSE(f.status().armed);
  EXPECT_EQ(g.send(arm_cmd(true, true)), MavResult::accepted);
  EXPECT_TRUE(f.status().armed);
  EXPECT_EQ(f.status().base_mode, kModeFlagCustomModeEnabled | kModeFlagSafetyArmed);
  EXPECT_EQ(g.send(arm_cmd(false)), MavResult::accepted);
  EXPECT_EQ(f.status().base_mode, kModeFlagCustomModeEnabled);
  g.heartbeats = true;
  g.run(0.1);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  g.send(arm_cmd(false));
  g.heartbeats = false;
  g.run(10.5);  // heartbeat older than COM_DL_LOSS_T
  EXPECT_FALSE(f.status().gcs_link_ok);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::temporarily_rejected);
}

TEST(Px4Facade, GcsRequirementCanBeDisabled) {
  Px4FacadeParams p;
  p.require_gcs_for_arming = false;
  Px4Facade f(p);
  Gcs g{f};
  g.heartbeats = false;
  g.run(0.5);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
}

struct StreamCase {
  double hz;
  double seconds;
  MavResult expected;
};

TEST(Px4Facade, OffboardOnlyWithALiveSetpointStream) {
  const StreamCase cases[] = {
      {0.0, 3.0, MavResult::temporarily_rejected},  // nothing streamed
      {1.0, 5.0, MavResult::temporarily_rejected},  // too slow (< 2 Hz)
      {2.5, 0.5, MavResult::temporarily_rejected},  // fast enough but not for 1 s yet
      {2.5, 1.3, MavResult::accepted},
      {20.0, 0.9, MavResult::temporarily_rejected},
      {20.0, 1.1, MavResult::accepted},
  };
  for (const StreamCase& c : cases) {
    Px4Facade f;
    Gcs g{f};
    g.run(1.0);
    g.setpoint_hz = c.hz;
    g.run(c.seconds);
    EXPECT_EQ(g.send(mode_cmd(kPx4MainOffboard)), c.expected) << c.hz << " Hz for " << c.seconds;
    EXPECT_EQ(f.status().custom_mode, c.expected == MavResult::accepted ? kOffboard : kLoiter);
  }
}

TEST(Px4Facade, RejectedSetpointsDoNotFeedTheStream) {
  struct Bad {
    PositionTargetFields sp;
    SetpointResult expected;
  };
  const Bad bad[] = {
      {target(kFrameBodyOffsetNed, kVyr, 1, 0, 0, 0), SetpointResult::rejected_frame},
      {target(kFrameBodyNed, kVyr | type_mask::kVx, 1, 0, 0, 0), SetpointResult::rejected_mask},
      {target(kFrameBodyNed, kVyr & ~type_mask::kX, 1, 0, 0, 0),
       SetpointResult::rejected_mask},  // position requested
      {target(kFrameBodyNed, kVyr, NAN, 0, 0, 0), SetpointResult::rejected_value},
  };
  for (const Bad& b : bad) {
    Px4Facade f;
    Gcs g{f};
    g.sp = b.sp;
    g.setpoint_hz = 20;
    g.run(2.0);
    EXPECT_EQ(f.on_setpoint(b.sp, g.t_us), b.expected);
    EXPECT_FALSE(f.px4_status().offboard_stream_ok);
    EXPECT_EQ(g.send(mode_cmd(kPx4MainOffboard)), MavResult::temporarily_rejected);
    EXPECT_EQ(f.counters().setpoints_rejected, f.counters().setpoints);
  }
}

TEST(Px4Facade, OffboardFlightFollowsBodyAndLocalSetpoints) {
  Px4Facade f;
  Gcs g{f};
  to_offboard_hover(g);
  g.sp = target(kFrameBodyNed, kVyr, 2.0f, 0, 0, 0);  // forward at heading 0: north
  g.run(5.0);
  Telemetry t = f.telemetry();
  EXPECT_EQ(t.mode, "OFFBOARD");
  EXPECT_NEAR(t.vel_ned_m_s.x, 2.0, 0.01);
  EXPECT_NEAR(t.vel_ned_m_s.y, 0.0, 0.01);
  g.sp = target(kFrameBodyNed, kVyr, 0, 0, 0, static_cast<float>(90 * kDegToRad));  // yaw right at 90 deg/s
  g.run(1.0);
  g.sp = target(kFrameBodyNed, kVyr, 0, 0, 0, 0);
  g.run(2.0);
  EXPECT_NEAR(f.telemetry().yaw_rad, 90 * kDegToRad, 0.1);
  g.sp = target(kFrameBodyNed, kVyr, 1.5f, 0, 0, 0);  // body forward now points east
  g.run(4.0);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.y, 1.5, 0.05);
  g.sp = target(kFrameLocalNed, kVyr, 1.0f, 0, 0, 0);  // LOCAL_NED: north, whatever the heading
  g.run(4.0);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.x, 1.0, 0.1);
  EXPECT_NEAR(f.telemetry().vel_ned_m_s.y, 0.0, 0.1);
  EXPECT_EQ(f.counters().offboard_losses, 0u);
}

TEST(Px4Facade, OffboardLossFailsafeAfterOneSecond) {
  for (FailsafeAction action : {FailsafeAction::hold, FailsafeAction::land}) {
    Px4FacadeParams p;
    p.offboard_loss_action = action;
    Px4Facade f(p);
    Gcs g{f};
    to_offboard_hover(g);
    g.sp = target(kFrameBodyNed, kVyr, 3.0f, 0, 0, 0);
    g.run(3.0);
    g.setpoint_hz = 0;  // the stream stops
    g.run(0.9);
    EXPECT_EQ(f.status().custom_mode, kOffboard);
    g.run(0.2);
    EXPECT_EQ(f.status().custom_mode, action == FailsafeAction::hold ? kLoiter : kLand);
    EXPECT_EQ(f.counters().offboard_losses, 1u);
    g.run(15.0);
    if (action == FailsafeAction::hold) {
      EXPECT_LT(f.telemetry().ground_speed_m_s(), 0.05);
      EXPECT_EQ(f.status().landed_state, kLandedInAir);
    } else {
      EXPECT_EQ(f.status().landed_state, kLandedOnGround);
    }
    const auto notes = f.take_notices();
    ASSERT_FALSE(notes.empty());
    EXPECT_EQ(notes.back().text.rfind("Offboard lost", 0), 0u);
  }
}

TEST(Px4Facade, GcsLinkLossAfterTenSeconds) {
  Px4FacadeParams p;
  p.gcs_loss_action = FailsafeAction::land;
  Px4Facade f(p);
  Gcs g{f};
  to_offboard_hover(g);
  g.heartbeats = false;  // setpoints keep coming: only the heartbeat is gone
  g.run(9.5);
  EXPECT_TRUE(f.status().gcs_link_ok);
  EXPECT_EQ(f.status().custom_mode, kOffboard);
  g.run(1.0);
  EXPECT_FALSE(f.status().gcs_link_ok);
  EXPECT_EQ(f.status().custom_mode, kLand);
  EXPECT_EQ(f.counters().gcs_losses, 1u);
  g.run(10.0);
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  g.heartbeats = true;
  g.run(1.0);
  EXPECT_TRUE(f.status().gcs_link_ok);
}

struct AckCase {
  const char* what;
  CommandLong c;
  bool armed_first;
  MavResult expected;
};

TEST(Px4Facade, AcksCarryRealResultCodes) {
  const AckCase cases[] = {
      {"unknown command", cmd(999), false, MavResult::unsupported},
      {"arm p1=2", cmd(kCmdComponentArmDisarm, {2.0f}), false, MavResult::denied},
      {"takeoff disarmed", takeoff_cmd(3.0f), false, MavResult::temporarily_rejected},
      {"takeoff too low", takeoff_cmd(0.1f), true, MavResult::denied},
      {"takeoff default alt", takeoff_cmd(NAN), true, MavResult::accepted},
      {"land on ground", cmd(kCmdNavLand), true, MavResult::temporarily_rejected},
      {"mode manual without RC", mode_cmd(kPx4MainPosctl), false, MavResult::temporarily_rejected},
      {"mode mission", mode_cmd(kPx4MainAuto, kPx4AutoMission), false, MavResult::unsupported},
      {"mode 42", mode_cmd(42), false, MavResult::denied},
      {"mode without custom flag", cmd(kCmdDoSetMode, {0.0f, 4.0f, 3.0f}), false, MavResult::denied},
      {"mode loiter", mode_cmd(kPx4MainAuto, kPx4AutoLoiter), false, MavResult::accepted},
      {"gripper id 0", cmd(kCmdDoGripper, {0.0f, 1.0f}), false, MavResult::denied},
      {"gripper id 2 of 1", cmd(kCmdDoGripper, {2.0f, 1.0f}), false, MavResult::denied},
      {"gripper action 3", cmd(kCmdDoGripper, {1.0f, 3.0f}), false, MavResult::denied},
      {"gripper grab", cmd(kCmdDoGripper, {1.0f, 1.0f}), false, MavResult::accepted},
      {"message interval", cmd(kCmdSetMessageInterval, {static_cast<float>(LocalPositionNed::kId), 20000.0f}),
       false, MavResult::accepted},
  };
  for (const AckCase& c : cases) {
    Px4Facade f;
    Gcs g{f};
    g.run(1.0);
    if (c.armed_first) {
      ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
    }
    const MavResult r = f.on_command(c.c, g.t_us);
    EXPECT_EQ(r, c.expected) << c.what << ": " << to_string(r);
  }
}

TEST(Px4Facade, TakeoffThenLoiterThenLandAndAutoDisarm) {
  Px4Facade f;
  Gcs g{f};
  g.run(1.0);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  ASSERT_EQ(g.send(takeoff_cmd(NAN)), MavResult::accepted);
  g.run(0.1);
  EXPECT_EQ(f.status().custom_mode, kTakeoff);
  EXPECT_EQ(f.status().landed_state, kLandedTakeoff);
  g.run(8.0);
  EXPECT_EQ(f.status().custom_mode, kLoiter);  // PX4 loiters after takeoff
  EXPECT_NEAR(f.telemetry().altitude_m(), 2.5, 0.05);
  EXPECT_EQ(g.send(arm_cmd(false)), MavResult::temporarily_rejected);  // not landed
  ASSERT_EQ(g.send(cmd(kCmdNavLand)), MavResult::accepted);
  g.run(0.1);
  EXPECT_EQ(f.status().landed_state, kLandedLanding);
  g.run(8.0);
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  EXPECT_FALSE(f.status().armed);
  EXPECT_EQ(f.status().system_status, kStateStandby);
}

TEST(Px4Facade, ArmInOffboardNeedsTheStreamAndAClimbLiftsOff) {
  Px4Facade f;
  Gcs g{f};
  g.setpoint_hz = 10;
  g.run(1.5);
  ASSERT_EQ(g.send(mode_cmd(kPx4MainOffboard)), MavResult::accepted);
  ASSERT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
  g.sp = target(kFrameBodyNed, kVyr, 0, 0, -1.0f, 0);
  g.run(2.0);
  EXPECT_EQ(f.status().landed_state, kLandedInAir);
  EXPECT_GT(f.telemetry().altitude_m(), 1.0);
}

TEST(Px4Facade, ForceDisarmInTheAirCutsTheMotors) {
  Px4Facade f;
  Gcs g{f};
  to_offboard_hover(g);
  EXPECT_EQ(g.send(arm_cmd(false)), MavResult::temporarily_rejected);
  EXPECT_EQ(g.send(arm_cmd(false, true)), MavResult::accepted);
  g.run(2.0);
  EXPECT_EQ(f.status().landed_state, kLandedOnGround);
  EXPECT_EQ(f.telemetry().altitude_m(), 0.0);
}

TEST(Px4Facade, PreflightChecksFailUntilReadyAfter) {
  Px4FacadeParams p;
  p.ready_after_s = 5.0;
  Px4Facade f(p);
  Gcs g{f};
  g.run(2.0);
  AutopilotStatus st = f.status();
  EXPECT_FALSE(st.prearm_ok);
  EXPECT_FALSE(st.home_set);
  EXPECT_EQ(st.gps_fix_type, mavlink::kGpsNoFix);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::denied);
  const auto notes = f.take_notices();
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].text, "Preflight Fail: vertical velocity unstable");
  EXPECT_EQ(notes[1].text, "Arming denied: Resolve system health failures first");  // 51: not cut
  EXPECT_EQ(notes[1].severity, mavlink::kSeverityCritical);
  EXPECT_EQ(g.send(cmd(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)})),
            MavResult::failed);  // no home yet
  g.run(3.1);
  st = f.status();
  EXPECT_TRUE(st.prearm_ok);
  EXPECT_TRUE(st.home_set);
  EXPECT_EQ(st.gps_fix_type, mavlink::kGpsFix3d);
  EXPECT_EQ(st.mode_name, "AUTO.LOITER");
  EXPECT_EQ(g.send(cmd(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)})), MavResult::accepted);
  EXPECT_EQ(g.send(arm_cmd(true)), MavResult::accepted);
}

TEST(Px4Facade, TimeGoingBackwardsIsIgnoredAndCounted) {
  Px4Facade f;
  f.update(5 * kS);
  f.update(6 * kS);
  f.on_heartbeat(4 * kS);
  EXPECT_EQ(f.counters().late_inputs, 1u);
  EXPECT_EQ(f.status().now_us, 6 * kS);
  EXPECT_EQ(f.vehicle().time_us(), 1 * kS);
  EXPECT_EQ(f.message_interval_us(32), 0);
}

}  // namespace
}  // namespace g2u::sim
