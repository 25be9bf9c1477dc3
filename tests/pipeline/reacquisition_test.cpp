// Re-acquisition of the wrist estimate after a gap in the glove stream (issue 10, item 1), through
// the whole Pipeline with explicit glove time: a hand rolled 25 deg (flying right), 1.5 s without
// frames while the operator levels the hand, then frames of a level hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "pipeline/pipeline_rig.hpp"
#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::Key;
using test::Rig;
using test::RigRecord;

constexpr std::uint64_t kGapStartUs = 4'000'000;  ///< last frame before the gap: 3.995 s
constexpr std::uint64_t kReturnUs = 5'500'000;    ///< first frame after it
constexpr double kGripAt = 6.0;                   ///< 0.5 s after the frames return

struct Case {
  WristFilterKind kind;
  bool frames_lost;  ///< seq keeps counting (Wi-Fi loss) or the glove stalls (seq consecutive)
};

PipelineParams params_of(WristFilterKind kind, bool reacquisition = true) {
  PipelineParams p;
  p.wrist.kind = kind;
  p.reacquisition.enabled = reacquisition;
  return p;
}

/// The scripted session of the issue: level, Reset pose at 1 s, rolled right 25 deg from 2.5 s,
/// silent 4.0-5.5 s while the hand levels (4.3-4.8 s), a level hand after; a grip at 6.0 s held
/// 1.2 s. Tremor 0.1 deg at 9-10 Hz.
void script(Rig& r) {
  const std::vector<Key> keys = {
      {0, 0, 0, 20}, {2.0, 0, 0, 20}, {2.5, 25, 0, 20}, {4.3, 25, 0, 20}, {4.8, 0, 0, 20}};
  r.truth = [keys](double t) { return test::with_tremor(test::keyframed(keys, t), t, 0.1); };
  r.fingers = [](double t, test::HandTruth& h) {
    for (int f : {1, 2})
      test::Bump{kGripAt, 0.15, 1.2, 0.15, 60.0}.add(t, h.flex_deg[f], h.flex_rate_deg_s[f]);
  };
  r.silent = [](double t) { return t >= kGapStartUs * 1e-6 && t < kReturnUs * 1e-6; };
}

/// First glove time at or after from_us from which every record up to to_us satisfies ok; 0: never.
template <class F>
std::uint64_t settled_from(const std::vector<RigRecord>& log, std::uint64_t from_us, std::uint64_t to_us,
                           F ok) {
  std::uint64_t since = 0;
  for (const RigRecord& r : log) {
    if (r.t_us < from_us || r.t_us >= to_us) continue;
    if (!ok(r))
      since = 0;
    else if (since == 0)
      since = r.t_us;
  }
  return since;
}

class GapTest : public ::testing::TestWithParam<Case> {};

TEST_P(GapTest, LevelHandAfterAGapIsFlownAtOnceAndAGripCloses) {
  const Case c = GetParam();
  Rig r(params_of(c.kind));
  script(r);
  r.gap_frames_lost = c.frames_lost;
  r.run(0, 8'000'000);

  // Before the gap the hand flies right (sanity), during it the console hovers.
  const auto at = [&r](std::uint64_t t) {
    for (const RigRecord& x : r.log) {
      if (x.t_us >= t) return x;
    }
    return r.log.back();
  };
  EXPECT_GT(at(3'900'000).command.right_m_s, 2.5);
  EXPECT_FALSE(at(4'300'000).command.motion_enabled);

  // After: the command matches the level hand (< 0.2 m/s on every axis, yaw < 1 deg/s).
  const std::uint64_t ok_from = settled_from(r.log, kReturnUs, kGripAt * 1e6, [](const RigRecord& x) {
    return std::hypot(x.command.forward_m_s, x.command.right_m_s) < 0.2 &&
           std::fabs(x.command.yaw_rate_deg_s) < 1.0;
  });
  ASSERT_NE(ok_from, 0u);
  const double ok_ms = static_cast<double>(ok_from - kReturnUs) * 1e-3;
  // Motion: disabled while re-acquiring, enabled once it ends, and re-acquiring is short.
  std::uint64_t reacq_end = 0;
  for (const RigRecord& x : r.log) {
    if (x.t_us < kReturnUs) {
      EXPECT_FALSE(x.reacquiring) << "t " << x.t_us;
      continue;
    }
    if (x.t_us == kReturnUs) {
      EXPECT_TRUE(x.reacquiring) << "the first frame after the gap re-acquires";
    }
    if (x.reacquiring) {
      EXPECT_FALSE(x.command.motion_enabled) << "t " << x.t_us;
      EXPECT_EQ(reacq_end, 0u) << "re-acquiring again at " << x.t_us;
    } else {
      if (reacq_end == 0) reacq_end = x.t_us;
      EXPECT_TRUE(x.command.motion_enabled) << "t " << x.t_us;
    }
  }
  ASSERT_NE(reacq_end, 0u);
  const double reacq_ms = static_cast<double>(reacq_end - kReturnUs) * 1e-3;
  // The estimate matches the hand from the first frame (the attitude the console would fly on).
  const RigRecord first = at(kReturnUs);
  EXPECT_LT(std::fabs(first.tilt_right_deg), 3.0);
  std::printf(
      "[ reacq    ] %s %s: command < 0.2 m/s %.0f ms after frames return, re-acquiring %.0f ms, "
      "tilt_right at the first frame %.2f deg\n",
      to_string(c.kind), c.frames_lost ? "lost frames" : "stalled glove", ok_ms, reacq_ms,
      first.tilt_right_deg);
  EXPECT_LE(ok_ms, 100.0);  // the goal (the requirement is 300 ms)
  EXPECT_LE(reacq_ms, 100.0);

  // Finger Lock follows the re-initialised attitude: the lock engaged before the gap (the hand was
  // rolled) holds off 500 ms from the end of re-acquiring (the first time the hand is known to be
  // at neutral), not from the stale attitude; the grip then closes the gripper (600 ms after the
  // fist closes) while the fist is held.
  EXPECT_TRUE(at(reacq_end + 400'000).finger_lock);
  EXPECT_FALSE(at(reacq_end + 505'000).finger_lock);
  std::uint64_t closed_at = 0;
  for (const RigRecord& x : r.log) {
    if (x.command.gripper == GripperAction::close && closed_at == 0) closed_at = x.t_us;
  }
  ASSERT_NE(closed_at, 0u) << "the grip made 0.5 s after the gap was lost";
  std::printf("[ reacq    ] gripper close %.0f ms after the grip starts (Finger Lock off at +%.0f ms)\n",
              (static_cast<double>(closed_at) - kGripAt * 1e6) * 1e-3,
              static_cast<double>(settled_from(r.log, kReturnUs, 8'000'000,
                                               [](const RigRecord& x) { return x.frame && !x.finger_lock; }) -
                                  kReturnUs) *
                  1e-3);
  EXPECT_GT(closed_at, static_cast<std::uint64_t>((kGripAt + 0.6) * 1e6));
  EXPECT_LT(closed_at, static_cast<std::uint64_t>((kGripAt + 1.0) * 1e6));
  EXPECT_EQ(r.p.reacquisition().state().gaps, 1u);
  EXPECT_EQ(r.p.reacquisition().state().disagreements, 0u);
  EXPECT_EQ(r.p.reacquisition().state().timeouts, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Reacquisition, GapTest,
    ::testing::Values(Case{WristFilterKind::robust, true}, Case{WristFilterKind::robust, false},
                      Case{WristFilterKind::madgwick, true}, Case{WristFilterKind::madgwick, false}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(to_string(i.param.kind)) + (i.param.frames_lost ? "_lost" : "_stalled");
    });

/// Appends the bytes of a value (doubles compared bit for bit).
template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

std::vector<unsigned char> bytes_of(const std::vector<RigRecord>& log) {
  std::vector<unsigned char> b;
  for (const RigRecord& x : log) {
    put(b, x.t_us), put(b, x.command.forward_m_s), put(b, x.command.right_m_s),
        put(b, x.command.yaw_rate_deg_s);
    put(b, x.command.down_m_s), put(b, x.command.motion_enabled), put(b, x.command.gripper);
    put(b, x.tilt_right_deg), put(b, x.tilt_forward_deg), put(b, x.yaw_left_deg), put(b, x.finger_lock);
    put(b, x.reacquiring);
  }
  return b;
}

TEST(Reacquisition, ShortGapChangesNothing) {
  // 20 ms and 90 ms without frames while rolled, while rolling and while level: below max_gap_ms,
  // the outputs are bit-identical to a pipeline without re-acquisition.
  for (WristFilterKind kind : {WristFilterKind::robust, WristFilterKind::madgwick}) {
    std::vector<std::vector<unsigned char>> runs;
    for (bool on : {true, false}) {
      Rig r(params_of(kind, on));
      script(r);
      r.silent = [](double t) {
        for (double t0 : {1.5, 2.2, 3.0, 6.3}) {
          if (t > t0 && t < t0 + 0.0199) return true;
          if (t > t0 + 0.2 && t < t0 + 0.2899) return true;
        }
        return false;
      };
      r.run(0, 8'000'000);
      if (on) {
        EXPECT_EQ(r.p.reacquisition().state().reinits, 0u) << to_string(kind);
        for (const RigRecord& x : r.log) ASSERT_FALSE(x.reacquiring) << x.t_us;
      }
      runs.push_back(bytes_of(r.log));
    }
    ASSERT_EQ(runs[0].size(), runs[1].size());
    EXPECT_EQ(std::memcmp(runs[0].data(), runs[1].data(), runs[0].size()), 0) << to_string(kind);
  }
}

TEST(Reacquisition, IdenticalInputsGiveBitIdenticalOutputs) {
  std::vector<std::vector<unsigned char>> runs;
  for (int i = 0; i < 2; ++i) {
    Rig r(params_of(WristFilterKind::robust));
    script(r);
    r.run(0, 8'000'000);
    runs.push_back(bytes_of(r.log));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  EXPECT_EQ(std::memcmp(runs[0].data(), runs[1].data(), runs[0].size()), 0);
}

TEST(Reacquisition, StateSavedWhileReacquiringResumesBitIdentically) {
  Rig whole(params_of(WristFilterKind::robust));
  script(whole);
  whole.run(0, kReturnUs + 20'000);
  ASSERT_TRUE(whole.p.reacquiring());
  Rig resumed(params_of(WristFilterKind::robust));
  script(resumed);
  resumed.p.set_state(whole.p.state());
  resumed.synth = whole.synth;
  resumed.tel = whole.tel;
  whole.log.clear();
  whole.run(kReturnUs + 20'000, 8'000'000);
  resumed.run(kReturnUs + 20'000, 8'000'000);
  const auto a = bytes_of(whole.log), b = bytes_of(resumed.log);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size()), 0);
}

TEST(Reacquisition, SlowGloveFramePeriodIsNoGap) {
  // A 15 Hz glove (66.7 ms between frames, above max_gap_ms): the measured rate raises the limit.
  Rig r(params_of(WristFilterKind::robust));
  script(r);
  r.silent = nullptr;
  r.dt_us = 200'000 / 3;  // 66.666 ms
  r.reset_at_s = 0.0;
  r.run(0, 4'000'000);
  EXPECT_EQ(r.p.reacquisition().state().gaps, 0u);
}

TEST(Reacquisition, HeadingReAlignmentAfterAGapIsNoYawCommand) {
  // 9-axis: during the gap the hand also turns 40 deg about the vertical. Both estimators re-align
  // the heading to the magnetometer; the reference turns with the step, so the relative yaw stays
  // what it was before the gap (0) and no yaw is commanded, then or later.
  for (WristFilterKind kind : {WristFilterKind::robust, WristFilterKind::madgwick}) {
    test::SynthNoise noise{0.2, 0.003, {}, 0.03};
    noise.wrist_mag = true;
    noise.mag_sigma_uT = 0.3;
    PipelineParams params = params_of(kind);
    params.wrist.madgwick.init_from_first_sample = true;  // magnetic heading from the start
    Rig r(params, noise);
    script(r);
    const std::vector<Key> keys = {
        {0, 0, 0, 20}, {2.0, 0, 0, 20}, {2.5, 25, 0, 20}, {4.3, 25, 0, 20}, {4.8, 0, 0, 60}};
    r.truth = [keys](double t) { return test::with_tremor(test::keyframed(keys, t), t, 0.1); };
    r.run(0, 9'000'000);
    double worst_yaw = 0.0, worst_rate = 0.0, heading_err = 0.0;
    for (const RigRecord& x : r.log) {
      if (x.t_us < kReturnUs) continue;
      if (x.frame) worst_yaw = std::fmax(worst_yaw, std::fabs(x.yaw_left_deg));
      worst_rate = std::fmax(worst_rate, std::fabs(x.command.yaw_rate_deg_s));
      if (x.frame && x.t_us > kReturnUs + 100'000)
        heading_err = std::fmax(heading_err, test::heading_error_deg(x.wrist_q, x.truth_q));
    }
    std::printf(
        "[ reacq    ] %s 9D, 40 deg turn in the gap: |yaw_left| <= %.2f deg, heading error <= %.2f deg\n",
        to_string(kind), worst_yaw, heading_err);
    EXPECT_LT(worst_yaw, 4.0) << to_string(kind);
    EXPECT_EQ(worst_rate, 0.0) << to_string(kind);
    EXPECT_LT(heading_err, 5.0) << to_string(kind) << ": the heading is magnetic again";
  }
}

}  // namespace
}  // namespace g2u
