// The state snapshot from the console's parts: glove freshness, counters, alarms and the link.
#include "app/snapshot_builder.hpp"

#include <gtest/gtest.h>

namespace g2u::app {
namespace {

constexpr TimeUs kMs = 1000;

struct Parts {
  Config config;
  SessionCore core{config};
  GloveRoster roster;
  GloveGate gate;
  GloveStreamStats stream;
  RejectCounters rejects;
  FlightCommand command;
  Preflight preflight = assess_preflight({});
  std::deque<api::AutopilotMessage> autopilot;
  HapticCue haptic;
  BoundsCheck bounds;
  AlarmRegistry alarms;
  LatencyStats pipeline_latency, glove_to_setpoint;

  SnapshotSources at(TimeUs now_us) const {
    SnapshotSources in;
    in.now_us = now_us;
    in.t_ms = now_us / 1000;
    in.glove = &roster;
    in.gate = &gate;
    in.stream = &stream;
    in.rejects = &rejects;
    in.core = &core;
    in.command = &command;
    in.preflight = &preflight;
    in.autopilot_messages = &autopilot;
    in.haptic = &haptic;
    in.bounds = &bounds;
    in.alarms = &alarms;
    in.pipeline_latency = &pipeline_latency;
    in.glove_to_setpoint = &glove_to_setpoint;
    return in;
  }
};

TEST(SnapshotBuilder, BeforeAnyGloveTheGloveIsStaleAndDisconnected) {
  const Parts p;
  const api::Snapshot s = build_snapshot(p.at(5'000 * kMs));
  EXPECT_EQ(s.t_ms, 5'000);
  EXPECT_FALSE(s.glove_connected);
  EXPECT_TRUE(s.glove_stale);
  EXPECT_EQ(s.last_frame_age_ms, -1);
  EXPECT_EQ(s.uav_link, "") << "no link yet";
  EXPECT_FALSE(s.session_id);
  EXPECT_FALSE(s.preflight_go);
  EXPECT_EQ(s.preflight.size(), p.preflight.items.size());
}

TEST(SnapshotBuilder, GloveFreshnessFollowsTheArbitersRuleAndConnectionTheSecond) {
  // The default stale_after_ms is 250 ms.
  Parts p;
  p.roster.on_frame("g1", "a:1", 1'000 * kMs, p.config.pipeline.arbiter, 60'000'000, false);
  const api::Snapshot fresh = build_snapshot(p.at(1'250 * kMs));
  EXPECT_EQ(fresh.glove_id, "g1");
  EXPECT_FALSE(fresh.glove_stale);
  EXPECT_TRUE(fresh.glove_connected);
  EXPECT_EQ(fresh.last_frame_age_ms, 250);
  const api::Snapshot stale = build_snapshot(p.at(1'251 * kMs));
  EXPECT_TRUE(stale.glove_stale);
  EXPECT_TRUE(stale.glove_connected) << "stale for control, still heard";
  EXPECT_FALSE(build_snapshot(p.at(1'000 * kMs + kGloveConnectedUs)).glove_connected);
}

TEST(SnapshotBuilder, RejectedCountersListDecoderReasonsThenWrongSource) {
  Parts p;
  p.rejects.add(RejectReason::malformed_json);
  p.rejects.add(RejectReason::malformed_json);
  const auto& arbiter = p.config.pipeline.arbiter;
  p.roster.on_frame("g1", "a:1", 0, arbiter, 60'000'000, false);
  p.roster.on_frame("g1", "b:2", 1 * kMs, arbiter, 60'000'000, false);  // intruder
  p.roster.on_frame("g2", "c:3", 2 * kMs, arbiter, 60'000'000, false);  // another glove
  const api::Snapshot s = build_snapshot(p.at(3 * kMs));
  ASSERT_EQ(s.rejected.size(), 2u);
  EXPECT_EQ(s.rejected[0].first, to_string(RejectReason::malformed_json));
  EXPECT_EQ(s.rejected[0].second, 2u);
  EXPECT_EQ(s.rejected[1].first, "wrong_source");
  EXPECT_EQ(s.rejected[1].second, 1u);
  ASSERT_EQ(s.other_gloves.size(), 1u);
  EXPECT_EQ(s.other_gloves[0], "g2");
}

TEST(SnapshotBuilder, CarriesAlarmsMessagesStreamAndClients) {
  Parts p;
  p.alarms.raise("glove_stale", "no fresh glove frame", 7);
  p.autopilot.push_back({9, 4, "PreArm: Need Position Estimate"});
  p.stream.frames = 42;
  p.stream.battery_v = 3.9;
  p.stream.battery_known = true;
  p.stream.last_gesture = std::make_pair(GestureKind::gripper_close, std::int64_t{11});
  p.command.forward_m_s = 1.5;
  p.pipeline_latency.add(30);
  SnapshotSources in = p.at(20 * kMs);
  in.session_id = 3;
  in.ws_clients = 2;
  in.ws_messages_skipped = 5;
  in.http_requests = 12;
  const api::Snapshot s = build_snapshot(in);
  ASSERT_EQ(s.alarms.size(), 1u);
  EXPECT_EQ(s.alarms[0].code, "glove_stale");
  EXPECT_EQ(s.alarms[0].since_ms, 7);
  ASSERT_EQ(s.autopilot_messages.size(), 1u);
  EXPECT_EQ(s.autopilot_messages[0].text, "PreArm: Need Position Estimate");
  EXPECT_EQ(s.frames, 42u);
  EXPECT_DOUBLE_EQ(s.glove_battery_v, 3.9);
  EXPECT_TRUE(s.glove_battery_known);
  ASSERT_TRUE(s.last_gesture);
  EXPECT_EQ(s.last_gesture->second, 11);
  EXPECT_DOUBLE_EQ(s.command.forward_m_s, 1.5);
  EXPECT_EQ(s.pipeline_latency_us.samples, 1u);
  EXPECT_EQ(s.session_id, 3);
  EXPECT_EQ(s.ws_clients, 2u);
  EXPECT_EQ(s.ws_messages_skipped, 5u);
  EXPECT_EQ(s.http_requests, 12u);
  EXPECT_EQ(s.speed_thresholds_m_s, p.config.speed_thresholds());
}

TEST(SnapshotBuilder, CarriesTheGeofenceAndTheUavAgainstIt) {
  Parts p;
  EXPECT_FALSE(build_snapshot(p.at(kMs)).geofence.enabled);  // no world: no fence
  Config c = p.config;
  c.pipeline.haptics.geofence = {true, {-10, -20, -8}, {30, 20, 0}, 2.5};
  p.core.restart(c);
  p.bounds = {BoundsState::near, 1.5, "north"};
  const api::Snapshot s = build_snapshot(p.at(kMs));
  EXPECT_TRUE(s.geofence.enabled);
  EXPECT_EQ(s.geofence.margin_m, 2.5);
  EXPECT_EQ(s.geofence.max_ned_m.x, 30.0);
  EXPECT_EQ(s.bounds.state, BoundsState::near);
  EXPECT_EQ(s.bounds.distance_m, 1.5);
  EXPECT_STREQ(s.bounds.side, "north");
}

}  // namespace
}  // namespace g2u::app
