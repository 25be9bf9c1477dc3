// Tests of the WristEstimator interface: kind selection, state save/restore, counters, bad input.
#include "g2u/wrist_estimator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <type_traits>

#include "pipeline/synthetic_imu.hpp"

namespace g2u {
namespace {

using test::synthesize;
using test::SynthSpec;
using test::total_error_deg;

static_assert(std::is_trivially_copyable_v<WristEstimatorState> ||
              std::is_copy_constructible_v<WristEstimatorState>);
static_assert(std::is_copy_constructible_v<WristEstimator>, "a value type");

WristEstimatorParams params_of(WristFilterKind k, bool mag) {
  WristEstimatorParams p;
  p.kind = k;
  p.use_mag = mag;
  p.madgwick.init_from_first_sample = true;
  return p;
}

TEST(WristEstimator, ParsesKinds) {
  WristFilterKind k = WristFilterKind::robust;
  EXPECT_TRUE(parse_wrist_filter_kind("madgwick", k));
  EXPECT_EQ(k, WristFilterKind::madgwick);
  EXPECT_TRUE(parse_wrist_filter_kind("robust", k));
  EXPECT_EQ(k, WristFilterKind::robust);
  EXPECT_FALSE(parse_wrist_filter_kind("vqf", k));
  EXPECT_FALSE(parse_wrist_filter_kind(nullptr, k));
  EXPECT_EQ(k, WristFilterKind::robust);
  EXPECT_STREQ(to_string(WristFilterKind::madgwick), "madgwick");
}

TEST(WristEstimator, BothKindsTrackSlowMotion) {
  struct Case {
    WristFilterKind kind;
    bool mag;
    double max_deg;
  };
  const Case cases[] = {{WristFilterKind::robust, true, 0.5},
                        {WristFilterKind::robust, false, 0.5},
                        {WristFilterKind::madgwick, true, 2.0},
                        {WristFilterKind::madgwick, false, 2.0}};
  SynthSpec sp;
  sp.duration_s = 40.0;
  sp.q0 = from_euler({0.2, -0.3, 1.0});
  sp.omega_deg_s = [](double t) { return t > 10.0 ? test::wobble(40.0)(t) : Vec3{}; };
  const auto v = synthesize(sp);
  for (const auto& c : cases) {
    WristEstimator e(params_of(c.kind, c.mag));
    EXPECT_EQ(e.kind(), c.kind);
    double worst = 0.0;
    for (const auto& s : v) {
      e.update(s.s, 0.01);
      if (s.t_s > 10.0) {
        worst = std::max(worst, c.mag ? total_error_deg(e.orientation(), s.truth)
                                      : test::inclination_error_deg(e.orientation(), s.truth));
      }
    }
    EXPECT_LT(worst, c.max_deg) << to_string(c.kind) << " mag " << c.mag;
    EXPECT_EQ(e.mag_status() == MagStatus::absent, !c.mag) << to_string(c.kind);
  }
}

TEST(WristEstimator, StateRoundTripsAndRejectsTheOtherKind) {
  SynthSpec sp;
  sp.duration_s = 10.0;
  sp.omega_deg_s = test::wobble(90.0);
  const auto v = synthesize(sp);
  for (WristFilterKind k : {WristFilterKind::madgwick, WristFilterKind::robust}) {
    WristEstimator e(params_of(k, true));
    for (std::size_t i = 0; i < 300; ++i) e.update(v[i].s, 0.01);
    const WristEstimatorState saved = e.state();
    WristEstimator copy = e;  // a value type: a copy continues identically
    Quat a, b;
    for (std::size_t i = 300; i < v.size(); ++i) {
      a = e.update(v[i].s, 0.01);
      b = copy.update(v[i].s, 0.01);
    }
    EXPECT_EQ(a, b);
    ASSERT_TRUE(e.set_state(saved));
    Quat c;
    for (std::size_t i = 300; i < v.size(); ++i) c = e.update(v[i].s, 0.01);
    EXPECT_EQ(a, c) << to_string(k);
    const WristFilterKind other =
        k == WristFilterKind::robust ? WristFilterKind::madgwick : WristFilterKind::robust;
    WristEstimator o(params_of(other, true));
    EXPECT_FALSE(o.set_state(saved));
    e.reset();
    EXPECT_EQ(e.orientation(), k == WristFilterKind::robust ? Quat{} : kNwuToEnu);
    EXPECT_EQ(e.counters().updates, 0u);
  }
}

TEST(WristEstimator, CountsBadInputAndNeverEmitsNaN) {
  for (WristFilterKind k : {WristFilterKind::madgwick, WristFilterKind::robust}) {
    WristEstimator e(params_of(k, true));
    ImuSample s;
    s.acc_g = {0, 0, 1};
    s.mag_uT = {0, 20, -40};
    s.has_mag = true;
    e.update(s, 0.01);
    ImuSample bad = s;
    bad.gyr_deg_s.z = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(is_finite(e.update(bad, 0.01)));
    EXPECT_TRUE(is_finite(e.update(s, 0.0)));
    EXPECT_TRUE(is_finite(e.update(s, 3.0)));
    ImuSample sat = s;
    sat.acc_g.y = 16.0;
    EXPECT_TRUE(is_finite(e.update(sat, 0.01)));
    EXPECT_EQ(e.counters().nonfinite, 1u) << to_string(k);
    EXPECT_EQ(e.counters().bad_dt, 2u);
    EXPECT_EQ(e.counters().saturated, 1u);
    EXPECT_EQ(e.counters().updates, 2u);
  }
}

TEST(WristEstimator, UseMagFalseOverridesFilterParams) {
  WristEstimatorParams p = params_of(WristFilterKind::robust, false);
  p.robust.use_mag = true;
  WristEstimator e(p);
  ImuSample s;
  s.acc_g = {0, 0, 1};
  s.mag_uT = {20, 0, -40};
  s.has_mag = true;
  for (int i = 0; i < 1000; ++i) e.update(s, 0.01);
  EXPECT_EQ(e.mag_status(), MagStatus::absent);
  EXPECT_LT(total_error_deg(e.orientation(), Quat{}), 1e-6);  // heading stays where it started
}

}  // namespace
}  // namespace g2u
