// The hand half of the pipeline end to end (finger filter -> reference pose -> gestures -> control
// mapping -> safety arbiter -> haptic policy) on a scripted session: deterministic, replayable.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "g2u/control_mapping.hpp"
#include "g2u/finger_filter.hpp"
#include "g2u/gestures.hpp"
#include "g2u/haptic_policy.hpp"
#include "g2u/reference_pose.hpp"
#include "g2u/safety_arbiter.hpp"
#include "pipeline/hand_synth.hpp"

namespace g2u {
namespace {

constexpr std::uint64_t kDtUs = 10'000;
constexpr std::uint64_t kEndUs = 16'000'000;

/// Raised-cosine bump: 0 before t0, up over rise_s, held hold_s, down over fall_s; value and rate.
struct Bump {
  double t0, rise, hold, fall, amp;
};
void bump(const Bump& b, double t, double& v, double& rate) {
  const double t1 = b.t0 + b.rise, t2 = t1 + b.hold, t3 = t2 + b.fall;
  if (t <= b.t0 || t >= t3) return;
  if (t < t1) {
    const double u = (t - b.t0) / b.rise;
    v += b.amp * (0.5 - 0.5 * std::cos(kPi * u));
    rate += b.amp * 0.5 * kPi * std::sin(kPi * u) / b.rise;
  } else if (t <= t2) {
    v += b.amp;
  } else {
    const double u = (t - t2) / b.fall;
    v += b.amp * (0.5 + 0.5 * std::cos(kPi * u));
    rate -= b.amp * 0.5 * kPi * std::sin(kPi * u) / b.fall;
  }
}

test::HandTruth truth_at(double t) {
  test::HandTruth h;
  double pitch = 0, roll = 0, yaw = 0, r = 0;
  bump({2.0, 0.5, 1.5, 0.5, 20.0}, t, pitch, r);  // fingertips down: forward
  bump({11.0, 0.5, 1.0, 0.5, 25.0}, t, roll, r);  // right side down: right
  bump({13.5, 0.5, 1.0, 0.5, 30.0}, t, yaw, r);   // counter-clockwise: yaw left
  h.wrist_q = from_euler({roll * kDegToRad, pitch * kDegToRad, (yaw + 35.0) * kDegToRad});
  for (int f : {1, 2}) {
    double flex = 5.0, rate = 0.0;
    bump({6.0, 0.06, 0.1, 0.06, 55.0}, t, flex, rate);  // a flick: altitude up
    bump({8.0, 0.15, 1.5, 0.15, 60.0}, t, flex, rate);  // a grip: gripper close, then open
    h.flex_deg[f] = flex;
    h.flex_rate_deg_s[f] = rate;
  }
  return h;
}

/// Appends the bytes of a value (doubles compared bit for bit).
template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

struct Chain {
  FingerFilter ff;
  ReferencePose rp;
  Gestures gs;
  ControlMapping cm;
  SafetyArbiter sa;
  HapticPolicy hp;
  test::GloveSynth synth{99, test::SynthNoise{0.4, 0.01, {}, 0.03}};
  Telemetry tel;
  SafetyInput last;
  // What happened, for the plausibility checks.
  std::vector<GestureKind> gestures;
  double max_forward = 0, max_right = 0, min_yaw_rate = 0, max_climb = 0;
  int max_haptic = 0;

  Chain() {
    tel.link_ok = true;
    tel.armed = true;
    tel.landed = LandedState::in_air;
    tel.pos_ned_m = {0, 0, -2.0};
  }

  void step(std::uint64_t t, std::vector<unsigned char>& log) {
    const double ts = static_cast<double>(t) * 1e-6;
    const test::HandTruth h = truth_at(ts);
    GloveFrame frame = synth.frame(t, h, test::kIndexMiddle);
    frame.btn = (ts >= 1.0 && ts < 1.2) ? 1u : 0u;  // Reset pose button pressed at 1 s
    ReferencePoseInput in;
    in.t_us = t;
    in.wrist_q = h.wrist_q;
    in.wrist_rate_deg_s = frame.imu[0].gyr_deg_s;
    in.btn = frame.btn;
    in.fingers = ff.update(frame);
    in.motion_requested = last.intent.motion_requested;
    const HandPose pose = rp.update(in);
    const GestureEvents ev = gs.update(pose);
    for (const GestureEvent& e : ev) gestures.push_back(e.kind);
    last.has_intent = true;
    last.intent = cm.update(pose, ev);
    last.glove_t_us = t;
    last.frame_now_us = static_cast<TimeUs>(t) + 3000;  // received 3 ms after the glove stamp
    last.reference_set = pose.reference_set;
    const TimeUs now = static_cast<TimeUs>(t) + 4000;
    tel.now_us = now;
    const SafetyOutput out = sa.update(last, tel, now);
    const HapticDecision hd = hp.update(tel, now);
    // A toy vehicle following the command exactly (deterministic).
    tel.vel_ned_m_s = {out.command.forward_m_s, out.command.right_m_s, out.command.down_m_s};
    tel.pos_ned_m = tel.pos_ned_m + tel.vel_ned_m_s * (static_cast<double>(kDtUs) * 1e-6);

    max_forward = std::fmax(max_forward, out.command.forward_m_s);
    max_right = std::fmax(max_right, out.command.right_m_s);
    min_yaw_rate = std::fmin(min_yaw_rate, out.command.yaw_rate_deg_s);
    max_climb = std::fmax(max_climb, -out.command.down_m_s);
    max_haptic = std::max(max_haptic, hd.cue.level);
    for (const FingerState& f : pose.fingers) put(log, f.flex_deg), put(log, f.closure);
    put(log, pose.tilt_forward_deg), put(log, pose.tilt_right_deg), put(log, pose.yaw_left_deg);
    put(log, pose.finger_lock), put(log, ev.count);
    put(log, out.command.forward_m_s), put(log, out.command.right_m_s), put(log, out.command.down_m_s);
    put(log, out.command.yaw_rate_deg_s), put(log, out.command.altitude_target_m),
        put(log, out.command.gripper);
    put(log, hd.cue.level), put(log, hd.cue.intensity), put(log, hd.send);
  }
};

std::vector<unsigned char> run_session(std::uint64_t from_us, std::uint64_t to_us, Chain& c) {
  std::vector<unsigned char> log;
  for (std::uint64_t t = from_us; t < to_us; t += kDtUs) c.step(t, log);
  return log;
}

TEST(HandChain, ScriptedSessionDoesWhatTheHandSays) {
  Chain c;
  run_session(0, kEndUs, c);
  const std::vector<GestureKind> expected = {GestureKind::altitude_up, GestureKind::gripper_close,
                                             GestureKind::gripper_open};
  EXPECT_EQ(c.gestures, expected);
  // Expected peaks from the default shaping (deadzone, full scale, expo 0.3); Zero-back may move the
  // reference by a fraction of a degree while a tilt starts slowly, hence the tolerances.
  const auto shaped = [](double deg, double dz, double fs) {
    const double u = (deg - dz) / (fs - dz);
    return 0.7 * u + 0.3 * u * u * u;
  };
  EXPECT_NEAR(c.max_forward, 4.0 * shaped(20, 5, 30), 0.03);    // 20 deg forward tilt
  EXPECT_NEAR(c.max_right, 4.0 * shaped(25, 5, 30), 0.03);      // 25 deg right tilt
  EXPECT_NEAR(c.min_yaw_rate, -45.0 * shaped(30, 8, 45), 0.2);  // counter-clockwise -> yaw left
  EXPECT_NEAR(c.max_climb, 0.5, 0.02);                          // the altitude step of 0.5 m
  EXPECT_EQ(c.max_haptic, 2);  // 1.94 m/s forward passes 1.5, 2.85 m/s right passes 2.5
  EXPECT_NEAR(c.tel.altitude_m(), 2.5, 0.05);
}

TEST(HandChain, IdenticalInputsGiveBitIdenticalOutputs) {
  Chain a, b;
  const auto la = run_session(0, kEndUs, a);
  const auto lb = run_session(0, kEndUs, b);
  ASSERT_EQ(la.size(), lb.size());
  EXPECT_EQ(std::memcmp(la.data(), lb.data(), la.size()), 0);
}

TEST(HandChain, StateSnapshotResumesBitIdentically) {
  Chain whole;
  run_session(0, 7'000'000, whole);
  Chain resumed;  // same inputs from 7 s on: copy every stage's state (and the synthetic glove)
  resumed.ff.set_state(whole.ff.state());
  resumed.rp.set_state(whole.rp.state());
  resumed.gs.set_state(whole.gs.state());
  resumed.cm.set_state(whole.cm.state());
  resumed.sa.set_state(whole.sa.state());
  resumed.hp.set_state(whole.hp.state());
  resumed.synth = whole.synth;
  resumed.tel = whole.tel;
  resumed.last = whole.last;
  const auto tail_whole = run_session(7'000'000, kEndUs, whole);
  const auto tail_resumed = run_session(7'000'000, kEndUs, resumed);
  ASSERT_EQ(tail_whole.size(), tail_resumed.size());
  EXPECT_EQ(std::memcmp(tail_whole.data(), tail_resumed.data(), tail_whole.size()), 0);
  // A fresh chain started at 7 s (no state) differs: the state is what carries the session.
  Chain cold;
  cold.synth = whole.synth;
  const auto tail_cold = run_session(7'000'000, kEndUs, cold);
  EXPECT_NE(std::memcmp(tail_whole.data(), tail_cold.data(), std::min(tail_whole.size(), tail_cold.size())),
            0);
}

}  // namespace
}  // namespace g2u
