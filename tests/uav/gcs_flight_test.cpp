// GcsProtocol on a real autopilot's terms: takeoff until complete (ArduCopter: no setpoint may
// replace its takeoff target; PX4: OFFBOARD only after AUTO.TAKEOFF), landing, the autopilot's
// reasons for a refusal, and the readiness facts. Explicit time, scripted vehicle.
#include <gtest/gtest.h>

#include "gcs_harness.hpp"
#include "uav/mavlink/flight_modes.hpp"
#include "uav/uav_link.hpp"

namespace g2u::mavlink {
namespace {

using gcs_test::Harness;
using gcs_test::kMs;
using gcs_test::kS;
using gcs_test::velocity;

constexpr std::uint32_t kPx4Loiter = px4_custom_mode(kPx4MainAuto, kPx4AutoLoiter);
constexpr std::uint32_t kPx4Takeoff = px4_custom_mode(kPx4MainAuto, kPx4AutoTakeoff);

struct Vehicle {
  std::uint8_t autopilot = kAutopilotArdupilot;
  std::uint32_t mode = kCopterGuided;
  bool armed = true;
  std::uint8_t landed = kLandedOnGround;
  double height_m = 0.0;
};

// Connects, then runs to `end` streaming the glove's setpoint every 20 ms and the vehicle's
// telemetry every 100 ms (HEARTBEAT every second), acknowledging every command as accepted.
void fly(Harness& h, Vehicle& v, TimeUs end, bool ack_all = true) {
  std::size_t acked = 0;
  h.run_until(end, 20 * kMs, [&] {
    h.gcs.set_velocity(velocity(0, 0, 0, 0), h.t);
    if (h.t % kS == 0) h.heartbeat(v.autopilot, v.mode, v.armed);
    if (h.t % (100 * kMs) == 0) {
      GlobalPositionInt g;
      g.relative_alt_mm = static_cast<std::int32_t>(v.height_m * 1000);
      g.alt_mm = 34'000 + g.relative_alt_mm;
      h.vehicle_sends(g);
      h.vehicle_sends(ExtendedSysState{0, v.landed});
    }
    const auto cmds = h.sent_of<CommandLong>();
    for (; ack_all && acked < cmds.size(); ++acked) {
      if (cmds[acked].second.command != kCmdSetMessageInterval)
        h.ack(cmds[acked].second.command, kResultAccepted);
    }
  });
}

std::size_t setpoints_between(const Harness& h, TimeUs from, TimeUs to) {
  std::size_t n = 0;
  for (const auto& [t, sp] : h.sent_of<SetPositionTargetLocalNed>()) n += (t >= from && t < to);
  return n;
}

TEST(GcsFlight, ArduCopterGetsNoSetpointUntilItsTakeoffCompletes) {
  Harness h;
  Vehicle v;
  v.mode = 0;  // STABILIZE: the console asks for GUIDED before the takeoff
  h.heartbeat(v.autopilot, v.mode, v.armed);
  fly(h, v, kS);
  ASSERT_GT(setpoints_between(h, 0, kS), 10u) << "armed on the ground: setpoints stream";
  const TimeUs t0 = h.t;
  h.gcs.takeoff(2.0, h.t);
  v.mode = kCopterGuided;
  fly(h, v, t0 + 2 * kS);
  // GUIDED requested before the takeoff, in that order.
  const auto cmds = h.sent_of<CommandLong>();
  std::vector<std::uint16_t> order;
  for (const auto& [t, c] : cmds) {
    if (t >= t0 && (c.command == kCmdDoSetMode || c.command == kCmdNavTakeoff)) order.push_back(c.command);
  }
  ASSERT_GE(order.size(), 2u);
  EXPECT_EQ(order[0], kCmdDoSetMode);
  EXPECT_EQ(order[1], kCmdNavTakeoff);
  EXPECT_FLOAT_EQ(h.commands(kCmdNavTakeoff)[0].second.param[6], 2.0f) << "ArduPilot: p7 above home";
  EXPECT_EQ(h.gcs.flight().phase(), FlightPhase::taking_off);
  v.landed = kLandedTakeoff;
  v.height_m = 1.0;
  fly(h, v, t0 + 4 * kS);
  v.height_m = 1.85;
  v.landed = kLandedInAir;
  fly(h, v, t0 + 5 * kS);
  EXPECT_EQ(setpoints_between(h, t0, t0 + 4 * kS), 0u) << "a setpoint would replace the takeoff target";
  EXPECT_EQ(h.gcs.flight().phase(), FlightPhase::flying);
  EXPECT_GT(setpoints_between(h, t0 + 4 * kS + 200 * kMs, t0 + 5 * kS), 10u) << "the glove flies after it";
  ASSERT_FALSE(h.flow.empty());
  EXPECT_EQ(h.flow.back().kind, FlowEventKind::takeoff_complete);
}

TEST(GcsFlight, ArduCopterLandingGetsNoSetpointAndHoldDuringTakeoffWaits) {
  Harness h;
  Vehicle v;
  v.landed = kLandedInAir;
  v.height_m = 5.0;
  h.heartbeat(v.autopilot, v.mode, v.armed);
  fly(h, v, kS);
  EXPECT_EQ(h.gcs.flight().phase(), FlightPhase::flying);
  const TimeUs t0 = h.t;
  h.gcs.land(h.t);
  v.mode = kCopterLand;
  v.landed = kLandedLanding;
  fly(h, v, t0 + 2 * kS);
  EXPECT_EQ(setpoints_between(h, t0 + 100 * kMs, t0 + 2 * kS), 0u);
  v.landed = kLandedOnGround;
  v.armed = false;
  v.height_m = 0;
  fly(h, v, t0 + 3 * kS);
  EXPECT_EQ(h.gcs.flight().phase(), FlightPhase::ground);
  ASSERT_FALSE(h.flow.empty());
  EXPECT_EQ(h.flow.back().kind, FlowEventKind::landed);
}

TEST(GcsFlight, Px4EngagesOffboardOnlyAfterAutoTakeoff) {
  Harness h;
  Vehicle v;
  v.autopilot = kAutopilotPx4;
  v.mode = kPx4Loiter;
  h.heartbeat(v.autopilot, v.mode, v.armed);
  fly(h, v, 200 * kMs);
  h.gcs.engage_control(h.t);  // the arm's OFFBOARD request, still waiting for the 1 s lead
  h.gcs.takeoff(2.0, h.t);    // ... dropped: it would end the takeoff
  const TimeUs t0 = h.t;
  v.mode = kPx4Takeoff;
  v.landed = kLandedTakeoff;
  v.height_m = 1.0;
  fly(h, v, t0 + 3 * kS);
  EXPECT_TRUE(h.commands(kCmdDoSetMode).empty()) << "no OFFBOARD during AUTO.TAKEOFF";
  EXPECT_GT(setpoints_between(h, t0, t0 + 3 * kS), 10u) << "PX4 needs the stream before OFFBOARD";
  // PX4 reaches its takeoff altitude and loiters: the console takes over in OFFBOARD.
  v.mode = kPx4Loiter;
  v.landed = kLandedInAir;
  v.height_m = 1.5;  // below 90 %: the autopilot's own word completes it
  fly(h, v, t0 + 5 * kS);
  EXPECT_EQ(h.gcs.flight().takeoff_state(), TakeoffState::complete);
  const auto modes = h.commands(kCmdDoSetMode);
  ASSERT_FALSE(modes.empty());
  EXPECT_FLOAT_EQ(modes[0].second.param[1], 6.0f) << "OFFBOARD";
}

TEST(GcsFlight, TakeoffThatDoesNotClimbFails) {
  Harness h;
  Vehicle v;
  h.heartbeat(v.autopilot, v.mode, v.armed);
  fly(h, v, kS);
  h.gcs.takeoff(2.0, h.t);
  const TimeUs t0 = h.t;
  fly(h, v, t0 + 7 * kS);  // acknowledged, but it stays on the ground
  ASSERT_FALSE(h.flow.empty());
  EXPECT_EQ(h.flow.back().kind, FlowEventKind::takeoff_failed);
  EXPECT_NE(h.flow.back().message.find("no climb within 5 s"), std::string::npos) << h.flow.back().message;
  EXPECT_EQ(h.gcs.flight().phase(), FlightPhase::ground);
}

Statustext text(std::uint8_t severity, std::string_view s, std::uint16_t id = 0, std::uint8_t seq = 0) {
  Statustext m;
  m.severity = severity;
  m.set_text(s);
  m.id = id;
  m.chunk_seq = seq;
  return m;
}

TEST(GcsFlight, RefusedArmCarriesTheAutopilotsReasonSentBeforeTheAck) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, 0);
  h.poll();
  h.t += 10 * kMs;
  const auto ticket = h.gcs.arm(h.t);
  h.poll();
  h.vehicle_sends(text(kSeverityCritical, "PreArm: Need Position Estimate"));
  h.vehicle_sends(text(kSeverityInfo, "EKF3 IMU0 initialised"));  // not a warning: not a reason
  h.ack(kCmdComponentArmDisarm, kResultFailed);
  h.poll();
  EXPECT_TRUE(h.results.empty()) << "held for more of the reason";
  h.t += 300 * kMs;
  h.poll();
  ASSERT_EQ(h.results.size(), 1u);
  EXPECT_EQ(h.results[0].ticket, ticket);
  EXPECT_EQ(h.results[0].reason, "PreArm: Need Position Estimate");
  EXPECT_EQ(describe(h.results[0], "arm"), "arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)");
  ASSERT_EQ(h.texts.size(), 2u);
  EXPECT_EQ(h.texts[0].severity, kSeverityCritical);
}

TEST(GcsFlight, RefusedArmWaitsForAChunkedReasonAfterTheAck) {
  Harness h;
  h.heartbeat(kAutopilotPx4, kPx4Loiter);
  h.poll();
  h.gcs.arm(h.t);
  h.poll();
  h.t += 20 * kMs;
  h.ack(kCmdComponentArmDisarm, kResultDenied);
  h.poll();
  EXPECT_TRUE(h.results.empty()) << "held for the reason";
  h.t += 50 * kMs;
  const std::string why = "Arming denied: Resolve system health failures first";
  h.vehicle_sends(text(kSeverityCritical, "Preflight Fail: vertical velocity unstable"));
  h.vehicle_sends(text(kSeverityCritical, std::string_view(why).substr(0, 50), 77, 0));
  h.vehicle_sends(text(kSeverityCritical, std::string_view(why).substr(50), 77, 1));
  h.poll();
  EXPECT_TRUE(h.results.empty()) << "more may come until 300 ms after the ACK";
  h.t += 250 * kMs;
  h.poll();
  ASSERT_EQ(h.results.size(), 1u);
  EXPECT_EQ(h.results[0].reason, "Preflight Fail: vertical velocity unstable; " + why);
  // PX4 reports no pre-arm bit: the refusal is remembered as the pre-arm state until armed.
  EXPECT_EQ(h.gcs.readiness().last_arm_refusal, describe(h.results[0], "arm"));
  h.heartbeat(kAutopilotPx4, kPx4Loiter, true);
  EXPECT_TRUE(h.gcs.readiness().last_arm_refusal.empty());
}

// The mode change's refusal text arrives after the arm went out (the queue sends the arm on the
// mode's ACK): the texts that name the subject of each command are its reason.
TEST(GcsFlight, AnEarlierCommandsRefusalIsNotThisOnesReason) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, 0);
  h.poll();
  h.gcs.send_command(kCmdDoSetMode, {1, 4, 0, 0, 0, 0, 0}, h.t);
  h.gcs.arm(h.t);
  h.poll();  // DO_SET_MODE goes out; the arm waits for its answer
  h.t += 10 * kMs;
  h.ack(kCmdDoSetMode, kResultFailed);
  h.poll();  // the arm goes out now
  h.vehicle_sends(text(kSeverityWarning, "Mode change to GUIDED failed: requires position"));
  h.t += 10 * kMs;
  h.ack(kCmdComponentArmDisarm, kResultFailed);
  h.vehicle_sends(text(kSeverityCritical, "PreArm: Need Position Estimate"));
  h.poll();
  h.t += 300 * kMs;
  h.poll();
  ASSERT_EQ(h.results.size(), 2u);
  EXPECT_EQ(h.results[0].reason, "Mode change to GUIDED failed: requires position");
  EXPECT_EQ(h.results[1].command, kCmdComponentArmDisarm);
  EXPECT_EQ(h.results[1].reason, "PreArm: Need Position Estimate");
}

TEST(GcsFlight, RefusalWithoutAReasonIsReleasedAfterTheWait) {
  Harness h;
  h.heartbeat(kAutopilotPx4, kPx4Loiter);
  h.poll();
  h.gcs.set_gripper(true, h.t);
  h.poll();
  h.ack(kCmdDoGripper, kResultUnsupported);
  h.poll();
  EXPECT_TRUE(h.results.empty());
  EXPECT_LE(h.gcs.next_deadline_us(), h.t + 300 * kMs);
  h.t += 300 * kMs;
  h.poll();
  ASSERT_EQ(h.results.size(), 1u);
  EXPECT_EQ(describe(h.results[0], "gripper_close"),
            "gripper_close refused: the autopilot gave no reason (MAV_RESULT_UNSUPPORTED)");
}

TEST(GcsFlight, ReadinessFactsFromTheVehicle) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, 0);
  h.poll();
  const VehicleReadiness& r = h.gcs.readiness();
  EXPECT_FALSE(r.prearm_ok.has_value());
  EXPECT_FALSE(r.home_set);
  SysStatus ss;
  ss.sensors_present = ss.sensors_enabled = kSensorPrearmCheck | 1;
  ss.sensors_health = 1;
  h.vehicle_sends(ss);
  ASSERT_TRUE(r.prearm_ok.has_value());
  EXPECT_FALSE(*r.prearm_ok);
  ss.sensors_health |= kSensorPrearmCheck;
  h.vehicle_sends(ss);
  EXPECT_TRUE(*r.prearm_ok);
  EkfStatusReport ekf;
  ekf.flags = ekf_flags::kAttitude | ekf_flags::kPosHorizAbs;
  h.vehicle_sends(ekf);
  EXPECT_EQ(r.ekf_flags, ekf.flags);
  HomePosition home;
  home.altitude_mm = 584'090;
  home.latitude_degE7 = 473'976'520;  // 0.0000900 deg (10.0 m) south of the position below
  home.longitude_degE7 = 85'455'940;
  h.vehicle_sends(home);
  EXPECT_TRUE(r.home_set);
  EXPECT_DOUBLE_EQ(r.home_amsl_m, 584.09);
  ASSERT_TRUE(r.home_deg.has_value());
  GlobalPositionInt none;  // lat, lon 0, 0: PX4 without a global position
  h.vehicle_sends(none);
  EXPECT_FALSE(r.global_deg.has_value());
  GlobalPositionInt g;
  g.lat_degE7 = 473'977'420;
  g.lon_degE7 = 85'455'940 + 1'330;  // 0.000133 deg east: 10.0 m at 47.4 deg north
  h.vehicle_sends(g);
  ASSERT_TRUE(r.global_deg.has_value());
  EXPECT_NEAR(r.global_deg->first, 47.397742, 1e-9);
  const auto [north, east] = uav::geo_offset_m(*r.home_deg, *r.global_deg);
  EXPECT_NEAR(north, 10.02, 0.01);
  EXPECT_NEAR(east, 10.02, 0.01);
  GpsRawInt gps;
  gps.fix_type = kGpsFix3d;
  gps.satellites_visible = 10;
  h.vehicle_sends(gps);
  EXPECT_EQ(r.gps_fix_type, kGpsFix3d);
  EXPECT_EQ(r.gps_satellites, 10);
  // The link lost and back: everything must be heard again.
  h.t += 4 * kS;
  h.poll();
  h.heartbeat(kAutopilotArdupilot, 0);
  h.poll();
  EXPECT_FALSE(h.gcs.readiness().home_set);
  EXPECT_FALSE(h.gcs.readiness().global_deg.has_value());
}

TEST(GcsFlight, Px4TakeoffUsesHomePositionAltitude) {
  Harness h;
  h.heartbeat(kAutopilotPx4, kPx4Loiter, true);
  h.poll();
  HomePosition home;
  home.altitude_mm = 488'000;
  h.vehicle_sends(home);
  h.gcs.takeoff(2.0, h.t);
  h.poll();
  const auto t = h.commands(kCmdNavTakeoff);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FLOAT_EQ(t[0].second.param[6], 490.0f);
}

}  // namespace
}  // namespace g2u::mavlink
