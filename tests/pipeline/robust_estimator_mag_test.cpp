// Tests of the robust estimator's magnetometer and heading: disturbances rejected and reported,
// a new consistent field, the magnetometer stopping or slower, heading alignment and steps, the
// vertical gyro bias from the heading correction.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "g2u/robust_estimator.hpp"
#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::heading_error_deg;
using test::inclination_error_deg;
using test::synthesize;
using test::SynthSpec;
using test::total_error_deg;

TEST(RobustEstimator, MagneticDisturbanceIsRejectedAndHeadingHeld) {
  // A magnet near the sensor from 40 s to 70 s (fixed in the sensor frame, like trial 32).
  struct Case {
    const char* name;
    Vec3 hard_iron_uT;
    double max_heading_error_deg;
  };
  // Offsets below ~25 uT (half the earth field) are only partly detected: see docs/estimators.md.
  const Case cases[] = {{"strong magnet", {60.0, -30.0, 20.0}, 1.0},
                        {"moderate magnet", {25.0, 15.0, 10.0}, 5.0}};
  for (const auto& c : cases) {
    SynthSpec sp;
    sp.rate_hz = 100.0;
    sp.duration_s = 100.0;
    sp.omega_deg_s = [](double t) { return t > 20.0 ? test::wobble(80.0)(t) : Vec3{}; };
    const Vec3 h = c.hard_iron_uT;
    sp.mag_extra_uT = [h](double t, Quat) { return (t > 40.0 && t < 70.0) ? h : Vec3{}; };
    const auto v = synthesize(sp);
    RobustEstimator f;
    RobustEstimatorParams p_naive;
    p_naive.mag_disturbance_rejection = false;
    RobustEstimator naive(p_naive);
    double worst = 0.0, worst_naive = 0.0;
    bool saw_disturbed = false;
    for (const auto& s : v) {
      f.update(s.s, 0.01);
      naive.update(s.s, 0.01);
      saw_disturbed = saw_disturbed || f.mag_status() == MagStatus::disturbed;
      if (s.t_s > 20.0) {
        worst = std::max(worst, heading_error_deg(f.orientation(), s.truth));
        worst_naive = std::max(worst_naive, heading_error_deg(naive.orientation(), s.truth));
      }
    }
    EXPECT_TRUE(saw_disturbed) << c.name;
    EXPECT_LT(worst, c.max_heading_error_deg) << c.name;
    EXPECT_GT(worst_naive, 3.0 * worst) << c.name;
    EXPECT_EQ(f.mag_status(), MagStatus::ok) << c.name;  // back after the magnet left
  }
}

TEST(RobustEstimator, LongDisturbanceIsReportedUnusableAndRuns6D) {
  SynthSpec sp;
  sp.rate_hz = 50.0;
  sp.duration_s = 120.0;
  sp.omega_deg_s = [](double t) { return t > 10.0 ? test::wobble(60.0)(t) : Vec3{}; };
  sp.mag_extra_uT = [](double t, Quat) { return t > 20.0 ? Vec3{50.0, 10.0, -20.0} : Vec3{}; };
  const auto v = synthesize(sp);
  RobustEstimator f;
  double worst = 0.0;
  for (const auto& s : v) {
    f.update(s.s, 0.02);
    worst = std::max(worst, total_error_deg(f.orientation(), s.truth));
  }
  EXPECT_EQ(f.mag_status(), MagStatus::unusable);
  EXPECT_LT(worst, 1.0);
}

TEST(RobustEstimator, NewConsistentFieldBecomesTheReference) {
  // The earth field changes for good (another room): consistent while turning -> adopted.
  SynthSpec sp;
  sp.rate_hz = 50.0;
  sp.duration_s = 80.0;
  sp.omega_deg_s = [](double t) { return t > 10.0 ? test::wobble(60.0)(t) : Vec3{}; };
  sp.mag_extra_uT = [](double t, Quat q) {
    return t > 20.0 ? rotate(conj(q), Vec3{0.0, 0.0, -15.0}) : Vec3{};  // stronger, steeper field
  };
  const auto v = synthesize(sp);
  RobustEstimator f;
  for (const auto& s : v) f.update(s.s, 0.02);
  EXPECT_EQ(f.mag_status(), MagStatus::ok);
  EXPECT_NEAR(f.state().mag_ref_norm_uT, std::hypot(20.0, 55.0), 1.0);
}

TEST(RobustEstimator, MagnetometerStoppingAndSixAxisMode) {
  SynthSpec sp;
  sp.duration_s = 60.0;
  sp.omega_deg_s = [](double t) { return t > 10.0 ? test::wobble(50.0)(t) : Vec3{}; };
  auto v = synthesize(sp);
  for (std::size_t i = v.size() / 2; i < v.size(); ++i) v[i].s.has_mag = false;
  RobustEstimator f;
  Quat prev;
  double max_step = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Quat q = f.update(v[i].s, 0.01);
    if (i > 1500) max_step = std::max(max_step, total_error_deg(q, prev));
    worst = i > 1500 ? std::max(worst, total_error_deg(q, v[i].truth)) : worst;
    prev = q;
  }
  EXPECT_EQ(f.mag_status(), MagStatus::absent);
  EXPECT_LT(max_step, 0.8);  // no jump when the magnetometer stops (max true step ~0.6 deg)
  EXPECT_LT(worst, 0.5);
  // use_mag = false ignores a wildly wrong magnetometer entirely.
  RobustEstimatorParams p6;
  p6.use_mag = false;
  RobustEstimator a(p6), b(p6);
  for (const auto& s : v) {
    ImuSample bad = s.s;
    bad.mag_uT = {1000.0, -500.0, 3.0};
    bad.has_mag = true;
    ASSERT_EQ(a.update(s.s, 0.01), b.update(bad, 0.01));
  }
}

TEST(RobustEstimator, SlowerMagnetometerKeepsItsTimeConstants) {
  // A magnetometer on every n-th sample (the GY-91's AK8963 runs at <= 100 Hz): reference learning
  // (5 s) and the heading correction (9 s) run on time, not on magnetometer sample counts.
  for (int every : {1, 4, 10}) {
    SynthSpec sp;
    sp.rate_hz = 200.0;
    sp.duration_s = 40.0;
    auto v = synthesize(sp);
    for (std::size_t i = 0; i < v.size(); ++i) v[i].s.has_mag = (i % static_cast<std::size_t>(every)) == 0;
    RobustEstimator f;
    MagStatus at_4s = MagStatus::absent, at_6s = MagStatus::absent;
    for (std::size_t i = 0; i < v.size(); ++i) {
      f.update(v[i].s, 0.005);
      if (v[i].s.has_mag && v[i].t_s < 4.5) at_4s = f.mag_status();
      if (v[i].s.has_mag && v[i].t_s < 6.0) at_6s = f.mag_status();
      if (i == 2000) {  // t = 10 s: turn the heading estimate 20 deg away; it must come back at 9 s
        RobustEstimatorState st = f.state();
        st.delta_rad += 20.0 * kDegToRad;
        f.set_state(st);
      }
    }
    EXPECT_EQ(at_4s, MagStatus::learning) << every;
    EXPECT_EQ(at_6s, MagStatus::ok) << every;
    // 30 s after the kick = 3.3 tau: 20 deg * exp(-30/9) = 0.7 deg left, whatever the mag rate.
    EXPECT_NEAR(heading_error_deg(f.orientation(), v.back().truth), 20.0 * std::exp(-30.0 / 9.0), 0.3)
        << every;
  }
}

TEST(RobustEstimator, HeadingIsAlignedFromTheFirstSampleWithoutALaterJump) {
  // The first magnetometer sample aligns the heading at once; learning the reference (5 s) then
  // changes nothing: no step between outputs, and no heading re-alignment is reported.
  for (double yaw : {0.0, 2.0, -2.9}) {
    SynthSpec sp;
    sp.rate_hz = 100.0;
    sp.duration_s = 12.0;
    sp.q0 = from_euler({0.2, -0.1, yaw});
    const auto v = synthesize(sp);
    RobustEstimator f;
    Quat prev = f.update(v[0].s, 0.01);
    EXPECT_LT(heading_error_deg(prev, v[0].truth), 0.01) << yaw;
    double max_step = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      const Quat q = f.update(v[i].s, 0.01);
      max_step = std::max(max_step, total_error_deg(q, prev));
      EXPECT_EQ(f.heading_step_rad(), 0.0) << yaw << " at " << v[i].t_s;
      prev = q;
    }
    EXPECT_LT(max_step, 0.01) << yaw;
    EXPECT_EQ(f.mag_status(), MagStatus::ok) << yaw;
    EXPECT_EQ(f.state().heading_alignments, 0u) << yaw;
  }
}

TEST(RobustEstimator, LateOrChangedFieldIsAReportedHeadingStep) {
  // 6-axis for the first 2 s (heading from the start: 0 while the sensor faces 1.5 rad), then the
  // magnetometer: the heading frame turns by ~1.5 rad in one step, reported. A different field at
  // 3.5 s, while the first reference is still being learned, restarts the alignment: a second step.
  SynthSpec sp;
  sp.rate_hz = 100.0;
  sp.duration_s = 12.0;
  sp.q0 = from_euler({0.0, 0.0, 1.5});
  sp.mag_extra_uT = [](double t, Quat q) { return t > 3.5 ? rotate(conj(q), Vec3{30.0, 0.0, 0.0}) : Vec3{}; };
  auto v = synthesize(sp);
  for (auto& s : v) s.s.has_mag = s.t_s > 2.0;
  RobustEstimator f;
  std::vector<double> steps;
  for (const auto& s : v) {
    const Quat before = f.orientation();
    const Quat q = f.update(s.s, 0.01);
    if (f.heading_step_rad() != 0.0) {
      steps.push_back(f.heading_step_rad());
      // The step is exactly the turn of the earth frame between the two outputs.
      EXPECT_LT(total_error_deg(q, from_axis_angle({0, 0, 1}, f.heading_step_rad()) * before), 1e-6);
    }
  }
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(steps[0], 1.5, 0.01);
  // 30 uT east added to 20 uT north (norm +20 %: a different field) points atan(30 / 20) = 56 deg
  // east of north; making it "north" turns the frame counter-clockwise by as much.
  EXPECT_NEAR(steps[1], std::atan(30.0 / 20.0), 0.02);
  EXPECT_EQ(f.state().heading_alignments, 2u);
}

TEST(RobustEstimator, VerticalBiasFromTheHeadingCorrectionInMotion) {
  // A hand that keeps turning about the vertical (never at rest, level): the accelerometer
  // cannot see a vertical bias, the heading loop alone leaves bias * tau_mag (13.5 deg) of error;
  // its integral (mag_bias_time_s = 100 s) learns the bias and removes it.
  SynthSpec sp;
  sp.rate_hz = 100.0;
  sp.duration_s = 400.0;
  sp.gyr_bias_deg_s = {0.0, 0.0, 1.5};
  sp.omega_deg_s = [](double t) { return Vec3{0.0, 0.0, 40.0 * std::sin(2.0 * kPi * 0.11 * t)}; };
  const auto v = synthesize(sp);
  RobustEstimator f;
  RobustEstimatorParams p_off;
  p_off.mag_bias_estimation = false;
  RobustEstimator g(p_off);
  double sq = 0.0, sq_off = 0.0;
  int n = 0;
  bool rested = false;
  for (const auto& s : v) {
    f.update(s.s, 0.01);
    g.update(s.s, 0.01);
    rested = rested || f.at_rest();
    if (s.t_s > 300.0) {
      sq += std::pow(heading_error_deg(f.orientation(), s.truth), 2);
      sq_off += std::pow(heading_error_deg(g.orientation(), s.truth), 2);
      ++n;
    }
  }
  EXPECT_FALSE(rested);
  EXPECT_NEAR(g.bias_deg_s().z, 0.0, 0.2);  // without it: unobserved
  EXPECT_NEAR(f.bias_deg_s().z, 1.5, 0.25);
  EXPECT_GT(std::sqrt(sq_off / n), 8.0);
  EXPECT_LT(std::sqrt(sq / n), 0.25 * std::sqrt(sq_off / n));
}

}  // namespace
}  // namespace g2u
