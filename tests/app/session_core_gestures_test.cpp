// SessionCore's gestures and still hands on the virtual glove's datagrams: the shipped scenarios
// give exactly their gestures (also across a glove reboot), each announced before it fires, and a
// still hand reads still for a minute with either wrist filter.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/glove_frames.hpp"
#include "app/session_core.hpp"
#include "g2u/frame_decoder.hpp"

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
