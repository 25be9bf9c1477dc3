// Tests of the robust estimator: helpers, convergence, integration, bias, linear acceleration,
// magnetic disturbances, bad input, determinism.
#include "g2u/robust_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "g2u/madgwick.hpp"
#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::heading_error_deg;
using test::inclination_error_deg;
using test::synthesize;
using test::SynthSpec;
using test::total_error_deg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(RobustHelpers, ButterworthHasUnitDcGainAndSettles) {
  for (double dt : {0.001, 0.0035, 0.01, 0.05}) {
    const LowPassCoefficients c = RobustEstimator::butterworth(3.0, dt);
    EXPECT_NEAR((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2), 1.0, 1e-9) << dt;
    LowPassState<1> s;
    std::array<double, 1> y{};
    for (int i = 0; i * dt < 3.0 + 0.5 * dt; ++i) y = RobustEstimator::low_pass<1>({2.0}, c, dt, s);
    EXPECT_TRUE(s.running);
    EXPECT_NEAR(y[0], 2.0, 1e-12);  // averaging phase gives the mean
    for (int i = 0; i * dt < 30.0; ++i) y = RobustEstimator::low_pass<1>({5.0}, c, dt, s);
    EXPECT_NEAR(y[0], 5.0, 1e-3) << dt;  // a step settles within ~10 tau
  }
}

TEST(RobustHelpers, RotationToUpAndWrap) {
  const Vec3 dirs[] = {{0, 0, 1}, {1, 0, 0}, {0.3, -0.4, 0.866}, {0, 0.6, -0.8}, {0, 0, -1}};
  for (Vec3 d : dirs) {
    d = normalized(d);
    const Vec3 up = rotate(RobustEstimator::rotation_to_up(d), d);
    EXPECT_NEAR(up.z, 1.0, 1e-9);
  }
  EXPECT_NEAR(RobustEstimator::wrap_pi(3.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(RobustEstimator::wrap_pi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(RobustEstimator::wrap_pi(0.25), 0.25, 0.0);
}

TEST(RobustHelpers, CoefficientsDoNotDependOnRateBeyondDt) {
  const RobustEstimatorParams p;
  const auto a = RobustEstimator::make_coefficients(p, 0.01);
  const auto b = RobustEstimator::make_coefficients(p, 0.001);
  // Per-sample gains scale with dt (same time constants).
  EXPECT_NEAR(a.k_mag / b.k_mag, 10.0, 0.01);
  EXPECT_NEAR(a.bias_v / b.bias_v, 10.0, 1e-9);
}

struct StaticCase {
  const char* name;
  double rate_hz;
  Euler start;
};

TEST(RobustEstimator, StaticConvergence9D) {
  const StaticCase cases[] = {{"flat 100 Hz", 100.0, {0.0, 0.0, 0.4}},
                              {"tilted 285 Hz", 285.714, {0.5, -0.4, 2.0}},
                              {"steep 50 Hz", 50.0, {-1.2, 0.9, -2.8}},
                              {"upside down 200 Hz", 200.0, {3.0, 0.1, 1.0}}};
  for (const auto& c : cases) {
    SynthSpec sp;
    sp.rate_hz = c.rate_hz;
    sp.duration_s = 12.0;
    sp.q0 = from_euler(c.start);
    const auto v = synthesize(sp);
    RobustEstimator f;
    for (const auto& s : v) f.update(s.s, 1.0 / c.rate_hz);
    EXPECT_LT(total_error_deg(f.orientation(), v.back().truth), 0.05) << c.name;
    EXPECT_EQ(f.mag_status(), MagStatus::ok) << c.name;
  }
}

TEST(RobustEstimator, IntegratesKnownRotation6D) {
  struct Case {
    Vec3 axis;
    double rate_deg_s;
    double rate_hz;
  };
  const Case cases[] = {
      {{0, 0, 1}, 90.0, 100.0}, {{1, 0, 0}, 200.0, 285.714}, {{0.6, 0.0, 0.8}, 720.0, 1000.0}};
  for (const auto& c : cases) {
    SynthSpec sp;
    sp.rate_hz = c.rate_hz;
    sp.duration_s = 4.0;
    sp.has_mag = false;
    const Vec3 axis = c.axis;
    const double rate = c.rate_deg_s;
    sp.omega_deg_s = [axis, rate](double t) { return t > 1.0 ? axis * rate : Vec3{}; };
    const auto v = synthesize(sp);
    RobustEstimator f;
    double worst = 0.0;
    for (const auto& s : v) {
      f.update(s.s, 1.0 / c.rate_hz);
      worst = std::max(worst, total_error_deg(f.orientation(), s.truth));
    }
    EXPECT_LT(worst, 0.05) << rate;  // exact strapdown; no spurious corrections
  }
}

TEST(RobustEstimator, EstimatesGyroBiasAtRest) {
  const Vec3 biases[] = {{0.5, -0.3, 0.2}, {-1.5, 1.0, 0.8}, {0.0, 0.0, -1.0}};
  for (Vec3 b : biases) {
    SynthSpec sp;
    sp.rate_hz = 200.0;
    sp.duration_s = 20.0;
    sp.q0 = from_euler({0.2, 0.1, 0.0});
    sp.gyr_bias_deg_s = b;
    const auto v = synthesize(sp);
    RobustEstimator f;
    for (const auto& s : v) f.update(s.s, 0.005);
    EXPECT_TRUE(f.at_rest());
    EXPECT_LT(norm(f.bias_deg_s() - b), 0.02) << b.x;
  }
}

TEST(RobustEstimator, EstimatesGyroBiasInMotion) {
  // Never at rest: the horizontal bias is observed from the inclination corrections, and as the
  // sensor turns every sensor axis is horizontal some of the time.
  SynthSpec sp;
  sp.rate_hz = 100.0;
  sp.duration_s = 300.0;
  sp.has_mag = false;
  sp.gyr_bias_deg_s = {0.8, -0.6, 0.5};
  sp.omega_deg_s = test::wobble(60.0);
  const auto v = synthesize(sp);
  RobustEstimatorParams p;
  p.rest_bias_estimation = false;
  RobustEstimator f(p);
  RobustEstimatorParams p_off = p;
  p_off.motion_bias_estimation = false;
  RobustEstimator g(p_off);
  double incl_sq = 0.0, incl_sq_off = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    f.update(v[i].s, 0.01);
    g.update(v[i].s, 0.01);
    if (v[i].t_s > 200.0) {
      incl_sq += std::pow(inclination_error_deg(f.orientation(), v[i].truth), 2);
      incl_sq_off += std::pow(inclination_error_deg(g.orientation(), v[i].truth), 2);
      ++n;
    }
  }
  EXPECT_LT(norm(f.bias_deg_s() - sp.gyr_bias_deg_s), 0.15);
  EXPECT_LT(std::sqrt(incl_sq / n), 0.5 * std::sqrt(incl_sq_off / n));
}

TEST(RobustEstimator, RejectsLinearAccelerationBetterThanMadgwick) {
  // A hand moving side to side (0.5 g at 1 Hz) and up-down, while turning slowly.
  SynthSpec sp;
  sp.rate_hz = 100.0;
  sp.duration_s = 60.0;
  sp.has_mag = false;
  sp.omega_deg_s = [](double t) { return Vec3{0.0, 0.0, 20.0 * std::sin(0.5 * t)}; };
  sp.lin_acc_enu_g = [](double t) {
    return t > 5.0 ? Vec3{0.5 * std::sin(2.0 * kPi * t), 0.0, 0.3 * std::sin(2.0 * kPi * 1.7 * t)} : Vec3{};
  };
  const auto v = synthesize(sp);
  RobustEstimator f;
  MadgwickParams mp;
  mp.beta = 0.1;
  mp.use_mag = false;
  Madgwick m(mp);
  double worst = 0.0, worst_m = 0.0;
  for (const auto& s : v) {
    f.update(s.s, 0.01);
    m.update(s.s, 0.01);
    if (s.t_s > 30.0) {  // after the onset transient (the hand starts drifting at t = 5 s)
      worst = std::max(worst, inclination_error_deg(f.orientation(), s.truth));
      worst_m = std::max(worst_m, inclination_error_deg(m.orientation(), s.truth));
    }
  }
  // Leak of the 3 s low-pass at 1 Hz: 0.5 g * (0.075 Hz / 1 Hz)^2 = 0.0028 rad = 0.16 deg.
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(worst_m, 5.0 * worst);
}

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

TEST(RobustEstimator, BadInputNeverYieldsNaNAndIsCounted) {
  RobustEstimator f;
  ImuSample ok;
  ok.acc_g = {0.0, 0.02, 1.0};
  ok.mag_uT = {0, 20, -40};
  ok.has_mag = true;
  ImuSample nan_gyr = ok, nan_acc = ok, nan_mag = ok, sat_acc = ok, sat_gyr = ok, zero = ok, huge = ok;
  nan_gyr.gyr_deg_s.y = kNaN;
  nan_acc.acc_g.x = -std::numeric_limits<double>::infinity();
  nan_mag.mag_uT.z = kNaN;
  sat_acc.acc_g.z = -15.95;
  sat_gyr.gyr_deg_s.x = 1995.0;
  zero.acc_g = {};
  zero.mag_uT = {};
  huge.acc_g = {1e300, 1e300, 1e300};
  huge.gyr_deg_s = {1e5, -1e5, 1e5};
  huge.mag_uT = {1e300, 0, 0};
  struct Case {
    ImuSample s;
    double dt;
  };
  const Case cases[] = {{nan_gyr, 0.01}, {nan_acc, 0.01}, {nan_mag, 0.01}, {sat_acc, 0.01},
                        {sat_gyr, 0.01}, {zero, 0.01},    {huge, 0.01},    {ok, 0.0},
                        {ok, -1.0},      {ok, 0.6},       {ok, kNaN},      {ok, 1e-9}};
  for (int rep = 0; rep < 100; ++rep)
    for (const auto& c : cases) {
      const Quat q = f.update(c.s, c.dt);
      ASSERT_TRUE(is_finite(q));
      ASSERT_NEAR(norm(q), 1.0, 1e-9);
      ASSERT_TRUE(is_finite(f.bias_deg_s()));
      f.update(ok, 0.01);
    }
  const EstimatorCounters& k = f.state().counters;
  EXPECT_EQ(k.nonfinite, 300u);
  EXPECT_EQ(k.bad_dt, 300u);
  EXPECT_EQ(k.saturated, 300u);      // sat acc, sat gyr, huge
  EXPECT_EQ(k.mag_nonfinite, 200u);  // NaN and beyond any magnetometer range
  // After the abuse (the 1e5 deg/s samples scramble the attitude), good data brings it back:
  // inclination within seconds, heading with tau_mag = 9 s (60 s = 6.7 tau).
  for (int i = 0; i < 6000; ++i) f.update(ok, 0.01);
  const Quat truth = Madgwick::from_acc_mag(ok.acc_g, ok.mag_uT);
  EXPECT_LT(total_error_deg(f.orientation(), kNwuToEnu * truth), 0.5);
}

TEST(RobustEstimator, DeterministicAndReplayableFromSavedState) {
  SynthSpec sp;
  sp.duration_s = 30.0;
  sp.omega_deg_s = test::wobble(120.0);
  sp.gyr_bias_deg_s = {0.3, 0.1, -0.2};
  sp.lin_acc_enu_g = [](double t) { return Vec3{0.2 * std::sin(3.0 * t), 0.0, 0.0}; };
  const auto v = synthesize(sp);
  RobustEstimator a, b;
  for (const auto& s : v) ASSERT_EQ(a.update(s.s, 0.01), b.update(s.s, 0.01));
  RobustEstimator c;
  const std::size_t cut = v.size() / 3;
  for (std::size_t i = 0; i < cut; ++i) c.update(v[i].s, 0.01);
  const RobustEstimatorState saved = c.state();
  Quat first;
  for (std::size_t i = cut; i < v.size(); ++i) first = c.update(v[i].s, 0.01);
  RobustEstimator d;  // a fresh estimator restored from the saved state continues identically
  d.set_state(saved);
  Quat second;
  for (std::size_t i = cut; i < v.size(); ++i) second = d.update(v[i].s, 0.01);
  EXPECT_EQ(first, second);
  d.reset();
  EXPECT_EQ(d.orientation(), Quat{});
  EXPECT_EQ(d.state().counters.updates, 0u);
}

TEST(RobustEstimator, RestIsDetectedThroughTremor) {
  // A resting human hand: 0.2 deg of physiological tremor at ~9 Hz on every axis (11 deg/s peak,
  // far above the 2 deg/s rest threshold on raw rates), and the bias a failed boot zero-offset
  // leaves (per axis within the 2 deg/s clip, 2.6 deg/s in norm).
  const Vec3 bias{-1.2, -1.4, -1.85};
  SynthSpec sp;
  sp.rate_hz = 200.0;
  sp.duration_s = 10.0;
  sp.q0 = from_euler({0.1, -0.05, 0.7});
  sp.gyr_bias_deg_s = bias;
  sp.omega_deg_s = [](double t) {
    const double w = 2.0 * kPi * 9.0, a = 0.2 * w;
    return Vec3{a * std::cos(w * t), a * std::cos(1.07 * w * t + 1.0), a * std::cos(0.94 * w * t + 2.0)};
  };
  const auto v = synthesize(sp);
  RobustEstimator f;
  RobustEstimatorParams raw;
  raw.rest_tremor_cutoff_hz = 0.0;  // VQF's detector on raw rates
  RobustEstimator g(raw);
  double first_rest_s = -1.0;
  for (const auto& s : v) {
    f.update(s.s, 0.005);
    g.update(s.s, 0.005);
    if (first_rest_s < 0.0 && f.at_rest()) first_rest_s = s.t_s;
  }
  EXPECT_TRUE(f.at_rest());
  EXPECT_GT(first_rest_s, 1.4);  // rest_min_time_s = 1.5 s of rest conditions first
  EXPECT_LT(first_rest_s, 3.0);  // + the 0.5 s start of the rest low-pass
  EXPECT_LT(norm(f.bias_deg_s() - bias), 0.05);
  EXPECT_FALSE(g.at_rest());
  EXPECT_GT(norm(g.bias_deg_s() - bias), 1.0);  // its z bias stays unobserved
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

TEST(RobustEstimator, JitteryTimeStepsAreFine) {
  SynthSpec sp;
  sp.rate_hz = 100.0;
  sp.duration_s = 30.0;
  sp.omega_deg_s = [](double t) { return t > 5.0 ? test::wobble(60.0)(t) : Vec3{}; };
  const auto v = synthesize(sp);
  RobustEstimator f;
  double worst = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    // The true step is 10 ms; the reported one jitters +-30 % around it (glove clock over Wi-Fi):
    // the error this induces is bounded by the rate times the jitter.
    const double dt = 0.01 * (1.0 + 0.3 * std::sin(1.3 * static_cast<double>(i)));
    f.update(v[i].s, dt);
    if (v[i].t_s > 10.0) worst = std::max(worst, total_error_deg(f.orientation(), v[i].truth));
  }
  EXPECT_TRUE(is_finite(f.orientation()));
  EXPECT_LT(worst, 3.0);
}

}  // namespace
}  // namespace g2u
