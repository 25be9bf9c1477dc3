// SessionCore (the deterministic core shared by the engine and replay): whole-pipeline runs on the
// virtual glove's datagrams are bit-identical in every field of every output (two cores, and a
// core restored from a saved state), bounded and finite. Gestures: session_core_gestures_test.cpp.
#include "app/session_core.hpp"

#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "app/glove_frames.hpp"
#include "g2u/frame_decoder.hpp"

namespace g2u::app {
namespace {

// Everything the core emits, whole: the FrameStep of every datagram, the TickStep of every control
// tick and the HapticDecision of every telemetry message (and every command, in call order).
struct Output {
  std::vector<SessionCore::FrameStep> frames;
  std::vector<SessionCore::TickStep> ticks;
  std::vector<HapticDecision> telemetry;
  std::vector<FlightCommand> commands;  ///< frame decisions' and ticks' commands, interleaved as sent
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

// Feeds `core` the datagrams with the engine's interleaving (takeoff, a Reset pose at datagram 400,
// a 50 Hz tick and telemetry). split_at: at that datagram the core's state is saved and a fresh
// core restored from it carries on, as a session that begins mid-flight and its replay do.
Output feed(std::unique_ptr<SessionCore> core, const std::vector<test::RecordedDatagram>& datagrams,
            std::size_t split_at = SIZE_MAX) {
  const Config config = core->config();
  FrameDecoder decoder;
  GloveFrame frame;
  Output out;
  TimeUs next_tick = datagrams.front().now_us;
  core->on_operator({{"op", "takeoff"}, {"alt_m", 2.0}}, next_tick);
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    if (i == split_at) {
      const std::string saved = core->save_state();
      core = std::make_unique<SessionCore>(config);
      std::string why;
      EXPECT_TRUE(core->load_state(saved, &why)) << why;
    }
    const auto& d = datagrams[i];
    if (i == 400) core->on_operator({{"op", "reset_pose"}}, d.now_us);
    EXPECT_EQ(decoder.decode(d.bytes, frame), RejectReason::none) << decoder.last_detail();
    out.frames.push_back(core->on_frame(frame, d.now_us));
    if (out.frames.back().decision) out.commands.push_back(out.frames.back().decision->command);
    if (d.now_us >= next_tick) {  // 50 Hz control tick and telemetry, interleaved like the engine
      next_tick += 20000;
      out.ticks.push_back(core->on_tick(d.now_us));
      out.commands.push_back(out.ticks.back().decision.command);
      out.telemetry.push_back(core->on_telemetry(flying(d.now_us, out.ticks.back().decision.command)));
    }
  }
  return out;
}

Output run(const std::vector<test::RecordedDatagram>& datagrams, const Config& config,
           std::size_t split_at = SIZE_MAX) {
  return feed(std::make_unique<SessionCore>(config), datagrams, split_at);
}

// The shared comparison. Every field of every output type is walked below; a field added to one
// of them changes its size and stops the build here: compare it below, then update the size.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(SessionCore::FrameStep) == 1656 && sizeof(Pipeline::FrameOutput) == 1560);
static_assert(sizeof(SessionCore::TickStep) == 160 && sizeof(Pipeline::Decision) == 88);
static_assert(sizeof(HapticDecision) == 72 && sizeof(HapticCue) == 32 && sizeof(FlightCommand) == 56);
static_assert(sizeof(BoundsCheck) == 24);
static_assert(sizeof(SafetyAlarms) == 24 && sizeof(SeqVerdict) == 16 && sizeof(FlightIntent) == 40);
static_assert(sizeof(GloveFrame) == 560 && sizeof(ImuSample) == 80 && sizeof(HandPose) == 296);
static_assert(sizeof(FingerState) == 32 && sizeof(GestureEvents) == 72 && sizeof(GestureEvent) == 16);
#endif

// Where a field is ("frames[812].frame.pose.fingers[2].closure"), built only when it differs. It
// points at its parent: keep a named At for every level that outlives one call.
struct At {
  const char* name;
  const At* parent = nullptr;
  std::size_t index = SIZE_MAX;  ///< an element of the parent (name unused) when set
  At operator()(const char* child) const { return {child, this}; }
  At operator[](std::size_t i) const { return {"", this, i}; }
  std::string str() const {
    std::string up = parent ? parent->str() : std::string();
    if (index != SIZE_MAX) return up + "[" + std::to_string(index) + "]";
    return up.empty() ? name : up + "." + name;
  }
};

// Counts the differing fields and keeps the first. Doubles compare bit for bit (NaN equals NaN,
// -0 differs from +0), as replay does; everything else with ==.
class Diff {
 public:
  void operator()(const At& at, double a, double b) {
    if (std::memcmp(&a, &b, sizeof a) != 0) note(at, a, b);
  }
  template <class T>
  requires(std::is_integral_v<T> || std::is_enum_v<T>) void operator()(const At& at, T a, T b) {
    if (a != b) note(at, static_cast<long long>(a), static_cast<long long>(b));
  }
  void operator()(const At& at, const std::string& a, const std::string& b) {
    if (a != b) note(at, a, b);
  }
  std::size_t count() const { return count_; }
  const std::string& first() const { return first_; }

 private:
  template <class T>
  void note(const At& at, const T& a, const T& b) {
    if (count_++ > 0) return;
    std::ostringstream o;
    o.precision(17);
    o << at.str() << ": " << a << " vs " << b;
    first_ = o.str();
  }
  std::size_t count_ = 0;
  std::string first_;
};

void same(Diff& d, const At& at, const Vec3& a, const Vec3& b) {
  d(at("x"), a.x, b.x), d(at("y"), a.y, b.y), d(at("z"), a.z, b.z);
}
void same(Diff& d, const At& at, const Quat& a, const Quat& b) {
  d(at("w"), a.w, b.w), d(at("x"), a.x, b.x), d(at("y"), a.y, b.y), d(at("z"), a.z, b.z);
}
void same(Diff& d, const At& at, const GloveFrame& a, const GloveFrame& b) {
  d(at("glove_id"), a.glove_id, b.glove_id), d(at("seq"), a.seq, b.seq), d(at("t_us"), a.t_us, b.t_us);
  const At imus = at("imu");
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    const At imu = imus[i];
    same(d, imu("acc_g"), a.imu[i].acc_g, b.imu[i].acc_g);
    same(d, imu("gyr_deg_s"), a.imu[i].gyr_deg_s, b.imu[i].gyr_deg_s);
    same(d, imu("mag_uT"), a.imu[i].mag_uT, b.imu[i].mag_uT);
    d(imu("has_mag"), a.imu[i].has_mag, b.imu[i].has_mag);
  }
  d(at("present_mask"), a.present_mask, b.present_mask), d(at("bat_v"), a.bat_v, b.bat_v);
  d(at("btn"), a.btn, b.btn);
  d(at("boot"), a.boot, b.boot);
  d(at("has_boot"), a.has_boot, b.has_boot);
}
void same(Diff& d, const At& at, const HandPose& a, const HandPose& b) {
  d(at("t_us"), a.t_us, b.t_us);
  same(d, at("wrist_q"), a.wrist_q, b.wrist_q), same(d, at("wrist_rel_q"), a.wrist_rel_q, b.wrist_rel_q);
  d(at("reference_set"), a.reference_set, b.reference_set);
  d(at("tilt_forward_deg"), a.tilt_forward_deg, b.tilt_forward_deg);
  d(at("tilt_right_deg"), a.tilt_right_deg, b.tilt_right_deg);
  d(at("yaw_left_deg"), a.yaw_left_deg, b.yaw_left_deg);
  same(d, at("wrist_rate_deg_s"), a.wrist_rate_deg_s, b.wrist_rate_deg_s);
  const At fingers = at("fingers");
  for (std::size_t i = 0; i < a.fingers.size(); ++i) {
    const At f = fingers[i];
    const FingerState &x = a.fingers[i], &y = b.fingers[i];
    d(f("present"), x.present, y.present), d(f("flex_deg"), x.flex_deg, y.flex_deg);
    d(f("flex_rate_deg_s"), x.flex_rate_deg_s, y.flex_rate_deg_s), d(f("closure"), x.closure, y.closure);
  }
  d(at("quasi_static"), a.quasi_static, b.quasi_static), d(at("finger_lock"), a.finger_lock, b.finger_lock);
}
void same(Diff& d, const At& at, const Pipeline::FrameOutput& a, const Pipeline::FrameOutput& b) {
  d(at("used"), a.used, b.used);
  const At seq = at("seq");
  d(seq("cls"), a.seq.cls, b.seq.cls), d(seq("accept"), a.seq.accept, b.seq.accept);
  d(seq("time_restart"), a.seq.time_restart, b.seq.time_restart);
  d(seq("lost"), a.seq.lost, b.seq.lost), d(seq("dt_us"), a.seq.dt_us, b.seq.dt_us);
  same(d, at("filtered"), a.filtered, b.filtered), same(d, at("calibrated"), a.calibrated, b.calibrated);
  same(d, at("pose"), a.pose, b.pose);
  const At gestures = at("gestures"), items = gestures("items");
  d(gestures("count"), a.gestures.count, b.gestures.count);
  for (std::size_t i = 0; i < a.gestures.items.size(); ++i) {
    const At g = items[i];
    d(g("kind"), a.gestures.items[i].kind, b.gestures.items[i].kind);
    d(g("t_us"), a.gestures.items[i].t_us, b.gestures.items[i].t_us);
  }
  const At in = at("intent");
  d(in("forward_m_s"), a.intent.forward_m_s, b.intent.forward_m_s);
  d(in("right_m_s"), a.intent.right_m_s, b.intent.right_m_s);
  d(in("yaw_rate_deg_s"), a.intent.yaw_rate_deg_s, b.intent.yaw_rate_deg_s);
  d(in("altitude_step_m"), a.intent.altitude_step_m, b.intent.altitude_step_m);
  d(in("gripper"), a.intent.gripper, b.intent.gripper);
  d(in("motion_requested"), a.intent.motion_requested, b.intent.motion_requested);
  d(at("reacquiring"), a.reacquiring, b.reacquiring);
}
void same(Diff& d, const At& at, const FlightCommand& a, const FlightCommand& b) {
  d(at("now_us"), a.now_us, b.now_us), d(at("forward_m_s"), a.forward_m_s, b.forward_m_s);
  d(at("right_m_s"), a.right_m_s, b.right_m_s), d(at("down_m_s"), a.down_m_s, b.down_m_s);
  d(at("yaw_rate_deg_s"), a.yaw_rate_deg_s, b.yaw_rate_deg_s);
  d(at("altitude_target_m"), a.altitude_target_m, b.altitude_target_m);
  d(at("gripper"), a.gripper, b.gripper), d(at("motion_enabled"), a.motion_enabled, b.motion_enabled);
  d(at("glove_fresh"), a.glove_fresh, b.glove_fresh);
}
void same(Diff& d, const At& at, const Pipeline::Decision& a, const Pipeline::Decision& b) {
  same(d, at("command"), a.command, b.command);
  const At al = at("alarms");
  const SafetyAlarms &x = a.alarms, &y = b.alarms;
  d(al("glove_stale"), x.glove_stale, y.glove_stale), d(al("glove_gap"), x.glove_gap, y.glove_gap);
  d(al("gap_scale"), x.gap_scale, y.gap_scale);
  d(al("stale_action_requested"), x.stale_action_requested, y.stale_action_requested);
  d(al("stale_action_edge"), x.stale_action_edge, y.stale_action_edge);
  d(al("stale_action"), x.stale_action, y.stale_action),
      d(al("uav_link_lost"), x.uav_link_lost, y.uav_link_lost);
  d(al("limited"), x.limited, y.limited), d(al("rejected_input"), x.rejected_input, y.rejected_input);
  d(at("hold_latched"), a.hold_latched, b.hold_latched), d(at("reacquiring"), a.reacquiring, b.reacquiring);
}
void same(Diff& d, const At& at, const HapticDecision& a, const HapticDecision& b) {
  const At cue = at("cue");
  d(cue("level"), a.cue.level, b.cue.level), d(cue("intensity"), a.cue.intensity, b.cue.intensity);
  d(cue("pattern"), a.cue.pattern, b.cue.pattern), d(cue("period_ms"), a.cue.period_ms, b.cue.period_ms);
  d(cue("ttl_ms"), a.cue.ttl_ms, b.cue.ttl_ms);
  d(at("send"), a.send, b.send), d(at("speed_level"), a.speed_level, b.speed_level);
  d(at("link_lost"), a.link_lost, b.link_lost);
  const At bounds = at("bounds");
  d(bounds("state"), a.bounds.state, b.bounds.state),
      d(bounds("distance_m"), a.bounds.distance_m, b.bounds.distance_m);
  d(bounds("side"), std::string(a.bounds.side), std::string(b.bounds.side));
}

// Fails on any difference: the number of outputs of each kind, then every field of every one.
void expect_identical(const Output& a, const Output& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  ASSERT_EQ(a.commands.size(), b.commands.size());
  Diff d;
  const At frames{"frames"}, ticks{"ticks"}, telemetry{"telemetry"}, commands{"commands"};
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const At at = frames[i];
    same(d, at("frame"), a.frames[i].frame, b.frames[i].frame);
    d(at("decision")("has_value"), a.frames[i].decision.has_value(), b.frames[i].decision.has_value());
    if (a.frames[i].decision && b.frames[i].decision)
      same(d, at("decision"), *a.frames[i].decision, *b.frames[i].decision);
  }
  for (std::size_t i = 0; i < a.ticks.size(); ++i) {
    const At at = ticks[i];
    same(d, at("decision"), a.ticks[i].decision, b.ticks[i].decision);
    same(d, at("haptic"), a.ticks[i].haptic, b.ticks[i].haptic);
  }
  for (std::size_t i = 0; i < a.telemetry.size(); ++i) same(d, telemetry[i], a.telemetry[i], b.telemetry[i]);
  for (std::size_t i = 0; i < a.commands.size(); ++i) same(d, commands[i], a.commands[i], b.commands[i]);
  EXPECT_EQ(d.count(), 0u) << "first difference: " << d.first();
}

// Two independent cores (each with its own decoder) fed the same inputs emit the same outputs,
// every field bit for bit.
TEST(SessionCore, SameInputsGiveBitIdenticalOutputs) {
  const auto datagrams = test::scenario_datagrams("flight", 30.0);
  ASSERT_GT(datagrams.size(), 5000u);
  auto first = std::make_unique<SessionCore>(default_config());
  auto second = std::make_unique<SessionCore>(default_config());
  const Output a = feed(std::move(first), datagrams);
  const Output b = feed(std::move(second), datagrams);
  ASSERT_GT(a.ticks.size(), 1000u);
  expect_identical(a, b);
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
