// DroneSim (drone-sim's MAVLink autopilot endpoint) against the console's own GcsProtocol, in one
// process with explicit time: streams and rates, acks with MAV_RESULT, the AMSL takeoff conversion,
// arm -> OFFBOARD -> takeoff -> LOITER, and SET_MESSAGE_INTERVAL.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "uav/drone_sim.hpp"
#include "uav/mavlink/gcs_protocol.hpp"

namespace g2u::uav {
namespace {

using namespace g2u::mavlink;

/// The GCS and the autopilot wired back to back; step() advances both by dt_us.
struct Loop {
  DroneSim ap{DroneSimParams{}, sim::Px4Facade{}};
  GcsProtocol gcs;
  TimeUs now_us = 1'000'000;
  std::map<std::uint32_t, int> received;  ///< msgid -> count at the GCS
  std::vector<std::string> notes;
  std::vector<CommandResult> results;

  void deliver_to_gcs(const DroneSimOutput& out) {
    for (const auto& f : out.frames) {
      Parser p;
      for (const Frame& fr : p.feed_datagram(f)) ++received[fr.msgid];
      gcs.on_datagram(f, now_us);
    }
    for (const auto& n : out.notes) notes.push_back(n.text);
  }
  void step(TimeUs dt_us, const FlightCommand* sp = nullptr) {
    for (TimeUs t = 0; t < dt_us; t += 5'000) {
      now_us += 5'000;
      if (sp) gcs.set_velocity(*sp, now_us);
      GcsOutput g = gcs.poll(now_us);
      for (auto& r : g.results) results.push_back(r);
      for (const auto& f : g.frames) {
        DroneSimOutput out;
        ap.on_datagram(f, now_us, out);
        deliver_to_gcs(out);
      }
      DroneSimOutput out;
      ap.poll(now_us, out);
      deliver_to_gcs(out);
    }
  }
  bool noted(const std::string& s) const { return std::find(notes.begin(), notes.end(), s) != notes.end(); }
};

TEST(DroneSim, TakeoffParam7IsAmslLikePx4) {
  struct Row { float p7; double home; float want; };
  for (const Row r : {Row{36.5f, 34.0, 2.5f}, Row{35.0f, 34.0, 1.0f}, Row{1.5f, 34.0, -32.5f}, Row{101.0f, 100.0, 1.0f}}) {
    EXPECT_FLOAT_EQ(DroneSim::takeoff_p7_to_relative(r.p7, r.home), r.want) << r.p7;
  }
  EXPECT_TRUE(std::isnan(DroneSim::takeoff_p7_to_relative(NAN, 34.0)));
}

TEST(DroneSim, StreamsAtTheirRatesAndHonoursMessageInterval) {
  Loop l;
  l.step(2'000'000);
  // Before the GCS asks: 1 Hz heartbeat, 50 Hz attitude/position; then the GCS's start-up requests
  // (ATTITUDE, LOCAL_POSITION_NED 20 Hz; EXTENDED_SYS_STATE, BATTERY_STATUS, SYS_STATUS 1 Hz) apply.
  EXPECT_TRUE(l.gcs.link_ok());
  EXPECT_EQ(l.gcs.autopilot(), kAutopilotPx4);
  l.received.clear();
  l.step(4'000'000);
  EXPECT_NEAR(l.received[Heartbeat::kId], 4, 1);
  EXPECT_NEAR(l.received[Attitude::kId], 80, 2);
  EXPECT_NEAR(l.received[LocalPositionNed::kId], 80, 2);
  EXPECT_NEAR(l.received[ExtendedSysState::kId], 4, 1);
  EXPECT_NEAR(l.received[SysStatus::kId], 4, 1);
  EXPECT_NEAR(l.received[BatteryStatus::kId], 4, 1);
  EXPECT_NEAR(l.received[GlobalPositionInt::kId], 20, 1);
  EXPECT_TRUE(l.noted("ack 511 accepted"));
  EXPECT_TRUE(l.noted("gcs connected"));
  // Telemetry reached the console: battery from SYS_STATUS/BATTERY_STATUS, on the ground.
  EXPECT_GT(l.gcs.telemetry().battery_v, 15.0);
  EXPECT_EQ(l.gcs.telemetry().landed, LandedState::on_ground);
}

TEST(DroneSim, ArmOffboardTakeoffLoiterOffboardFlyLand) {
  Loop l;
  FlightCommand hover;
  hover.motion_enabled = false;
  l.step(1'500'000, &hover);
  l.gcs.engage_control(l.now_us);
  l.gcs.arm(l.now_us);
  l.step(3'000'000, &hover);
  EXPECT_TRUE(l.noted("ack 400 accepted"));
  EXPECT_TRUE(l.noted("ack 176 accepted"));
  EXPECT_TRUE(l.noted("armed"));
  EXPECT_TRUE(l.noted("mode OFFBOARD"));
  EXPECT_EQ(l.gcs.mode_request(), ModeRequest::confirmed);
  // The GCS sends p7 = home AMSL (34 m from GLOBAL_POSITION_INT) + 2 m: the vehicle climbs 2 m.
  l.gcs.takeoff(2.0, l.now_us);
  l.step(6'000'000, &hover);
  EXPECT_TRUE(l.noted("ack 22 accepted"));
  EXPECT_TRUE(l.noted("mode AUTO.TAKEOFF"));
  EXPECT_TRUE(l.noted("mode AUTO.LOITER"));
  EXPECT_TRUE(l.noted("landed in_air"));
  EXPECT_NEAR(-l.ap.facade().telemetry().pos_ned_m.z, 2.0, 0.15);
  // Back to OFFBOARD, then fly forward at 2 m/s.
  l.gcs.engage_control(l.now_us);
  FlightCommand fwd;
  fwd.motion_enabled = true;
  fwd.forward_m_s = 2.0;
  l.step(4'000'000, &fwd);
  EXPECT_EQ(l.ap.facade().status().mode, sim::FlightMode::offboard);
  EXPECT_NEAR(l.gcs.telemetry().vel_ned_m_s.x, 2.0, 0.1);
  // Gripper: DO_GRIPPER acked, state change noted.
  l.gcs.set_gripper(true, l.now_us);
  l.step(200'000, &fwd);
  EXPECT_TRUE(l.noted("ack 211 accepted"));
  EXPECT_TRUE(l.noted("gripper closed"));
  l.gcs.land(l.now_us);
  l.step(8'000'000, &hover);
  EXPECT_TRUE(l.noted("mode AUTO.LAND"));
  EXPECT_TRUE(l.noted("landed on_ground"));
  EXPECT_TRUE(l.noted("disarmed"));
}

TEST(DroneSim, DefaultTakeoffAltitudeWhenHomeUnknownAndIgnoresOtherTargets) {
  DroneSim ap{DroneSimParams{}, sim::Px4Facade{}};
  Encoder gcs(255, 190);
  DroneSimOutput out;
  TimeUs now = 1'000'000;
  Heartbeat hb;
  hb.type = kMavTypeGcs;
  hb.autopilot = kAutopilotInvalid;
  ap.on_datagram(gcs.encode(hb), now, out);
  CommandLong arm;
  arm.command = kCmdComponentArmDisarm;
  arm.param[0] = 1;
  arm.target_system = 7;  // another vehicle: ignored, no ack
  out = {};
  ap.on_datagram(gcs.encode(arm), now, out);
  EXPECT_TRUE(out.frames.empty());
  EXPECT_EQ(ap.counters().ignored, 1u);
  arm.target_system = 1;
  ap.on_datagram(gcs.encode(arm), now, out);
  ASSERT_EQ(out.frames.size(), 1u);
  Parser p;
  const auto frames = p.feed_datagram(out.frames[0]);
  ASSERT_EQ(frames.size(), 1u);
  const auto ack = decode_as<CommandAck>(frames[0]);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->command, kCmdComponentArmDisarm);
  EXPECT_EQ(ack->result, kResultAccepted);
  EXPECT_EQ(ack->target_system, 255);
  EXPECT_EQ(ack->target_component, 190);
  CommandLong to;
  to.command = kCmdNavTakeoff;
  to.target_system = 1;
  to.param = {0, 0, 0, NAN, NAN, NAN, NAN};
  out = {};
  ap.on_datagram(gcs.encode(to), now + 10'000, out);
  for (TimeUs t = now + 20'000; t < now + 6'000'000; t += 20'000) ap.poll(t, out);
  EXPECT_NEAR(-ap.facade().telemetry().pos_ned_m.z, 2.5, 0.15);  // MIS_TAKEOFF_ALT
}

}  // namespace
}  // namespace g2u::uav
