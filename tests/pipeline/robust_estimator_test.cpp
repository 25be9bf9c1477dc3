// Tests of the robust estimator: helpers, convergence, integration, bias, linear acceleration,
// bad input, determinism, rest under tremor, jittery time steps. The magnetometer and heading:
// robust_estimator_mag_test.cpp.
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
