// SessionCore (the deterministic core shared by the engine and replay): whole-pipeline runs on the
// virtual glove's datagrams are bit-identical, bounded and finite.
#include "app/session_core.hpp"

#include <cmath>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "app/glove_frames.hpp"
#include "g2u/frame_decoder.hpp"

namespace g2u::app {
namespace {

struct Output {
  std::vector<FlightCommand> commands;
  std::vector<HandPose> poses;
  std::vector<HapticCue> haptics;
};

// A flying drone whose telemetry follows the commands crudely: enough to exercise every stage.
Telemetry flying(TimeUs now_us, const FlightCommand& c) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.pos_ned_m = {0, 0, -c.altitude_target_m};
  t.vel_ned_m_s = {c.forward_m_s, c.right_m_s, c.down_m_s};
  return t;
}

// split_at: at that datagram the core's state is saved and a fresh core restored from it carries
// on, as a session that begins mid-flight and its replay do.
Output run(const std::vector<test::RecordedDatagram>& datagrams, const Config& config,
           std::size_t split_at = SIZE_MAX) {
  auto live = std::make_unique<SessionCore>(config);
  FrameDecoder decoder;
  GloveFrame frame;
  Output out;
  TimeUs next_tick = datagrams.front().now_us;
  live->on_operator({{"op", "takeoff"}, {"alt_m", 2.0}}, next_tick);
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    if (i == split_at) {
      const std::string saved = live->save_state();
      live = std::make_unique<SessionCore>(config);
      std::string why;
      EXPECT_TRUE(live->load_state(saved, &why)) << why;
    }
    SessionCore& core = *live;
    const auto& d = datagrams[i];
    if (i == 400) core.on_operator({{"op", "reset_pose"}}, d.now_us);
    EXPECT_EQ(decoder.decode(d.bytes, frame), RejectReason::none) << decoder.last_detail();
    const auto step = core.on_frame(frame, d.now_us);
    if (step.decision) out.commands.push_back(step.decision->command);
    out.poses.push_back(step.frame.pose);
    if (d.now_us >= next_tick) {  // 50 Hz control tick and telemetry, interleaved like the engine
      next_tick += 20000;
      const auto tick = core.on_tick(d.now_us);
      out.commands.push_back(tick.decision.command);
      const auto h = core.on_telemetry(flying(d.now_us, tick.decision.command));
      if (h.send) out.haptics.push_back(h.cue);
    }
  }
  return out;
}

bool same_bits(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

void expect_identical(const Output& a, const Output& b) {
  ASSERT_EQ(a.commands.size(), b.commands.size());
  ASSERT_EQ(a.haptics.size(), b.haptics.size());
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    const FlightCommand& x = a.commands[i];
    const FlightCommand& y = b.commands[i];
    ASSERT_TRUE(same_bits(&x.forward_m_s, &y.forward_m_s, sizeof(double)) &&
                same_bits(&x.right_m_s, &y.right_m_s, sizeof(double)) &&
                same_bits(&x.yaw_rate_deg_s, &y.yaw_rate_deg_s, sizeof(double)) &&
                same_bits(&x.down_m_s, &y.down_m_s, sizeof(double)) &&
                same_bits(&x.altitude_target_m, &y.altitude_target_m, sizeof(double)) &&
                x.motion_enabled == y.motion_enabled && x.gripper == y.gripper)
        << "command " << i;
  }
  for (std::size_t i = 0; i < a.haptics.size(); ++i) {
    ASSERT_TRUE(a.haptics[i].level == b.haptics[i].level &&
                same_bits(&a.haptics[i].intensity, &b.haptics[i].intensity, sizeof(double)))
        << "haptic " << i;
  }
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_TRUE(same_bits(&a.poses[i].wrist_q, &b.poses[i].wrist_q, sizeof(Quat)) &&
                a.poses[i].reference_set == b.poses[i].reference_set)
        << "pose " << i;
  }
}

TEST(SessionCore, SameInputsGiveBitIdenticalOutputs) {
  const auto datagrams = test::scenario_datagrams("flight", 30.0);
  ASSERT_GT(datagrams.size(), 5000u);
  expect_identical(run(datagrams, default_config()), run(datagrams, default_config()));
}

// Issue 10: a session boundary mid-flight changes nothing the flight depends on. The state saved
// at the boundary and restored into a fresh core (what the replay of a session that began
// mid-flight does) continues with exactly the commands of the run without the boundary.
TEST(SessionCore, SavedStateContinuesExactlyLikeTheLiveCore) {
  const auto datagrams = test::scenario_datagrams("flight", 30.0);
  const Output whole = run(datagrams, default_config());
  for (const std::size_t split :
       {std::size_t{1}, std::size_t{401}, datagrams.size() / 2, datagrams.size() - 3}) {
    SCOPED_TRACE("split at datagram " + std::to_string(split));
    expect_identical(whole, run(datagrams, default_config(), split));
  }
  // A fresh core (what a session boundary used to do) flies differently: the test can fail.
  SessionCore fresh(default_config());
  SessionCore used(default_config());
  FrameDecoder decoder;
  GloveFrame frame;
  for (std::size_t i = 0; i < 2000; ++i) {
    ASSERT_EQ(decoder.decode(datagrams[i].bytes, frame), RejectReason::none);
    used.on_frame(frame, datagrams[i].now_us);
  }
  EXPECT_NE(fresh.save_state(), used.save_state());
}

TEST(SessionCore, LoadStateRefusesForeignOrDamagedBytes) {
  SessionCore core(default_config());
  const std::string good = core.save_state();
  std::string why;
  EXPECT_FALSE(core.load_state("", &why));
  EXPECT_EQ(why, "not a saved console state");
  EXPECT_FALSE(core.load_state(good.substr(0, good.size() / 2), &why));
  EXPECT_EQ(why, "the saved state is truncated");
  std::string other = good;
  other[5] = other[5] == '9' ? '8' : '9';  // another build's version tag
  EXPECT_FALSE(core.load_state(other, &why));
  EXPECT_NE(why.find("another build"), std::string::npos) << why;
  EXPECT_TRUE(core.load_state(good, &why)) << why;
}

TEST(SessionCore, FlightScenarioCommandsMotionWithinLimits) {
  Config config = default_config();
  const auto datagrams = test::scenario_datagrams("flight", 30.0);
  const Output out = run(datagrams, config);
  std::size_t moving = 0;
  for (const FlightCommand& c : out.commands) {
    ASSERT_TRUE(std::isfinite(c.forward_m_s) && std::isfinite(c.right_m_s) && std::isfinite(c.down_m_s) &&
                std::isfinite(c.yaw_rate_deg_s));
    EXPECT_LE(std::hypot(c.forward_m_s, c.right_m_s), config.pipeline.arbiter.max_speed_m_s + 1e-9);
    EXPECT_LE(std::fabs(c.yaw_rate_deg_s), config.pipeline.arbiter.max_yaw_rate_deg_s + 1e-9);
    if (c.motion_enabled && std::hypot(c.forward_m_s, c.right_m_s) > 0.2) ++moving;
  }
  // The flight scenario tilts the hand for most of its length: the drone must be commanded to move.
  EXPECT_GT(moving, out.commands.size() / 5);
}

TEST(SessionCore, TiltForwardCommandsForwardAndRightCommandsRight) {
  const auto datagrams = test::scenario_datagrams("tilts", 40.0);
  const Output out = run(datagrams, default_config());
  double max_forward = 0.0, min_forward = 0.0, max_right = 0.0, min_right = 0.0;
  for (const FlightCommand& c : out.commands) {
    max_forward = std::max(max_forward, c.forward_m_s);
    min_forward = std::min(min_forward, c.forward_m_s);
    max_right = std::max(max_right, c.right_m_s);
    min_right = std::min(min_right, c.right_m_s);
  }
  // The tilts scenario holds forward, back, left and right tilts in turn (docs/virtual-glove.md).
  EXPECT_GT(max_forward, 1.0);
  EXPECT_LT(min_forward, -1.0);
  EXPECT_GT(max_right, 1.0);
  EXPECT_LT(min_right, -1.0);
}

TEST(SessionCore, MalformedOperatorRequestIsRefused) {
  SessionCore core(default_config());
  EXPECT_THROW(core.on_operator({{"op", "fly_away"}}, 0), std::invalid_argument);
  EXPECT_THROW(core.on_operator({{"op", "takeoff"}}, 0), std::invalid_argument);
  EXPECT_THROW(core.on_operator({{"op", "config"}, {"config", {{"mapping", {{"max_speed_m_s", -1}}}}}}, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace g2u::app

namespace g2u::app {
namespace {

// Gesture events of a whole scenario through the real pipeline (synthetic IMUs, firmware core,
// decoder, finger filter, reference pose, gestures).
std::vector<GestureKind> gestures_of(const std::string& scenario, double seconds) {
  const auto datagrams = test::scenario_datagrams(scenario, seconds);
  SessionCore core(default_config());
  FrameDecoder decoder;
  GloveFrame frame;
  std::vector<GestureKind> kinds;
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    if (i == 100) core.on_operator({{"op", "reset_pose"}}, datagrams[i].now_us);
    EXPECT_EQ(decoder.decode(datagrams[i].bytes, frame), RejectReason::none);
    for (const GestureEvent& g : core.on_frame(frame, datagrams[i].now_us).frame.gestures)
      kinds.push_back(g.kind);
  }
  return kinds;
}

TEST(SessionCoreGestures, GripScenarioClosesAndOpensTheGripperThreeTimes) {
  const std::vector<GestureKind> expected = {GestureKind::gripper_close, GestureKind::gripper_open,
                                             GestureKind::gripper_close, GestureKind::gripper_open,
                                             GestureKind::gripper_close, GestureKind::gripper_open};
  EXPECT_EQ(gestures_of("grip", 21.0), expected);
}

TEST(SessionCoreGestures, AltitudeStepsScenarioStepsUpTwiceThenDownTwice) {
  const std::vector<GestureKind> expected = {GestureKind::altitude_up, GestureKind::altitude_up,
                                             GestureKind::altitude_down, GestureKind::altitude_down};
  EXPECT_EQ(gestures_of("altitude-steps", 19.0), expected);
}

// Issue 10 (glove clock jumping back): the glove reboots mid-flight (a new glove-sim process, its
// clock and seq start over) and the operator grips 3 s later. Stages that time by the glove clock
// (gestures, Finger Lock hold-off) must not wait for the new clock to pass the old one.
TEST(SessionCoreGestures, AGloveRebootDoesNotFreezeGestures) {
  auto before = test::scenario_datagrams("still", 30.0);
  const auto after = test::scenario_datagrams("grip", 21.0, 2);
  const TimeUs shift = before.back().now_us + 200'000;  // 0.2 s of silence while it reboots
  for (auto d : after) {
    d.now_us += shift;
    before.push_back(d);
  }
  SessionCore core(default_config());
  FrameDecoder decoder;
  GloveFrame frame;
  std::vector<GestureKind> kinds;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (i == 100) core.on_operator({{"op", "reset_pose"}}, before[i].now_us);
    ASSERT_EQ(decoder.decode(before[i].bytes, frame), RejectReason::none);
    for (const GestureEvent& g : core.on_frame(frame, before[i].now_us).frame.gestures)
      kinds.push_back(g.kind);
  }
  const std::vector<GestureKind> expected = {GestureKind::gripper_close, GestureKind::gripper_open,
                                             GestureKind::gripper_close, GestureKind::gripper_open,
                                             GestureKind::gripper_close, GestureKind::gripper_open};
  EXPECT_EQ(kinds, expected);
}

TEST(SessionCoreGestures, FlightScenarioWithFingerWiggleHasNoGestures) {
  EXPECT_TRUE(gestures_of("flight", 60.0).empty());
}

// A hand held still must read still: after the Reset pose at 0.5 s, |yaw_left| stays inside the
// 8 deg yaw deadzone for 60 s, with either wrist filter. `grip` has tremor (0.05 deg at 9 Hz) and
// keeps a -1.85 deg/s wrist z bias (the firmware's boot zero-offset gives up under tremor); in
// `still` the robust estimator's first magnetometer reference is learned ~5 s after the start.
struct HoldCase {
  const char* scenario;
  WristFilterKind kind;
};

class SessionCoreHold : public ::testing::TestWithParam<HoldCase> {};

TEST_P(SessionCoreHold, YawStaysInsideTheDeadzoneFor60s) {
  const HoldCase c = GetParam();
  Config config = default_config();
  config.pipeline.wrist.kind = c.kind;
  const auto datagrams = test::scenario_datagrams(c.scenario, 60.5);
  SessionCore core(config);
  FrameDecoder decoder;
  GloveFrame frame;
  double worst_deg = 0.0;
  std::size_t locked = 0;
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    if (i == 100) core.on_operator({{"op", "reset_pose"}}, datagrams[i].now_us);
    ASSERT_EQ(decoder.decode(datagrams[i].bytes, frame), RejectReason::none);
    const HandPose p = core.on_frame(frame, datagrams[i].now_us).frame.pose;
    if (i <= 100) continue;
    worst_deg = std::max(worst_deg, std::fabs(p.yaw_left_deg));
    if (p.finger_lock) ++locked;
  }
  EXPECT_LT(worst_deg, config.pipeline.reference.deadzone_yaw_deg) << c.scenario << " " << to_string(c.kind);
  EXPECT_EQ(locked, 0u) << c.scenario << " " << to_string(c.kind);
}

INSTANTIATE_TEST_SUITE_P(StillHands, SessionCoreHold,
                         ::testing::Values(HoldCase{"still", WristFilterKind::robust},
                                           HoldCase{"still", WristFilterKind::madgwick},
                                           HoldCase{"grip", WristFilterKind::robust},
                                           HoldCase{"grip", WristFilterKind::madgwick}));

}  // namespace
}  // namespace g2u::app

namespace g2u::app {
namespace {

// What the dashboard shows as "recognising": each gesture is announced before it fires.
std::vector<std::string> announced_before_events(const std::string& scenario, double seconds) {
  const auto datagrams = test::scenario_datagrams(scenario, seconds);
  SessionCore core(default_config());
  FrameDecoder decoder;
  GloveFrame frame;
  std::vector<std::string> announced;
  std::string last;
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    if (i == 100) core.on_operator({{"op", "reset_pose"}}, datagrams[i].now_us);
    EXPECT_EQ(decoder.decode(datagrams[i].bytes, frame), RejectReason::none);
    const auto step = core.on_frame(frame, datagrams[i].now_us);
    const char* g = core.pipeline().gesture_in_progress();
    if (g != nullptr) last = g;
    if (!step.frame.gestures.empty()) {
      announced.push_back(last);
      last.clear();
    }
  }
  return announced;
}

TEST(SessionCoreGestures, EachGestureIsShownAsRecognisedBeforeItFires) {
  EXPECT_EQ(announced_before_events("grip", 21.0),
            (std::vector<std::string>{"gripper_close", "gripper_open", "gripper_close", "gripper_open",
                                      "gripper_close", "gripper_open"}));
  EXPECT_EQ(announced_before_events("altitude-steps", 19.0),
            (std::vector<std::string>{"altitude_step", "altitude_step", "altitude_step", "altitude_step"}));
}

}  // namespace
}  // namespace g2u::app
