// Tests of the Madgwick filter: report maths, convergence, integration, bad input, determinism.
#include "g2u/madgwick.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::synthesize;
using test::SynthSpec;
using test::total_error_deg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Quat run(Madgwick& f, const std::vector<test::SynthSample>& v, double dt) {
  for (const auto& s : v) f.update(s.s, dt);
  return f.orientation();
}

struct StaticCase {
  const char* name;
  double rate_hz;
  Euler start;  // true orientation (ENU)
  bool mag;
};

TEST(Madgwick, ConvergesFromIdentityWhenStatic) {
  const StaticCase cases[] = {
      {"flat 100 Hz", 100.0, {0.0, 0.0, 0.3}, true},
      {"tilted 285 Hz", 285.714, {0.5, -0.4, 2.0}, true},
      {"steep 1 kHz", 1000.0, {-1.0, 0.8, -2.5}, true},
      {"tilted 6-axis", 100.0, {0.6, 0.3, 0.0}, false},
  };
  for (const auto& c : cases) {
    SynthSpec sp;
    sp.rate_hz = c.rate_hz;
    sp.duration_s = 60.0;
    sp.q0 = from_euler(c.start);
    sp.has_mag = c.mag;
    MadgwickParams p;
    p.beta = 0.1;
    Madgwick f(p);
    const auto v = synthesize(sp);
    const Quat q = run(f, v, 1.0 / c.rate_hz);
    if (c.mag) {
      EXPECT_LT(total_error_deg(q, v.back().truth), 0.1) << c.name;
    } else {
      EXPECT_LT(test::inclination_error_deg(q, v.back().truth), 0.1) << c.name;
    }
  }
}

TEST(Madgwick, InitialisesFromFirstSample) {
  SynthSpec sp;
  sp.duration_s = 0.02;
  sp.q0 = from_euler({0.7, -0.5, 1.2});
  MadgwickParams p;
  p.init_from_first_sample = true;
  Madgwick f(p);
  const auto v = synthesize(sp);
  f.update(v[0].s, 0.01);
  EXPECT_LT(total_error_deg(f.orientation(), v[0].truth), 1e-6);
}

TEST(Madgwick, IntegratesKnownRotationsWithoutCorrection) {
  struct Case {
    Vec3 axis;
    double rate_deg_s;
    double duration_s;
    double rate_hz;
  };
  const Case cases[] = {{{0, 0, 1}, 90.0, 1.0, 100.0},
                        {{1, 0, 0}, -45.0, 2.0, 285.714},
                        {{0, 1, 0}, 360.0, 0.5, 1000.0},
                        {{0.6, 0.0, 0.8}, 30.0, 3.0, 200.0}};
  for (const auto& c : cases) {
    MadgwickParams p;
    p.beta = 0.0;  // pure gyro integration
    Madgwick f(p);
    const double dt = 1.0 / c.rate_hz;
    const int n = static_cast<int>(std::lround(c.duration_s * c.rate_hz));
    ImuSample s;
    s.gyr_deg_s = c.axis * c.rate_deg_s;
    s.acc_g = {0.0, 0.0, 1.0};
    for (int i = 0; i < n; ++i) f.update(s, dt);
    const Quat expected = kNwuToEnu * from_axis_angle(c.axis, c.rate_deg_s * c.duration_s * kDegToRad);
    // First-order integration: error grows with (rate * dt)^2 per step; well below 0.5 deg here.
    EXPECT_LT(total_error_deg(f.orientation(), expected), 0.5) << c.rate_deg_s;
  }
}

TEST(Madgwick, GradientStepMovesTowardTheMeasurementAtBetaRate) {
  // The step is the normalised gradient times beta: |dq| = beta dt, an angle of 2 beta dt (rad),
  // pointing toward the orientation that explains acc and mag. (At the exact solution the
  // normalised gradient is rounding noise: Madgwick's known noise floor of 2 beta dt per step.)
  const double beta = 0.5, dt = 0.01, step_deg = 2.0 * beta * dt * kRadToDeg;
  const Quat q_enu = from_euler({0.3, -0.2, 0.9});
  const Quat q = conj(kNwuToEnu) * q_enu;
  const Vec3 acc = rotate(conj(q_enu), {0, 0, 1});
  const Vec3 mag = rotate(conj(q_enu), {0, 20, -40});
  struct Case {
    const char* name;
    Vec3 axis;  // earth-frame error axis
    bool marg;
  };
  const Case cases[] = {
      {"heading", {0, 0, 1}, true}, {"tilt marg", {1, 0, 0}, true}, {"tilt imu", {0.6, 0.8, 0}, false}};
  for (const auto& c : cases) {
    const Quat off = from_axis_angle(c.axis, 0.2) * q;
    const Quat q1 = c.marg ? Madgwick::step_marg(off, {}, acc, mag, beta, dt)
                           : Madgwick::step_imu(off, {}, acc, beta, dt);
    const double gain_deg = total_error_deg(off, q) - total_error_deg(q1, q);
    EXPECT_GT(gain_deg, 0.3 * step_deg) << c.name;  // the gradient also has a tilt part
    EXPECT_LT(gain_deg, 1.0001 * step_deg) << c.name;
  }
  const Quat q2 = Madgwick::step_marg(q, {}, acc, mag, beta, dt);
  EXPECT_LT(total_error_deg(q2, q), 1.0001 * step_deg);
}

TEST(Madgwick, MargHeadingPointsNorthInEnu) {
  // Sensor x pointing east (ENU identity): the field (0, 20, -40) in ENU is north and down.
  SynthSpec sp;
  sp.duration_s = 60.0;
  sp.q0 = Quat{};
  Madgwick f;
  const auto v = synthesize(sp);
  const Quat q = run(f, v, 0.01);
  EXPECT_LT(total_error_deg(q, Quat{}), 0.1);
}

TEST(Madgwick, BadInputNeverYieldsNaNAndIsCounted) {
  MadgwickParams p;
  Madgwick f(p);
  ImuSample ok;
  ok.acc_g = {0.01, 0.0, 1.0};
  ok.mag_uT = {0, 20, -40};
  ok.has_mag = true;
  struct Case {
    const char* name;
    ImuSample s;
    double dt;
  };
  ImuSample nan_gyr = ok;
  nan_gyr.gyr_deg_s.x = kNaN;
  ImuSample inf_acc = ok;
  inf_acc.acc_g.z = std::numeric_limits<double>::infinity();
  ImuSample nan_mag = ok;
  nan_mag.mag_uT.y = kNaN;
  ImuSample sat_acc = ok;
  sat_acc.acc_g.x = 16.0;
  ImuSample sat_gyr = ok;
  sat_gyr.gyr_deg_s.z = 2000.0;
  ImuSample zero_acc = ok;
  zero_acc.acc_g = {};
  const Case cases[] = {{"nan gyr", nan_gyr, 0.01}, {"inf acc", inf_acc, 0.01}, {"nan mag", nan_mag, 0.01},
                        {"sat acc", sat_acc, 0.01}, {"sat gyr", sat_gyr, 0.01}, {"zero acc", zero_acc, 0.01},
                        {"dt 0", ok, 0.0},          {"dt < 0", ok, -0.01},      {"dt jump", ok, 5.0},
                        {"dt nan", ok, kNaN}};
  for (int rep = 0; rep < 50; ++rep)
    for (const auto& c : cases) {
      const Quat q = f.update(c.s, c.dt);
      ASSERT_TRUE(is_finite(q)) << c.name;
      ASSERT_NEAR(norm(q), 1.0, 1e-9) << c.name;
      f.update(ok, 0.01);
    }
  const EstimatorCounters& k = f.state().counters;
  EXPECT_EQ(k.nonfinite, 150u);  // nan gyr, inf acc, dt nan
  EXPECT_EQ(k.bad_dt, 150u);
  EXPECT_EQ(k.saturated, 100u);
  EXPECT_EQ(k.mag_nonfinite, 50u);
  // A skipped sample leaves the orientation untouched.
  const Quat before = f.orientation();
  f.update(ok, -1.0);
  EXPECT_EQ(f.orientation(), before);
}

TEST(Madgwick, MagnetometerStoppingContinuesSmoothly) {
  SynthSpec sp;
  sp.duration_s = 40.0;
  sp.omega_deg_s = test::wobble(30.0);
  auto v = synthesize(sp);
  for (std::size_t i = v.size() / 2; i < v.size(); ++i) v[i].s.has_mag = false;
  Madgwick f;
  Quat prev = f.orientation();
  double max_step_deg = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Quat q = f.update(v[i].s, 0.01);
    if (i > v.size() / 4) max_step_deg = std::max(max_step_deg, total_error_deg(q, prev));
    prev = q;
  }
  // Steps are bounded by rotation (<= ~0.4 deg per 10 ms here) plus beta * dt: no jump.
  EXPECT_LT(max_step_deg, 1.0);
}

TEST(Madgwick, SameInputTwiceIsBitIdentical) {
  SynthSpec sp;
  sp.duration_s = 5.0;
  sp.omega_deg_s = test::wobble(100.0);
  const auto v = synthesize(sp);
  Madgwick a, b;
  for (const auto& s : v) ASSERT_EQ(a.update(s.s, 0.01), b.update(s.s, 0.01));
  // Save and restore mid-run replays identically.
  Madgwick c;
  for (std::size_t i = 0; i < 200; ++i) c.update(v[i].s, 0.01);
  const MadgwickState saved = c.state();
  Quat first_pass;
  for (std::size_t i = 200; i < v.size(); ++i) first_pass = c.update(v[i].s, 0.01);
  c.set_state(saved);
  Quat second_pass;
  for (std::size_t i = 200; i < v.size(); ++i) second_pass = c.update(v[i].s, 0.01);
  EXPECT_EQ(first_pass, second_pass);
}

TEST(Madgwick, BetaMustBeFiniteAndNonNegative) {
  Madgwick f;
  EXPECT_FALSE(f.set_beta(-0.1));
  EXPECT_FALSE(f.set_beta(kNaN));
  EXPECT_TRUE(f.set_beta(0.0));
  EXPECT_EQ(f.params().beta, 0.0);
}

}  // namespace
}  // namespace g2u
