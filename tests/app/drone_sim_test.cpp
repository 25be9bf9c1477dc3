// DroneSim (drone-sim's MAVLink autopilot endpoint) against the console's own GcsProtocol, in one
// process with explicit time: streams and rates, acks with MAV_RESULT, the AMSL takeoff conversion,
// arm -> OFFBOARD -> takeoff -> LOITER, and SET_MESSAGE_INTERVAL. Then, against a bare encoder, the
// wire of the ArduPilot personality (HEARTBEAT autopilot 3 and custom_mode, the SYS_STATUS pre-arm
// bit, EKF_STATUS_REPORT, HOME_POSITION, GPS_RAW_INT, relative takeoff) and PX4's chunked STATUSTEXT.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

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
  struct Row {
    float p7;
    double home;
    float want;
  };
  for (const Row r :
       {Row{36.5f, 34.0, 2.5f}, Row{35.0f, 34.0, 1.0f}, Row{1.5f, 34.0, -32.5f}, Row{101.0f, 100.0, 1.0f}}) {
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
  EXPECT_EQ(l.ap.facade().status().mode_name, "OFFBOARD");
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

/// DroneSim driven by a bare encoder (no GcsProtocol): GCS heartbeats at 1 Hz, poll every 10 ms,
/// every frame received decoded and kept.
struct Raw {
  DroneSim ap;
  Encoder gcs{255, 190};
  TimeUs now_us = 1'000'000;
  TimeUs next_hb_us = 0;
  bool heartbeats = true;
  std::vector<Frame> frames;
  std::vector<std::string> notes;

  explicit Raw(DroneSim sim) : ap(std::move(sim)) {}
  void take(const DroneSimOutput& out) {
    for (const auto& d : out.frames) {
      Parser p;
      for (const Frame& f : p.feed_datagram(d)) frames.push_back(f);
    }
    for (const auto& n : out.notes) notes.push_back(n.text);
  }
  template <class M>
  void send(const M& m) {
    DroneSimOutput out;
    ap.on_datagram(gcs.encode(m), now_us, out);
    take(out);
  }
  void step(TimeUs dt_us) {
    for (TimeUs t = 0; t < dt_us; t += 10'000) {
      now_us += 10'000;
      if (heartbeats && now_us >= next_hb_us) {
        Heartbeat hb;
        hb.type = kMavTypeGcs;
        hb.autopilot = kAutopilotInvalid;
        send(hb);
        next_hb_us = now_us + 1'000'000;
      }
      DroneSimOutput out;
      ap.poll(now_us, out);
      take(out);
    }
  }
  template <class M>
  std::vector<M> all() const {
    std::vector<M> v;
    for (const Frame& f : frames) {
      if (auto m = decode_as<M>(f)) v.push_back(*m);
    }
    return v;
  }
  /// Sends a COMMAND_LONG and returns the result of its ack (-1: none).
  int command(std::uint16_t id, std::array<float, 7> p = {}) {
    CommandLong c;
    c.command = id;
    c.param = p;
    c.target_system = 1;
    frames.clear();
    send(c);
    const auto acks = all<CommandAck>();
    return acks.empty() || acks.back().command != id ? -1 : acks.back().result;
  }
  bool noted(const std::string& s) const { return std::find(notes.begin(), notes.end(), s) != notes.end(); }
};

DroneSim ardupilot() { return DroneSim{DroneSimParams{}, sim::ArduCopterFacade{}}; }

TEST(DroneSim, ArduPilotHeartbeatShowsTheModeAfterTheAck) {
  Raw r(ardupilot());
  r.step(1'500'000);
  auto hbs = r.all<Heartbeat>();
  ASSERT_FALSE(hbs.empty());
  EXPECT_EQ(hbs.back().autopilot, kAutopilotArdupilot);
  EXPECT_EQ(hbs.back().type, kMavTypeQuadrotor);
  EXPECT_EQ(hbs.back().custom_mode, 0u);  // STABILIZE
  EXPECT_EQ(hbs.back().base_mode & (kModeFlagCustomModeEnabled | kModeFlagSafetyArmed),
            kModeFlagCustomModeEnabled);
  EXPECT_EQ(hbs.back().system_status, kStateStandby);
  // GUIDED before the EKF has a position: FAILED, with ArduCopter's text.
  EXPECT_EQ(r.command(kCmdDoSetMode, {kModeFlagCustomModeEnabled, kCopterGuided}), kResultFailed);
  const auto texts = r.all<Statustext>();
  ASSERT_EQ(texts.size(), 1u);
  EXPECT_EQ(texts[0].text_string(), "Mode change to GUIDED failed: requires position");
  EXPECT_EQ(texts[0].severity, kSeverityWarning);
  EXPECT_EQ(texts[0].id, 0);
  r.step(7'000'000);
  EXPECT_EQ(r.command(kCmdDoSetMode, {kModeFlagCustomModeEnabled, kCopterGuided}), kResultAccepted);
  r.step(1'100'000);
  hbs = r.all<Heartbeat>();
  ASSERT_FALSE(hbs.empty());
  EXPECT_EQ(hbs.front().custom_mode, 4u);  // the first HEARTBEAT after the ack confirms GUIDED
  EXPECT_TRUE(r.noted("mode GUIDED"));
  EXPECT_TRUE(r.noted("ack 176 failed"));
  EXPECT_TRUE(r.noted("ack 176 accepted"));
}

TEST(DroneSim, ArduPilotPrearmBitEkfReportHomeAndGpsFollowReadiness) {
  Raw r(ardupilot());
  r.step(3'000'000);
  auto sys = r.all<SysStatus>();
  ASSERT_FALSE(sys.empty());
  EXPECT_EQ(sys.back().sensors_present & kSensorPrearmCheck, kSensorPrearmCheck);
  EXPECT_EQ(sys.back().sensors_enabled & kSensorPrearmCheck, kSensorPrearmCheck);
  EXPECT_EQ(sys.back().sensors_health & kSensorPrearmCheck, 0u);
  auto ekf = r.all<EkfStatusReport>();
  ASSERT_FALSE(ekf.empty());
  EXPECT_EQ(ekf.back().flags, sim::kEkfFlagsNoPosition);
  EXPECT_TRUE(r.all<HomePosition>().empty());
  auto gps = r.all<GpsRawInt>();
  ASSERT_GE(gps.size(), 2u);  // 1 Hz
  EXPECT_EQ(gps.back().fix_type, kGpsNoFix);
  EXPECT_EQ(r.command(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)}), kResultFailed);
  // Arming now: FAILED, with the critical PreArm text.
  EXPECT_EQ(r.command(kCmdComponentArmDisarm, {1}), kResultFailed);
  ASSERT_EQ(r.all<Statustext>().size(), 1u);
  EXPECT_EQ(r.all<Statustext>()[0].text_string(), "PreArm: Need Position Estimate");
  EXPECT_EQ(r.all<Statustext>()[0].severity, kSeverityCritical);
  r.frames.clear();
  r.step(7'000'000);  // 10 s after boot: the EKF has a position
  sys = r.all<SysStatus>();
  EXPECT_EQ(sys.back().sensors_health & kSensorPrearmCheck, kSensorPrearmCheck);
  EXPECT_EQ(r.all<EkfStatusReport>().back().flags, 0x33F);
  const auto homes = r.all<HomePosition>();
  ASSERT_FALSE(homes.empty());
  EXPECT_EQ(homes.back().latitude_degE7, 525163000);
  EXPECT_EQ(homes.back().longitude_degE7, 133777000);
  EXPECT_EQ(homes.back().altitude_mm, 34000);
  gps = r.all<GpsRawInt>();
  EXPECT_EQ(gps.back().fix_type, kGpsFix3d);
  EXPECT_EQ(gps.back().satellites_visible, 10);
  EXPECT_EQ(gps.back().lat_degE7, 525163000);
  EXPECT_EQ(r.command(kCmdRequestMessage, {static_cast<float>(HomePosition::kId)}), kResultAccepted);
  EXPECT_EQ(r.all<HomePosition>().size(), 1u);                       // sent at once with the ack
  EXPECT_EQ(r.command(kCmdRequestMessage, {12345}), kResultFailed);  // a message we never send
}

TEST(DroneSim, ArduPilotTakeoffParam7IsAboveHome) {
  Raw r(ardupilot());
  r.step(8'500'000);
  ASSERT_EQ(r.command(kCmdDoSetMode, {kModeFlagCustomModeEnabled, kCopterGuided}), kResultAccepted);
  ASSERT_EQ(r.command(kCmdComponentArmDisarm, {1}), kResultAccepted);
  ASSERT_EQ(r.command(kCmdNavTakeoff, {0, 0, 0, NAN, NAN, NAN, 2.0f}), kResultAccepted);  // 2 m, not AMSL
  r.step(6'000'000);
  EXPECT_NEAR(r.ap.facade().telemetry().altitude_m(), 2.0, 0.15);
  EXPECT_EQ(r.all<ExtendedSysState>().back().landed_state, kLandedInAir);
  EXPECT_TRUE(r.noted("statustext Arming motors"));
  EXPECT_TRUE(r.noted("landed in_air"));
}

TEST(DroneSim, Px4StatustextOver50CharactersComesInChunks) {
  sim::Px4FacadeParams fp;
  fp.ready_after_s = 5.0;
  Raw r(DroneSim{DroneSimParams{}, sim::Px4Facade{fp}});
  r.heartbeats = false;
  r.step(1'000'000);
  // Not ready: DENIED, one short text, then the 51-character summary in two chunks.
  EXPECT_EQ(r.command(kCmdComponentArmDisarm, {1}), kResultDenied);
  auto texts = r.all<Statustext>();
  ASSERT_EQ(texts.size(), 3u);
  EXPECT_EQ(texts[0].text_string(), "Preflight Fail: vertical velocity unstable");
  EXPECT_EQ(texts[0].id, 0);
  EXPECT_NE(texts[1].id, 0);
  EXPECT_EQ(texts[1].id, texts[2].id);
  EXPECT_EQ(texts[1].chunk_seq, 0);
  EXPECT_EQ(texts[2].chunk_seq, 1);
  EXPECT_EQ(texts[1].text_string().size(), 50u);
  EXPECT_EQ(texts[1].text_string() + texts[2].text_string(),
            "Arming denied: Resolve system health failures first");
  EXPECT_EQ(texts[2].text[1], '\0');  // the last chunk is shorter: NUL-terminated
  const std::uint16_t first_id = texts[1].id;
  // Ready, but no GCS heartbeat: TEMPORARILY_REJECTED with the summary alone, under a new id.
  r.step(5'000'000);
  EXPECT_EQ(r.command(kCmdComponentArmDisarm, {1}), kResultTemporarilyRejected);
  texts = r.all<Statustext>();
  ASSERT_EQ(texts.size(), 2u);
  EXPECT_NE(texts[0].id, first_id);
  EXPECT_EQ(texts[0].text_string() + texts[1].text_string(),
            "Arming denied: Resolve system health failures first");
}

TEST(DroneSim, StatustextChunkBoundaries) {
  const sim::AutopilotNotice n50{0, kSeverityInfo, std::string(50, 'a')};
  const sim::AutopilotNotice n100{0, kSeverityInfo, std::string(100, 'b')};
  auto c = DroneSim::statustext_chunks(n50, true, 7);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].id, 0);  // fits: not chunked
  c = DroneSim::statustext_chunks(n100, true, 7);
  ASSERT_EQ(c.size(), 3u);  // two full chunks, then an empty one to end the text
  EXPECT_EQ(c[2].chunk_seq, 2);
  EXPECT_EQ(c[2].text_string(), "");
  c = DroneSim::statustext_chunks(n100, false, 7);  // ArduPilot: one message, cut at 50
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].text_string(), std::string(50, 'b'));
}

TEST(DroneSim, Px4ReportsHomeGpsAndPrearmButNoEkfReport) {
  Raw r(DroneSim{DroneSimParams{}, sim::Px4Facade{}});
  r.heartbeats = false;
  r.step(1'500'000);
  EXPECT_EQ(r.all<SysStatus>().back().sensors_health & kSensorPrearmCheck, 0u);  // no GCS: PX4 would refuse
  r.heartbeats = true;
  r.step(2'000'000);
  EXPECT_EQ(r.all<SysStatus>().back().sensors_health & kSensorPrearmCheck, kSensorPrearmCheck);
  EXPECT_EQ(r.all<Heartbeat>().back().autopilot, kAutopilotPx4);
  EXPECT_TRUE(r.all<EkfStatusReport>().empty());
  EXPECT_FALSE(r.all<HomePosition>().empty());
  EXPECT_EQ(r.all<GpsRawInt>().back().fix_type, kGpsFix3d);
  // GPS_RAW_INT honours SET_MESSAGE_INTERVAL like the other streams.
  ASSERT_EQ(r.command(kCmdSetMessageInterval, {static_cast<float>(GpsRawInt::kId), -1}), kResultAccepted);
  r.step(3'000'000);
  EXPECT_TRUE(r.all<GpsRawInt>().empty());
  EXPECT_FALSE(r.all<HomePosition>().empty());
}

}  // namespace
}  // namespace g2u::uav
