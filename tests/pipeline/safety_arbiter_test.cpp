// Tests of the safety arbiter: staleness, NaN, limits, flight state, altitude steps, actions once.
#include "g2u/safety_arbiter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace g2u {
namespace {

constexpr TimeUs kMs = 1000;

Telemetry flying(TimeUs now_us, double alt_m = 2.0) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.pos_ned_m = {0, 0, -alt_m};
  return t;
}

SafetyInput intent(TimeUs frame_now_us, double fwd, double right = 0, double yaw = 0, double step = 0,
                   GripperAction g = GripperAction::none) {
  SafetyInput in;
  in.has_intent = true;
  in.intent.forward_m_s = fwd;
  in.intent.right_m_s = right;
  in.intent.yaw_rate_deg_s = yaw;
  in.intent.altitude_step_m = step;
  in.intent.gripper = g;
  in.intent.motion_requested = fwd != 0 || right != 0 || yaw != 0;
  in.glove_t_us = static_cast<std::uint64_t>(frame_now_us) + 777;  // glove clock, any offset
  in.frame_now_us = frame_now_us;
  in.reference_set = true;
  return in;
}

TEST(SafetyArbiter, StaleGloveGivesZeroVelocity) {
  // scale: the glove-gap ramp (1 up to 60 ms, 0 from 130 ms; safety_arbiter_gap_test.cpp).
  struct Case {
    TimeUs age_us;
    bool fresh;
    double scale;
  };
  const Case cases[] = {{0, true, 1.0},         {60 * kMs, true, 1.0},   {100 * kMs, true, 3.0 / 7.0},
                        {250 * kMs, true, 0.0}, {251 * kMs, false, 0.0}, {5000 * kMs, false, 0.0}};
  for (const Case& c : cases) {
    SafetyArbiter sa;
    const TimeUs now = 10'000 * kMs;
    const SafetyOutput o = sa.update(intent(now - c.age_us, 3.0, -1.0, 20.0), flying(now), now);
    EXPECT_EQ(o.command.glove_fresh, c.fresh) << c.age_us;
    EXPECT_EQ(o.alarms.glove_stale, !c.fresh) << c.age_us;
    EXPECT_EQ(o.command.motion_enabled, c.fresh) << c.age_us;
    EXPECT_DOUBLE_EQ(o.command.forward_m_s, 3.0 * c.scale) << c.age_us;
    EXPECT_DOUBLE_EQ(o.command.right_m_s, -1.0 * c.scale) << c.age_us;
    EXPECT_DOUBLE_EQ(o.command.yaw_rate_deg_s, 20.0 * c.scale) << c.age_us;
    EXPECT_EQ(o.command.down_m_s, 0.0) << c.age_us;
  }
  SafetyArbiter sa;  // no intent ever
  const SafetyOutput o = sa.update(SafetyInput{}, flying(0), 0);
  EXPECT_FALSE(o.command.motion_enabled);
  EXPECT_TRUE(o.alarms.glove_stale);
}

TEST(SafetyArbiter, LongStaleRequestsTheConfiguredActionOnceWhileFlying) {
  SafetyArbiterParams p;
  p.stale_action = StaleAction::land;
  SafetyArbiter sa(p);
  const SafetyInput last = intent(0, 1.0);
  int edges = 0;
  for (TimeUs now = 0; now <= 5000 * kMs; now += 50 * kMs) {
    const SafetyOutput o = sa.update(last, flying(now), now);
    EXPECT_EQ(o.alarms.stale_action_requested, now > 3000 * kMs) << now;
    EXPECT_EQ(o.alarms.stale_action, StaleAction::land);
    edges += o.alarms.stale_action_edge ? 1 : 0;
  }
  EXPECT_EQ(edges, 1);
  Telemetry ground = flying(6000 * kMs);
  ground.landed = LandedState::on_ground;
  EXPECT_FALSE(sa.update(last, ground, 6000 * kMs).alarms.stale_action_requested);
}

TEST(SafetyArbiter, NonFiniteIntentGivesZeroAndIsCountedOnce) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double f, r, y, step;
  };
  const Case cases[] = {{nan, 1, 1, 0}, {1, inf, 1, 0}, {1, 1, -inf, 0}, {1, 1, 1, nan}};
  for (const Case& c : cases) {
    SafetyArbiter sa;
    const SafetyInput in = intent(1000 * kMs, c.f, c.r, c.y, c.step, GripperAction::close);
    for (TimeUs dt : {0 * kMs, 50 * kMs}) {
      const SafetyOutput o = sa.update(in, flying(1000 * kMs + dt), 1000 * kMs + dt);
      EXPECT_TRUE(o.alarms.rejected_input);
      EXPECT_EQ(o.command.forward_m_s, 0.0);
      EXPECT_EQ(o.command.right_m_s, 0.0);
      EXPECT_EQ(o.command.yaw_rate_deg_s, 0.0);
      EXPECT_EQ(o.command.down_m_s, 0.0);
      EXPECT_EQ(o.command.altitude_target_m, 2.0);
      EXPECT_EQ(o.command.gripper, GripperAction::none);
    }
    EXPECT_EQ(sa.state().rejected_intents, 1u);
  }
}

TEST(SafetyArbiter, LimitsClampWhateverTheInput) {
  struct Case {
    double f, r, y;
    double ef, er, ey;
    bool limited;
  };
  const double s = 4.0 / std::sqrt(2.0);
  const Case cases[] = {{3, 0, 30, 3, 0, 30, false},       {10, 0, 0, 4, 0, 0, true},
                        {0, -10, 0, 0, -4, 0, true},       {3, 3, 0, s, s, 0, true},
                        {0, 0, 200, 0, 0, 45, true},       {0, 0, -1e9, 0, 0, -45, true},
                        {-1e300, 1e300, 0, -s, s, 0, true}};
  for (const Case& c : cases) {
    SafetyArbiter sa;
    const SafetyOutput o = sa.update(intent(0, c.f, c.r, c.y), flying(0), 0);
    EXPECT_NEAR(o.command.forward_m_s, c.ef, 1e-9);
    EXPECT_NEAR(o.command.right_m_s, c.er, 1e-9);
    EXPECT_NEAR(o.command.yaw_rate_deg_s, c.ey, 1e-9);
    EXPECT_LE(std::hypot(o.command.forward_m_s, o.command.right_m_s), 4.0 + 1e-12);
    EXPECT_EQ(o.alarms.limited, c.limited);
  }
}

TEST(SafetyArbiter, NoMotionUnlessArmedInTheAirLinkedAndReferenced) {
  struct Case {
    const char* what;
    bool armed;
    LandedState landed;
    bool link_ok;
    TimeUs tel_age_us;
    bool ref;
    bool motion;
  };
  const Case cases[] = {
      {"flying", true, LandedState::in_air, true, 0, true, true},
      {"disarmed", false, LandedState::in_air, true, 0, true, false},
      {"on the ground", true, LandedState::on_ground, true, 0, true, false},
      {"taking off", true, LandedState::taking_off, true, 0, true, false},
      {"landing", true, LandedState::landing, true, 0, true, false},
      {"unknown state", true, LandedState::unknown, true, 0, true, false},
      {"link flag down", true, LandedState::in_air, false, 0, true, false},
      {"telemetry too old", true, LandedState::in_air, true, 1600 * kMs, true, false},
      {"no reference pose", true, LandedState::in_air, true, 0, false, false},
  };
  for (const Case& c : cases) {
    SafetyArbiter sa;
    const TimeUs now = 5000 * kMs;
    Telemetry t = flying(now - c.tel_age_us);
    t.armed = c.armed;
    t.landed = c.landed;
    t.link_ok = c.link_ok;
    SafetyInput in = intent(now, 2.0, 1.0, 10.0, 0.5);
    in.reference_set = c.ref;
    const SafetyOutput o = sa.update(in, t, now);
    EXPECT_EQ(o.command.motion_enabled, c.motion) << c.what;
    EXPECT_EQ(o.command.forward_m_s != 0.0, c.motion) << c.what;
    EXPECT_EQ(o.command.down_m_s != 0.0, c.motion) << c.what;
    EXPECT_EQ(o.alarms.uav_link_lost, !c.link_ok || c.tel_age_us > 1500 * kMs) << c.what;
  }
}

TEST(SafetyArbiter, AltitudeStepsApplyOnceAndRespectLimits) {
  SafetyArbiter sa;  // gain 1/s, climb 1.0, descent 0.7, altitude 0.5..30 m
  struct Step {
    TimeUs frame_ms;
    double step;
    double alt;
    double target;
    double down;
  };
  const Step steps[] = {
      {0, 0.0, 2.0, 2.0, 0.0},       // target starts at the altitude
      {0, 0.0, 2.0, 2.0, 0.0},       // same frame again
      {20, 0.5, 2.0, 2.5, -0.5},     // up one step: climb at 0.5 m/s
      {20, 0.5, 2.1, 2.5, -0.4},     // same frame repeated: no second step
      {40, 3.0, 2.1, 5.5, -1.0},     // big step: climb-rate limited
      {60, -10.0, 5.0, 0.5, 0.7},    // clamped to min altitude; descent-rate limited
      {80, 100.0, 5.0, 30.0, -1.0},  // clamped to max altitude
  };
  for (const Step& s : steps) {
    const TimeUs now = s.frame_ms * kMs + 5 * kMs;
    const SafetyOutput o = sa.update(intent(s.frame_ms * kMs, 0, 0, 0, s.step), flying(now, s.alt), now);
    EXPECT_NEAR(o.command.altitude_target_m, s.target, 1e-9) << s.frame_ms;
    EXPECT_NEAR(o.command.down_m_s, s.down, 1e-9) << s.frame_ms;
  }
  // Stale glove: target re-synchronised to the altitude when fresh data returns.
  sa.update(intent(80 * kMs, 0), flying(2000 * kMs, 7.0), 2000 * kMs);
  const SafetyOutput o = sa.update(intent(2100 * kMs, 0), flying(2100 * kMs, 7.0), 2100 * kMs);
  EXPECT_NEAR(o.command.altitude_target_m, 7.0, 1e-9);
  EXPECT_NEAR(o.command.down_m_s, 0.0, 1e-9);
}

TEST(SafetyArbiter, GripperActionPassesOncePerFrameEvenOnTheGround) {
  SafetyArbiter sa;
  Telemetry ground = flying(0);
  ground.landed = LandedState::on_ground;
  ground.armed = false;
  const SafetyInput in = intent(0, 0, 0, 0, 0, GripperAction::close);
  EXPECT_EQ(sa.update(in, ground, 0).command.gripper, GripperAction::close);
  EXPECT_EQ(sa.update(in, ground, 20 * kMs).command.gripper, GripperAction::none);
  SafetyInput next = intent(30 * kMs, 0, 0, 0, 0, GripperAction::open);
  EXPECT_EQ(sa.update(next, ground, 30 * kMs).command.gripper, GripperAction::open);
  // A stale frame carrying an action is not passed.
  SafetyArbiter late;
  EXPECT_EQ(late.update(in, ground, 400 * kMs).command.gripper, GripperAction::none);
}

TEST(SafetyArbiter, TakeoffAllowedOnlyWithReferenceFreshGloveAndLink) {
  struct Case {
    bool ref, fresh;
    bool link_ok;
    LandedState landed;
    double alt;
    TakeoffRefusal reason;
  };
  const Case cases[] = {
      {true, true, true, LandedState::on_ground, 1.5, TakeoffRefusal::none},
      {false, true, true, LandedState::on_ground, 1.5, TakeoffRefusal::no_reference},
      {true, false, true, LandedState::on_ground, 1.5, TakeoffRefusal::glove_stale},
      {true, true, false, LandedState::on_ground, 1.5, TakeoffRefusal::uav_link_lost},
      {true, true, true, LandedState::in_air, 1.5, TakeoffRefusal::already_flying},
      {true, true, true, LandedState::on_ground, 0.2, TakeoffRefusal::altitude_out_of_limits},
      {true, true, true, LandedState::on_ground, 50.0, TakeoffRefusal::altitude_out_of_limits},
  };
  for (const Case& c : cases) {
    Telemetry t = flying(0);
    t.link_ok = c.link_ok;
    t.landed = c.landed;
    const TakeoffCheck k = takeoff_allowed(c.ref, c.fresh, c.alt, t, 100 * kMs);
    EXPECT_EQ(k.reason, c.reason);
    EXPECT_EQ(k.allowed, c.reason == TakeoffRefusal::none);
    EXPECT_EQ(std::string(k.message).empty(), k.allowed);
  }
}

}  // namespace
}  // namespace g2u
