// Re-acquisition without a gap (the accelerometer persistently disagrees with a quiet hand's
// estimate) and no false re-acquisition on flying-like motion with tremor, through the Pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pipeline/pipeline_rig.hpp"
#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::Key;
using test::Rig;
using test::RigRecord;

PipelineParams params_of(WristFilterKind kind, bool reacquisition = true, bool mag = true) {
  PipelineParams p;
  p.wrist.kind = kind;
  p.wrist.use_mag = mag;
  p.reacquisition.enabled = reacquisition;
  return p;
}

/// Worst inclination error of the estimate over [from_s, to_s), deg.
double worst_inclination(const std::vector<RigRecord>& log, double from_s, double to_s) {
  double worst = 0.0;
  for (const RigRecord& x : log) {
    const double t = static_cast<double>(x.t_us) * 1e-6;
    if (x.frame && t >= from_s && t < to_s)
      worst = std::fmax(worst, test::inclination_error_deg(x.wrist_q, x.truth_q));
  }
  return worst;
}

TEST(Reacquisition, GyroGlitchOnAStillHandReinitialisesWithoutAGap) {
  // The wrist gyro reads +60 deg/s about x for 0.4 s (a glitch) while the level hand is still:
  // the estimate rolls ~24 deg. Once the gyro is quiet the accelerometer disagrees, and the
  // estimate is re-initialised from it: no gap involved.
  for (WristFilterKind kind : {WristFilterKind::robust, WristFilterKind::madgwick}) {
    std::vector<double> late;
    for (bool on : {true, false}) {
      Rig r(params_of(kind, on));
      r.truth = [](double t) { return test::with_tremor(from_euler({0.0, 0.0, 0.3}), t, 0.1); };
      r.tamper = [](double t, GloveFrame& f) {
        if (t >= 3.0 && t < 3.4) f.imu[0].gyr_deg_s.x += 60.0;
      };
      r.run(0, 5'000'000);
      const auto& st = r.p.reacquisition().state();
      if (on) {
        EXPECT_EQ(st.gaps, 0u) << to_string(kind);
        EXPECT_GE(st.disagreements, 1u) << to_string(kind);
        EXPECT_EQ(st.timeouts, 0u) << to_string(kind);
        // Re-acquiring (no motion) starts after the glitch and ends within a few blocks.
        std::uint64_t first = 0, last = 0;
        for (const RigRecord& x : r.log) {
          if (!x.reacquiring) continue;
          if (first == 0) first = x.t_us;
          last = x.t_us;
          EXPECT_FALSE(x.command.motion_enabled);
        }
        ASSERT_NE(first, 0u);
        std::printf(
            "[ reacq    ] %s gyro glitch: re-acquiring %.3f..%.3f s, worst tilt error after 4.0 s %.2f deg\n",
            to_string(kind), static_cast<double>(first) * 1e-6, static_cast<double>(last) * 1e-6,
            worst_inclination(r.log, 4.0, 5.0));
        EXPECT_GT(first, 3'400'000u);
        EXPECT_LT(first, 3'900'000u);
        EXPECT_LT(last - first, 200'000u);
        EXPECT_FALSE(r.log.back().reacquiring);
        EXPECT_TRUE(r.log.back().command.motion_enabled);
      }
      late.push_back(worst_inclination(r.log, 4.0, 5.0));
    }
    EXPECT_LT(late[0], 2.5) << to_string(kind);   // re-acquired
    EXPECT_GT(late[1], 10.0) << to_string(kind);  // without: still rolled 0.6 s after the glitch
  }
}

TEST(Reacquisition, MadgwickStartedTiltedConvergesAtOnce) {
  // Madgwick starts at identity like the report; a hand held rolled 20 deg from power-up is
  // re-initialised from the accelerometer within ~0.2 s instead of converging at beta (~4 s).
  Rig r(params_of(WristFilterKind::madgwick));
  r.truth = [](double t) { return test::with_tremor(from_euler({20.0 * kDegToRad, 0.0, 0.0}), t, 0.1); };
  r.reset_at_s = 2.0;
  r.run(0, 2'000'000);
  EXPECT_GE(r.p.reacquisition().state().disagreements, 1u);
  double converged = 0.0;  // from then on within 2.5 deg
  for (const RigRecord& x : r.log) {
    if (x.frame && test::inclination_error_deg(x.wrist_q, x.truth_q) >= 2.5)
      converged = static_cast<double>(x.t_us) * 1e-6;
  }
  std::printf("[ reacq    ] madgwick started rolled 20 deg: within 2.5 deg from %.3f s\n", converged);
  EXPECT_LT(converged, 0.3);
  EXPECT_LT(worst_inclination(r.log, 0.3, 2.0), 2.5);
}

/// The virtual glove's `tilts` scenario (each tilt 30 deg in 0.8 s, held 3 s) and `flight`
/// (sustained banked attitudes), keyframed the same way, with tremor and the wrist IMU's
/// linear acceleration 8 cm from the wrist joint.
std::vector<Key> tilts() {
  return {{0, 0, 0, 0},      {3, 0, 0, 0},      {3.8, 0, 30, 0},   {6.8, 0, 30, 0},   {7.6, 0, 0, 0},
          {9, 0, 0, 0},      {9.8, 0, -30, 0},  {12.8, 0, -30, 0}, {13.6, 0, 0, 0},   {15, 0, 0, 0},
          {15.8, -30, 0, 0}, {18.8, -30, 0, 0}, {19.6, 0, 0, 0},   {21, 0, 0, 0},     {21.8, 30, 0, 0},
          {24.8, 30, 0, 0},  {25.6, 0, 0, 0},   {27, 0, 0, 0},     {28, 0, 0, 45},    {31, 0, 0, 45},
          {32, 0, 0, 0},     {33.5, 0, 0, 0},   {34.5, 0, 0, -45}, {37.5, 0, 0, -45}, {38.5, 0, 0, 0},
          {41, 0, 0, 0}};
}
std::vector<Key> flight() {
  return {{0, 0, 0, 0},      {3, 0, 0, 0},      {4.5, 0, 20, 0},   {12, 0, 22, 0}, {14, 15, 18, 0},
          {20, 18, 15, 20},  {22, -12, 10, 40}, {28, -15, 12, 10}, {30, 0, 0, 0},  {33, 0, 0, 0},
          {34.5, 0, -18, 0}, {40, 0, -18, 0},   {41.5, 0, 0, 35},  {46, 0, 0, 35}, {47.5, 0, 0, -20},
          {52, 0, 0, -20},   {53.5, 0, 0, 0},   {60, 0, 0, 0}};
}

TEST(Reacquisition, NoFalseReacquisitionOnTiltsAndFlightWithTremor) {
  struct Run {
    const char* name;
    std::vector<Key> keys;
    double tremor_deg;
  };
  for (const Run& run :
       {Run{"tilts", tilts(), 0.05}, Run{"tilts", tilts(), 0.2}, Run{"flight", flight(), 0.15}}) {
    for (WristFilterKind kind : {WristFilterKind::robust, WristFilterKind::madgwick}) {
      for (bool mag : {false, true}) {
        test::SynthNoise noise{0.2, 0.003, {}, 0.03};
        noise.gyro_bias_deg_s[0] = {0.4, -0.3, 0.6};  // left by the firmware's boot zero-offset
        noise.wrist_mag = mag;
        noise.mag_sigma_uT = 0.4;
        PipelineParams params = params_of(kind, true, mag);
        params.wrist.madgwick.init_from_first_sample = true;
        Rig r(params, noise);
        const std::vector<Key> keys = run.keys;
        const double amp = run.tremor_deg;
        r.truth = [keys, amp](double t) { return test::with_tremor(test::keyframed(keys, t), t, amp); };
        r.fingers = [](double t, test::HandTruth& h) {  // finger wiggle in the open range
          for (int f : {1, 2}) h.flex_deg[f] = 12.0 + 4.0 * std::sin(2.0 * kPi * 0.6 * t + f);
        };
        const auto end_us = static_cast<std::uint64_t>(keys.back().t_s * 1e6);
        r.run(0, end_us);
        const auto& st = r.p.reacquisition().state();
        std::size_t reacq_records = 0;
        for (const RigRecord& x : r.log) reacq_records += x.reacquiring ? 1 : 0;
        EXPECT_EQ(st.reinits, 0u) << run.name << " tremor " << amp << " " << to_string(kind)
                                  << (mag ? " 9D" : " 6D");
        EXPECT_EQ(reacq_records, 0u);
      }
    }
  }
}

}  // namespace
}  // namespace g2u
