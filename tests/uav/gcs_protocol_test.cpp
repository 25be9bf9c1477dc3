// GcsProtocol: table-driven scenarios with explicit time against a scripted vehicle.
#include "uav/mavlink/gcs_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gcs_harness.hpp"

#include "uav/mavlink/flight_modes.hpp"

namespace g2u::mavlink {
namespace {

using gcs_test::Harness;
using gcs_test::kMs;
using gcs_test::kS;
using gcs_test::velocity;

TEST(GcsProtocol, HeartbeatAtOneHertzAndNoSetpointWithoutVehicle) {
  Harness h;
  h.poll();
  h.run_until(3 * kS + 500 * kMs, 10 * kMs, [&] { h.gcs.set_velocity(velocity(1, 0, 0, 0), h.t); });
  const auto hbs = h.sent_of<Heartbeat>();
  ASSERT_EQ(hbs.size(), 4u);
  for (std::size_t i = 0; i < hbs.size(); ++i) {
    EXPECT_EQ(hbs[i].first, static_cast<TimeUs>(i) * kS);
    EXPECT_EQ(hbs[i].second.type, kMavTypeGcs);
    EXPECT_EQ(hbs[i].second.autopilot, kAutopilotInvalid);
    EXPECT_EQ(hbs[i].second.system_status, kStateActive);
  }
  EXPECT_TRUE(h.sent_of<SetPositionTargetLocalNed>().empty());
  EXPECT_FALSE(h.gcs.link_ok());
}

TEST(GcsProtocol, SetpointsStreamAt20HzAndAtOnceOnChange) {
  Harness h;
  h.heartbeat(kAutopilotPx4, px4_custom_mode(kPx4MainPosctl));
  h.poll();
  const FlightCommand a = velocity(1.5, -0.5, 0.2, 10.0);
  h.gcs.set_velocity(a, h.t);
  h.poll();
  h.run_until(1 * kS, 10 * kMs, [&] { h.gcs.set_velocity(a, h.t); });
  auto sps = h.sent_of<SetPositionTargetLocalNed>();
  ASSERT_EQ(sps.size(), 21u);  // t = 0, 50, ..., 1000 ms
  for (std::size_t i = 0; i < sps.size(); ++i) EXPECT_EQ(sps[i].first, static_cast<TimeUs>(i) * 50 * kMs);
  const auto& sp = sps.back().second;
  EXPECT_EQ(sp.coordinate_frame, kFrameBodyNed);
  EXPECT_EQ(sp.type_mask, 1479);
  EXPECT_FLOAT_EQ(sp.vx_m_s, 1.5f);
  EXPECT_FLOAT_EQ(sp.vy_m_s, -0.5f);
  EXPECT_FLOAT_EQ(sp.vz_m_s, 0.2f);
  EXPECT_NEAR(sp.yaw_rate_rad_s, 10.0 * kDegToRad, 1e-6);
  EXPECT_EQ(sp.target_system, 1);
  EXPECT_EQ(sp.target_component, 1);
  EXPECT_EQ(sp.time_boot_ms, 1000u);
  // A change goes out at the next poll, not at the next 50 ms slot.
  h.t += 5 * kMs;
  h.gcs.set_velocity(velocity(2.0, 0, 0, 0), h.t);
  h.poll();
  sps = h.sent_of<SetPositionTargetLocalNed>();
  ASSERT_EQ(sps.size(), 22u);
  EXPECT_EQ(sps.back().first, 1005 * kMs);
  EXPECT_FLOAT_EQ(sps.back().second.vx_m_s, 2.0f);
}

TEST(GcsProtocol, StaleInputHoversThenStops) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, kCopterGuided);
  h.gcs.set_velocity(velocity(3, 1, 0, 20), h.t);
  h.poll();
  h.run_until(4 * kS, 10 * kMs, [&] {
    if (h.t % kS == 0) h.heartbeat(kAutopilotArdupilot, kCopterGuided);
  });
  const auto sps = h.sent_of<SetPositionTargetLocalNed>();
  ASSERT_FALSE(sps.empty());
  bool saw_zero = false;
  for (const auto& [ts, sp] : sps) {
    if (ts <= 500 * kMs) {
      EXPECT_FLOAT_EQ(sp.vx_m_s, 3.0f) << ts;
    } else {
      EXPECT_EQ(sp.vx_m_s, 0.0f) << ts;
      EXPECT_EQ(sp.vy_m_s, 0.0f) << ts;
      EXPECT_EQ(sp.yaw_rate_rad_s, 0.0f) << ts;
      saw_zero = true;
    }
  }
  EXPECT_TRUE(saw_zero);
  EXPECT_EQ(h.event_count(GcsEvent::setpoint_stale), 1);
  EXPECT_EQ(h.event_count(GcsEvent::setpoint_stopped), 1);
  EXPECT_LE(sps.back().first, 3 * kS);
  EXPECT_GT(sps.back().first, 3 * kS - 50 * kMs);
  EXPECT_FALSE(h.gcs.streaming());
}

TEST(GcsProtocol, SetpointInputIsSanitised) {
  struct Row {
    FlightCommand in;
    float vx, vy, vz, yaw_rad_s;
    std::uint64_t rejected;
  };
  FlightCommand off = velocity(5, 5, 5, 5);
  off.motion_enabled = false;
  const Row rows[] = {
      {velocity(NAN, 1, 0, 0), 0, 0, 0, 0, 1},
      {velocity(1, 0, INFINITY, 0), 0, 0, 0, 0, 1},
      {velocity(100, -100, 40, 1000), 15, -15, 15, static_cast<float>(180 * kDegToRad), 0},
      {off, 0, 0, 0, 0, 0},
  };
  for (const Row& r : rows) {
    Harness h;
    h.heartbeat(kAutopilotPx4, 0);
    h.gcs.set_velocity(r.in, 0);
    h.poll();
    const auto sps = h.sent_of<SetPositionTargetLocalNed>();
    ASSERT_EQ(sps.size(), 1u);
    EXPECT_FLOAT_EQ(sps[0].second.vx_m_s, r.vx);
    EXPECT_FLOAT_EQ(sps[0].second.vy_m_s, r.vy);
    EXPECT_FLOAT_EQ(sps[0].second.vz_m_s, r.vz);
    EXPECT_FLOAT_EQ(sps[0].second.yaw_rate_rad_s, r.yaw_rad_s);
    EXPECT_EQ(h.gcs.counters().rejected_setpoints, r.rejected);
  }
}

TEST(GcsProtocol, ArmIsSentAtOnceAndAckReported) {
  Harness h;
  h.heartbeat(kAutopilotPx4, 0);
  const auto ticket = h.gcs.arm(h.t);
  h.poll();
  const auto arms = h.commands(kCmdComponentArmDisarm);
  ASSERT_EQ(arms.size(), 1u);  // not delayed by the SET_MESSAGE_INTERVAL requests of the connection
  EXPECT_EQ(arms[0].second.param[0], 1.0f);
  EXPECT_EQ(arms[0].second.target_system, 1);
  EXPECT_EQ(h.commands(kCmdSetMessageInterval).size(), 1u);
  h.t += 30 * kMs;
  h.ack(kCmdComponentArmDisarm, kResultAccepted);
  h.poll();
  ASSERT_EQ(h.results.size(), 1u);
  EXPECT_EQ(h.results[0].ticket, ticket);
  EXPECT_EQ(h.results[0].outcome, CommandOutcome::accepted);
  EXPECT_EQ(h.results[0].latency_us, 30 * kMs);
}

TEST(GcsProtocol, CommandsWithoutLinkAreRefused) {
  Harness h;
  const auto t = h.gcs.takeoff(5.0, 0);
  h.poll();
  ASSERT_EQ(h.results.size(), 1u);
  EXPECT_EQ(h.results[0].ticket, t);
  EXPECT_EQ(h.results[0].outcome, CommandOutcome::no_link);
  EXPECT_TRUE(h.sent_of<CommandLong>().empty());
}

TEST(GcsProtocol, CommandParameters) {
  struct Row {
    std::uint8_t autopilot;
    std::function<void(GcsProtocol&, TimeUs)> call;
    std::uint16_t command;
    std::array<float, 7> params;  // NaN = expect NaN
  };
  const Row rows[] = {
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.disarm(t); },
       kCmdComponentArmDisarm,
       {0, 0, 0, 0, 0, 0, 0}},
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.disarm(t, true); },
       kCmdComponentArmDisarm,
       {0, 21196, 0, 0, 0, 0, 0}},
      {kAutopilotArdupilot,
       [](GcsProtocol& g, TimeUs t) { g.takeoff(2.5, t); },
       kCmdNavTakeoff,
       {0, 0, 0, 0, 0, 0, 2.5f}},
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.takeoff(2.5, t); },
       kCmdNavTakeoff,
       {0, 0, 0, NAN, NAN, NAN, 490.5f}},
      {kAutopilotPx4, [](GcsProtocol& g, TimeUs t) { g.land(t); }, kCmdNavLand, {0, 0, 0, 0, 0, 0, 0}},
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.set_gripper(true, t); },
       kCmdDoGripper,
       {1, 1, 0, 0, 0, 0, 0}},
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.set_gripper(false, t); },
       kCmdDoGripper,
       {1, 0, 0, 0, 0, 0, 0}},
      {kAutopilotPx4,
       [](GcsProtocol& g, TimeUs t) { g.set_message_interval(33, 200000, t); },
       kCmdSetMessageInterval,
       {33, 200000, 0, 0, 0, 0, 0}},
  };
  for (const Row& r : rows) {
    GcsParams p;
    p.intervals.clear();
    Harness h(p);
    // ArduCopter in GUIDED already: a takeoff goes out without a mode change before it.
    h.heartbeat(r.autopilot, r.autopilot == kAutopilotArdupilot ? kCopterGuided : 0);
    GlobalPositionInt gp;
    gp.alt_mm = 498'000;          // AMSL
    gp.relative_alt_mm = 10'000;  // home is at 488 m AMSL
    h.vehicle_sends(gp);
    r.call(h.gcs, h.t);
    h.poll();
    const auto cs = h.commands(r.command);
    ASSERT_EQ(cs.size(), 1u) << r.command;
    for (int i = 0; i < 7; ++i) {
      if (std::isnan(r.params[i])) {
        EXPECT_TRUE(std::isnan(cs[0].second.param[i])) << r.command << " p" << i + 1;
      } else {
        EXPECT_FLOAT_EQ(cs[0].second.param[i], r.params[i]) << r.command << " p" << i + 1;
      }
    }
  }
}

TEST(GcsProtocol, InvalidTakeoffAltitudeRefused) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, kCopterGuided);
  h.gcs.takeoff(NAN, 0);
  h.gcs.takeoff(-1, 0);
  h.poll();
  ASSERT_EQ(h.results.size(), 2u);
  EXPECT_EQ(h.results[0].outcome, CommandOutcome::invalid);
  EXPECT_TRUE(h.commands(kCmdNavTakeoff).empty());
}

TEST(GcsProtocol, GripperStateFollowsAcceptedAck) {
  Harness h;
  h.heartbeat(kAutopilotPx4, 0);
  h.gcs.set_gripper(true, h.t);
  h.poll();
  EXPECT_FALSE(h.gcs.telemetry().gripper_closed);
  h.t += 10 * kMs;
  h.ack(kCmdDoGripper, kResultAccepted);
  h.poll();
  EXPECT_TRUE(h.gcs.telemetry().gripper_closed);
  h.gcs.set_gripper(false, h.t);
  h.poll();
  h.t += 10 * kMs;
  h.ack(kCmdDoGripper, kResultDenied);
  h.poll();
  EXPECT_TRUE(h.gcs.telemetry().gripper_closed);  // release denied: still closed
}

TEST(GcsProtocol, Px4OffboardAfterOneSecondOfStreaming) {
  Harness h;
  h.heartbeat(kAutopilotPx4, px4_custom_mode(kPx4MainPosctl));
  h.gcs.engage_control(h.t);
  h.poll();
  EXPECT_EQ(h.gcs.mode_request(), ModeRequest::waiting_for_stream);
  bool acked = false;
  h.run_until(3 * kS, 10 * kMs, [&] {
    if (h.t >= 200 * kMs) h.gcs.set_velocity(velocity(0, 0, 0, 0), h.t);
    const auto modes = h.commands(kCmdDoSetMode);
    if (!modes.empty() && !acked && h.t >= modes[0].first + 20 * kMs) {
      h.ack(kCmdDoSetMode, kResultAccepted);
      acked = true;
    }
    if (h.t % kS == 0) h.heartbeat(kAutopilotPx4, px4_custom_mode(acked ? kPx4MainOffboard : kPx4MainPosctl));
  });
  const auto modes = h.commands(kCmdDoSetMode);
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_EQ(modes[0].first, 1200 * kMs);  // first setpoint at 0.2 s + 1 s lead
  EXPECT_EQ(modes[0].second.param[0], 1.0f);
  EXPECT_EQ(modes[0].second.param[1], 6.0f);
  EXPECT_EQ(h.gcs.mode_request(), ModeRequest::confirmed);
  EXPECT_EQ(h.event_count(GcsEvent::mode_confirmed), 1);
  EXPECT_EQ(h.gcs.telemetry().mode, "OFFBOARD");
}

TEST(GcsProtocol, ArduPilotGuidedResentUntilHeartbeatShowsIt) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, kCopterLoiter);
  h.gcs.engage_control(h.t);
  h.poll();
  ASSERT_EQ(h.commands(kCmdDoSetMode).size(), 1u);  // no streaming lead for ArduPilot
  EXPECT_EQ(h.commands(kCmdDoSetMode)[0].second.param[1], 4.0f);
  std::size_t acked = 0;
  h.run_until(6 * kS, 10 * kMs, [&] {
    const auto modes = h.commands(kCmdDoSetMode);
    if (modes.size() > acked && h.t >= modes.back().first + 20 * kMs) {
      h.ack(kCmdDoSetMode, kResultAccepted);  // acked, but reverted during start-up the first time
      ++acked;
    }
    if (h.t % (500 * kMs) == 0) h.heartbeat(kAutopilotArdupilot, acked >= 2 ? kCopterGuided : kCopterLoiter);
  });
  const auto modes = h.commands(kCmdDoSetMode);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[1].first, 20 * kMs + 1500 * kMs);  // ack at 20 ms + mode_retry_us
  EXPECT_EQ(h.gcs.mode_request(), ModeRequest::confirmed);
  EXPECT_EQ(h.gcs.telemetry().mode, "GUIDED");
}

TEST(GcsProtocol, ModeGivesUpAfterMaxAttempts) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, kCopterLoiter);
  h.gcs.engage_control(h.t);
  h.poll();
  std::size_t acked = 0;
  h.run_until(15 * kS, 10 * kMs, [&] {
    const auto modes = h.commands(kCmdDoSetMode);
    if (modes.size() > acked && h.t >= modes.back().first + 20 * kMs) {
      h.ack(kCmdDoSetMode, kResultAccepted);
      ++acked;
    }
    if (h.t % (500 * kMs) == 0) h.heartbeat(kAutopilotArdupilot, kCopterLoiter);
  });
  EXPECT_EQ(h.commands(kCmdDoSetMode).size(), 5u);
  EXPECT_EQ(h.gcs.mode_request(), ModeRequest::failed);
  EXPECT_EQ(h.event_count(GcsEvent::mode_failed), 1);
}

TEST(GcsProtocol, UnknownAutopilotHasNoControlMode) {
  Harness h;
  h.heartbeat(kAutopilotGeneric, 0);
  h.gcs.engage_control(h.t);
  h.poll();
  EXPECT_EQ(h.gcs.mode_request(), ModeRequest::failed);
  EXPECT_TRUE(h.commands(kCmdDoSetMode).empty());
}

TEST(GcsProtocol, LinkLossAndReconnection) {
  Harness h;
  h.heartbeat(kAutopilotPx4, 0, true);
  h.poll();
  EXPECT_TRUE(h.gcs.link_ok());
  EXPECT_EQ(h.event_count(GcsEvent::link_up), 1);
  h.run_until(1 * kS, 10 * kMs, [&] {
    // The vehicle acks every SET_MESSAGE_INTERVAL 10 ms after it was sent.
    const auto iv = h.commands(kCmdSetMessageInterval);
    if (!iv.empty() && h.t == iv.back().first + 10 * kMs) h.ack(kCmdSetMessageInterval, kResultAccepted);
    if (h.t % kS == 0) h.heartbeat(kAutopilotPx4, 0, true);
  });
  const std::size_t n_intervals = GcsParams{}.intervals.size();
  EXPECT_EQ(h.commands(kCmdSetMessageInterval).size(), n_intervals);
  h.gcs.arm(h.t);                            // never acked
  h.run_until(4 * kS + 10 * kMs, 10 * kMs);  // no heartbeat after 1 s
  ASSERT_EQ(h.event_count(GcsEvent::link_lost), 1);
  EXPECT_EQ(h.events.back().first, 4 * kS + 10 * kMs);  // first poll more than 3 s after
  EXPECT_FALSE(h.gcs.link_ok());
  EXPECT_FALSE(h.gcs.telemetry().link_ok);
  ASSERT_FALSE(h.results.empty());
  const CommandResult& arm = h.results.back();
  EXPECT_EQ(arm.command, kCmdComponentArmDisarm);
  EXPECT_TRUE(arm.outcome == CommandOutcome::link_lost || arm.outcome == CommandOutcome::timeout);
  // The GCS heartbeat keeps going while the link is down.
  const auto hbs_before = h.sent_of<Heartbeat>().size();
  h.run_until(6 * kS, 10 * kMs);
  EXPECT_EQ(h.sent_of<Heartbeat>().size(), hbs_before + 2);
  // Heartbeats return: link up again, telemetry fresh, message intervals requested again.
  h.heartbeat(kAutopilotPx4, px4_custom_mode(kPx4MainOffboard), false);
  h.poll();
  EXPECT_TRUE(h.gcs.link_ok());
  EXPECT_EQ(h.event_count(GcsEvent::link_up), 2);
  EXPECT_EQ(h.commands(kCmdSetMessageInterval).size(), n_intervals + 1);
  EXPECT_FALSE(h.gcs.telemetry().armed);
  EXPECT_EQ(h.gcs.counters().link_losses, 1u);
}

TEST(GcsProtocol, ArmTimesOutWhenNeverAcked) {
  Harness h;
  h.heartbeat(kAutopilotPx4, 0);
  h.gcs.arm(h.t);
  h.poll();
  h.run_until(2500 * kMs, 10 * kMs, [&] {
    if (h.t % kS == 0) h.heartbeat(kAutopilotPx4, 0);
  });
  const auto arms = h.commands(kCmdComponentArmDisarm);
  ASSERT_EQ(arms.size(), 4u);
  for (std::size_t i = 0; i < arms.size(); ++i) {
    EXPECT_EQ(arms[i].first, static_cast<TimeUs>(i) * 500 * kMs);
    EXPECT_EQ(arms[i].second.confirmation, i);
  }
  bool timed_out = false;
  for (const auto& r : h.results)
    timed_out |= (r.command == kCmdComponentArmDisarm && r.outcome == CommandOutcome::timeout);
  EXPECT_TRUE(timed_out);
}

TEST(GcsProtocol, TelemetryFromVehicleMessages) {
  Harness h;
  h.heartbeat(kAutopilotArdupilot, kCopterGuided, true);
  Attitude a;
  a.roll_rad = 0.1f;
  a.pitch_rad = -0.2f;
  a.yaw_rad = 1.5f;
  h.vehicle_sends(a);
  h.vehicle_sends(LocalPositionNed{10, 1.0f, 2.0f, -5.0f, 0.5f, -0.5f, 0.1f});
  h.vehicle_sends(ExtendedSysState{0, kLandedInAir});
  BatteryStatus b;
  b.voltages_mV = {4000, 4000, 4000, 4000, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF};
  b.battery_remaining_pct = 55;
  h.vehicle_sends(b);
  const Telemetry& t = h.gcs.telemetry();
  EXPECT_TRUE(t.link_ok);
  EXPECT_TRUE(t.armed);
  EXPECT_EQ(t.mode, "GUIDED");
  EXPECT_EQ(t.landed, LandedState::in_air);
  EXPECT_NEAR(t.roll_rad, 0.1, 1e-6);
  EXPECT_NEAR(t.pitch_rad, -0.2, 1e-6);
  EXPECT_NEAR(t.yaw_rad, 1.5, 1e-6);
  EXPECT_NEAR(t.altitude_m(), 5.0, 1e-6);
  EXPECT_NEAR(t.vel_ned_m_s.x, 0.5, 1e-6);
  EXPECT_NEAR(t.battery_v, 16.0, 1e-9);
  EXPECT_NEAR(t.battery_pct, 55.0, 1e-9);
  SysStatus ss;
  ss.voltage_battery_mV = 15500;
  ss.battery_remaining_pct = -1;  // unknown: keeps the last value
  h.vehicle_sends(ss);
  EXPECT_NEAR(t.battery_v, 15.5, 1e-9);
  EXPECT_NEAR(t.battery_pct, 55.0, 1e-9);
}

TEST(GcsProtocol, IgnoresOtherGroundStationsAndSystems) {
  GcsParams p;
  p.target_sysid = 2;
  Harness h(p);
  Encoder other_gcs(250, 190), sys1(1, 1), sys2(2, 1);
  Heartbeat gcs_hb;
  gcs_hb.type = kMavTypeGcs;
  gcs_hb.autopilot = kAutopilotInvalid;
  h.gcs.on_datagram(other_gcs.encode(gcs_hb), 0);
  Heartbeat veh;
  veh.type = kMavTypeQuadrotor;
  veh.autopilot = kAutopilotPx4;
  h.gcs.on_datagram(sys1.encode(veh), 0);
  EXPECT_FALSE(h.gcs.vehicle_known());
  h.gcs.on_datagram(sys2.encode(veh), 0);
  EXPECT_EQ(h.gcs.vehicle_sysid(), 2);
  h.gcs.on_datagram(sys1.encode(LocalPositionNed{1, 9, 9, 9, 0, 0, 0}), 0);
  EXPECT_EQ(h.gcs.telemetry().pos_ned_m.x, 0.0);
  EXPECT_EQ(h.gcs.counters().ignored_frames, 3u);
}

TEST(GcsProtocol, PollingOnlyAtDeadlinesKeepsTheRates) {
  Harness h;
  h.heartbeat(kAutopilotPx4, 0);
  h.gcs.set_velocity(velocity(1, 0, 0, 0), h.t);
  h.poll();
  int polls = 0;
  while (h.t < 2 * kS) {
    const TimeUs d = h.gcs.next_deadline_us();
    ASSERT_GT(d, h.t) << "a deadline in the past after a poll";
    h.t = d;
    if (h.t % (100 * kMs) == 0) h.gcs.set_velocity(velocity(1, 0, 0, 0), h.t);
    if (h.t % kS == 0) h.heartbeat(kAutopilotPx4, 0);
    h.poll();
    ++polls;
  }
  EXPECT_EQ(h.sent_of<SetPositionTargetLocalNed>().size(), 41u);  // 20 Hz over 2 s, both ends
  EXPECT_EQ(h.sent_of<Heartbeat>().size(), 3u);
  EXPECT_LT(polls, 120);
}

TEST(GcsProtocol, ClockGoingBackIsReported) {
  Harness h;
  h.t = 1000 * kMs;
  h.poll();
  h.t = 500 * kMs;
  h.poll();
  EXPECT_EQ(h.event_count(GcsEvent::clock_went_back), 1);
}

}  // namespace
}  // namespace g2u::mavlink
