// Tests of the multicopter model: response, frames, takeoff/landing, command rules, determinism.
#include "uav/sim/multicopter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sim/sim_helpers.hpp"

namespace g2u::sim {
namespace {

using testing::fly_to_hover;
using testing::of_kind;
using testing::open_world;
using testing::run;

struct StepCase {
  double tau_s;
  double step_m_s;
};

TEST(Multicopter, VelocityStepReaches63PercentAtTheTimeConstant) {
  const StepCase cases[] = {{0.3, 0.5}, {0.4, 1.0}, {0.5, 1.5}};
  for (const StepCase& c : cases) {
    MulticopterParams p;
    p.velocity_tau_s = c.tau_s;
    Multicopter m(p, open_world());
    fly_to_hover(m);
    ASSERT_LT(m.telemetry().ground_speed_m_s(), 1e-3);
    ASSERT_EQ(m.set_velocity({c.step_m_s, 0, 0, 0}), Result::accepted);
    const double dt = 0.002;
    double t = 0.0, t63 = -1.0;
    for (int i = 0; i < 2000; ++i) {
      m.step(dt);
      t += dt;
      if (t63 < 0 && m.telemetry().vel_ned_m_s.x >= (1.0 - std::exp(-1.0)) * c.step_m_s) t63 = t;
    }
    EXPECT_NEAR(t63, c.tau_s, 0.03 * c.tau_s) << "tau " << c.tau_s;
    EXPECT_NEAR(m.telemetry().vel_ned_m_s.x, c.step_m_s, 1e-3);
  }
}

TEST(Multicopter, AccelerationNeverExceedsTheLimit) {
  const double limits[] = {3.0, 4.0, 5.0};
  for (double a_max : limits) {
    MulticopterParams p;
    p.max_accel_m_s2 = a_max;
    Multicopter m(p, open_world());
    fly_to_hover(m, 3.0);
    double peak = 0.0;
    Vec3 v0 = m.telemetry().vel_ned_m_s;
    const VelocitySetpoint seq[] = {{10, 0, 0, 0}, {-10, 5, 0, 30}, {0, 0, 0, 0}};
    for (const VelocitySetpoint& sp : seq) {
      ASSERT_EQ(m.set_velocity(sp), Result::accepted);
      for (int i = 0; i < 3000; ++i) {
        m.step(0.002);
        const Vec3 v = m.telemetry().vel_ned_m_s;
        peak = std::max(peak, std::hypot(v.x - v0.x, v.y - v0.y) / 0.002);
        v0 = v;
      }
    }
    EXPECT_LE(peak, a_max * (1.0 + 1e-9));
    EXPECT_GE(peak, 0.99 * a_max);  // the limit is actually reached by these large steps
  }
}

TEST(Multicopter, HorizontalSpeedIsHardLimited) {
  Multicopter m({}, open_world());
  fly_to_hover(m);
  ASSERT_EQ(m.set_velocity({50, 50, 0, 0}), Result::accepted);
  double peak = 0;
  for (int i = 0; i < 500; ++i) {
    m.step(0.02);
    peak = std::max(peak, m.telemetry().ground_speed_m_s());
  }
  EXPECT_LE(peak, 12.0 + 1e-9);
  EXPECT_GT(peak, 11.9);
}

struct FrameCase {
  double heading_deg;
  VelocitySetpoint sp;
  double north_sign, east_sign;  // expected direction of travel (0: no motion on that axis)
};

TEST(Multicopter, BodyVelocityIsRotatedByHeading) {
  const FrameCase cases[] = {
      {0, {2, 0, 0, 0}, 1, 0},    {90, {2, 0, 0, 0}, 0, 1}, {180, {2, 0, 0, 0}, -1, 0},
      {-90, {2, 0, 0, 0}, 0, -1}, {0, {0, 2, 0, 0}, 0, 1},  {90, {0, 2, 0, 0}, -1, 0},
  };
  for (const FrameCase& c : cases) {
    World w = open_world();
    w.start.heading_deg = c.heading_deg;
    Multicopter m({}, w);
    fly_to_hover(m);
    const Vec3 p0 = m.telemetry().pos_ned_m;
    EXPECT_NEAR(m.telemetry().yaw_rad, c.heading_deg * kDegToRad, 1e-9);
    ASSERT_EQ(m.set_velocity(c.sp), Result::accepted);
    run(m, 3.0);
    const Vec3 d = m.telemetry().pos_ned_m - p0;
    EXPECT_NEAR(d.x, c.north_sign * std::fabs(d.x), 1e-9) << c.heading_deg;
    EXPECT_NEAR(d.y, c.east_sign * std::fabs(d.y), 1e-9) << c.heading_deg;
    EXPECT_GT(std::fabs(c.north_sign != 0 ? d.x : d.y), 4.0);
    EXPECT_LT(std::fabs(c.north_sign != 0 ? d.y : d.x), 1e-6);
  }
}

TEST(Multicopter, ForwardFlightTiltsNoseDownAndRightFlightRollsRight) {
  Multicopter m({}, open_world());
  fly_to_hover(m);
  m.set_velocity({3, 0, 0, 0});
  run(m, 0.2);
  EXPECT_LT(m.telemetry().pitch_rad, -0.1);
  EXPECT_NEAR(m.telemetry().roll_rad, 0.0, 1e-9);
  m.set_velocity({3, 3, 0, 0});
  run(m, 0.2);
  EXPECT_GT(m.telemetry().roll_rad, 0.1);
}

TEST(Multicopter, YawRateIsLimitedAndPositiveTurnsClockwise) {
  Multicopter m({}, open_world());
  fly_to_hover(m);
  m.set_velocity({0, 0, 0, 500});
  run(m, 1.0);
  EXPECT_EQ(m.state().setpoint.yaw_rate_deg_s, 120.0);
  EXPECT_NEAR(m.state().yaw_rate_deg_s, 120.0, 0.5);
  m.set_velocity({0, 0, 0, 30});
  Multicopter m2({}, open_world());
  fly_to_hover(m2);
  m2.set_velocity({0, 0, 0, 30});
  run(m2, 2.0);
  EXPECT_GT(m2.telemetry().yaw_rad, 0.8);  // heading increases: clockwise from above (N -> E)
  EXPECT_LT(m2.telemetry().yaw_rad, 60 * kDegToRad);
}

TEST(Multicopter, TakeoffClimbsToAltitudeAndReportsInAir) {
  const double alts[] = {1.0, 2.5, 5.0};
  for (double alt : alts) {
    Multicopter m({}, open_world());
    ASSERT_EQ(m.arm(), Result::accepted);
    ASSERT_EQ(m.takeoff(alt), Result::accepted);
    m.step(0.02);
    EXPECT_EQ(m.telemetry().landed, LandedState::taking_off);
    double t = 0.02, t_done = -1.0;
    for (int i = 0; i < 1000 && t_done < 0; ++i) {
      m.step(0.02);
      t += 0.02;
      if (m.telemetry().landed == LandedState::in_air) t_done = t;
    }
    ASSERT_GT(t_done, 0.0) << alt;
    EXPECT_LT(t_done, alt / 1.0 + 3.0);
    EXPECT_GT(t_done, alt / 1.0 * 0.9);
    run(m, 5.0);
    EXPECT_NEAR(m.telemetry().altitude_m(), alt, 0.02);
    EXPECT_TRUE(m.telemetry().armed);
  }
}

TEST(Multicopter, LandTouchesDownThenAutoDisarms) {
  Multicopter m({}, open_world());
  fly_to_hover(m, 3.0);
  ASSERT_EQ(m.land(), Result::accepted);
  EXPECT_EQ(m.telemetry().landed, LandedState::landing);
  double t = 0.0, t_touch = -1.0, t_disarm = -1.0;
  for (int i = 0; i < 2000 && t_disarm < 0; ++i) {
    m.step(0.01);
    t += 0.01;
    const Telemetry tel = m.telemetry();
    EXPECT_GE(tel.altitude_m(), 0.0);
    if (t_touch < 0 && tel.landed == LandedState::on_ground) {
      t_touch = t;
      EXPECT_TRUE(tel.armed);
    }
    if (t_disarm < 0 && !tel.armed) t_disarm = t;
  }
  ASSERT_GT(t_touch, 0.0);
  EXPECT_NEAR(t_touch, 3.0 / 0.7, 1.5);
  EXPECT_NEAR(t_disarm - t_touch, 2.0, 0.02);
  const auto ev = m.take_events();
  EXPECT_EQ(of_kind(ev, EventKind::touchdown).size(), 1u);
  EXPECT_EQ(of_kind(ev, EventKind::auto_disarmed).size(), 1u);
  EXPECT_TRUE(of_kind(ev, EventKind::collision).empty());  // a gentle landing is no collision
}

TEST(Multicopter, PreflightAutoDisarm) {
  Multicopter m({}, open_world());
  ASSERT_EQ(m.arm(), Result::accepted);
  run(m, 9.9);
  EXPECT_TRUE(m.telemetry().armed);
  run(m, 0.2);
  EXPECT_FALSE(m.telemetry().armed);
}

enum class Setup { disarmed, armed_on_ground, hovering, taking_off, landing };

struct RuleCase {
  Setup setup;
  const char* command;
  Result expected;
};

void prepare(Multicopter& m, Setup s) {
  if (s == Setup::disarmed) return;
  ASSERT_EQ(m.arm(), Result::accepted);
  if (s == Setup::armed_on_ground) return;
  ASSERT_EQ(m.takeoff(3.0), Result::accepted);
  if (s == Setup::taking_off) {
    run(m, 0.5);
    return;
  }
  run(m, 10.0);
  if (s == Setup::landing) {
    ASSERT_EQ(m.land(), Result::accepted);
  }
}

Result issue(Multicopter& m, const std::string& c) {
  if (c == "arm") return m.arm();
  if (c == "disarm") return m.disarm();
  if (c == "force_disarm") return m.disarm(true);
  if (c == "takeoff") return m.takeoff(2.0);
  if (c == "takeoff_nan") return m.takeoff(std::nan(""));
  if (c == "takeoff_0.1") return m.takeoff(0.1);
  if (c == "land") return m.land();
  if (c == "hold") return m.hold();
  if (c == "velocity") return m.set_velocity({1, 0, 0, 0});
  if (c == "velocity_nan") return m.set_velocity({std::nan(""), 0, 0, 0});
  if (c == "gripper_none") return m.gripper(GripperAction::none);
  if (c == "gripper_close") return m.gripper(GripperAction::close);
  ADD_FAILURE() << c;
  return Result::accepted;
}

TEST(Multicopter, CommandRulesGiveTheRightReason) {
  const RuleCase cases[] = {
      {Setup::disarmed, "arm", Result::accepted},
      {Setup::disarmed, "takeoff", Result::denied_not_armed},
      {Setup::disarmed, "land", Result::denied_not_armed},
      {Setup::disarmed, "hold", Result::denied_not_armed},
      {Setup::disarmed, "velocity", Result::denied_not_armed},
      {Setup::disarmed, "disarm", Result::accepted},
      {Setup::disarmed, "gripper_close", Result::accepted},
      {Setup::disarmed, "gripper_none", Result::denied_bad_value},
      {Setup::armed_on_ground, "takeoff", Result::accepted},
      {Setup::armed_on_ground, "takeoff_nan", Result::denied_bad_value},
      {Setup::armed_on_ground, "takeoff_0.1", Result::denied_bad_value},
      {Setup::armed_on_ground, "land", Result::denied_on_ground},
      {Setup::armed_on_ground, "hold", Result::denied_on_ground},
      {Setup::armed_on_ground, "disarm", Result::accepted},
      {Setup::armed_on_ground, "velocity", Result::accepted},
      {Setup::hovering, "takeoff", Result::denied_in_air},
      {Setup::hovering, "disarm", Result::denied_in_air},
      {Setup::hovering, "force_disarm", Result::accepted},
      {Setup::hovering, "arm", Result::accepted},
      {Setup::hovering, "velocity", Result::accepted},
      {Setup::hovering, "velocity_nan", Result::denied_bad_value},
      {Setup::hovering, "land", Result::accepted},
      {Setup::hovering, "hold", Result::accepted},
      {Setup::taking_off, "velocity", Result::denied_busy},
      {Setup::taking_off, "takeoff", Result::denied_in_air},
      {Setup::taking_off, "hold", Result::accepted},
      {Setup::landing, "velocity", Result::denied_busy},
      {Setup::landing, "land", Result::accepted},
      {Setup::landing, "disarm", Result::denied_in_air},
  };
  for (const RuleCase& c : cases) {
    Multicopter m({}, open_world());
    prepare(m, c.setup);
    const std::uint64_t before = m.state().rejected_commands;
    const Result r = issue(m, c.command);
    EXPECT_EQ(r, c.expected) << c.command << " got " << to_string(r);
    EXPECT_EQ(m.state().rejected_commands - before, r == Result::accepted ? 0u : 1u);
  }
}

TEST(Multicopter, CannotArmInTheAirAfterForceDisarm) {
  Multicopter m({}, open_world());
  fly_to_hover(m, 5.0);
  ASSERT_EQ(m.disarm(true), Result::accepted);
  m.step(0.1);
  EXPECT_EQ(m.arm(), Result::denied_in_air);
}

TEST(Multicopter, GroundIsNeverPenetrated) {
  // Descent at full rate in velocity mode, and a free fall after a forced disarm.
  for (bool fall : {false, true}) {
    Multicopter m({}, open_world());
    fly_to_hover(m, 8.0);
    if (fall) {
      ASSERT_EQ(m.disarm(true), Result::accepted);
    } else {
      ASSERT_EQ(m.set_velocity({1, 0, 10, 0}), Result::accepted);
    }
    double min_alt = 1e9;
    for (int i = 0; i < 1000; ++i) {
      m.step(0.01);
      min_alt = std::min(min_alt, m.telemetry().altitude_m());
    }
    EXPECT_GE(min_alt, 0.0);
    EXPECT_EQ(min_alt, 0.0);  // it did reach the ground
    EXPECT_EQ(m.telemetry().landed, LandedState::on_ground);
    const auto hits = of_kind(m.take_events(), EventKind::collision);
    if (fall) {
      ASSERT_EQ(hits.size(), 1u);
      EXPECT_EQ(hits[0].name, "ground");
      EXPECT_GT(hits[0].speed_m_s, 10.0);
    } else {
      EXPECT_TRUE(hits.empty());  // 2 m/s descent is at the hard-landing limit, not above
    }
  }
}

TEST(Multicopter, BatteryDecreasesMonotonicallyWhileFlying) {
  Multicopter m({}, open_world());
  fly_to_hover(m);
  m.set_velocity({5, 0, 0, 20});
  Telemetry prev = m.telemetry();
  for (int i = 0; i < 600; ++i) {
    m.step(0.1);
    const Telemetry t = m.telemetry();
    EXPECT_LT(t.battery_pct, prev.battery_pct);
    prev = t;
  }
  EXPECT_GT(m.current_a(), 15.0);
  EXPECT_LT(m.telemetry().battery_v, 4 * 4.2);
  EXPECT_GT(m.telemetry().battery_v, 4 * 3.5);
}

TEST(Multicopter, BatterySagsUnderLoad) {
  Multicopter a({}, open_world());
  Multicopter b({}, open_world());
  fly_to_hover(b);
  a.step(0.02);
  // Same charge, different current: the flying pack shows a lower terminal voltage.
  MulticopterState s = a.state();
  s.battery.consumed_mah = b.state().battery.consumed_mah;
  a.set_state(s);
  EXPECT_LT(b.telemetry().battery_v, a.telemetry().battery_v - 0.5);
}

Telemetry fly_scripted(const std::vector<double>& slices, std::uint64_t seed) {
  World w = open_world();
  w.wind = {4.0, 45.0, 1.5, 1.0, seed};
  Multicopter m({}, w);
  m.arm();
  m.takeoff(2.0);
  int k = 0;
  for (double dt : slices) {
    if (++k == 300) m.set_velocity({2, 1, -0.2, 15});
    m.step(dt);
  }
  return m.telemetry();
}

bool same_bits(const Telemetry& a, const Telemetry& b) {
  auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return eq(a.pos_ned_m.x, b.pos_ned_m.x) && eq(a.pos_ned_m.y, b.pos_ned_m.y) &&
         eq(a.pos_ned_m.z, b.pos_ned_m.z) && eq(a.vel_ned_m_s.x, b.vel_ned_m_s.x) &&
         eq(a.vel_ned_m_s.y, b.vel_ned_m_s.y) && eq(a.vel_ned_m_s.z, b.vel_ned_m_s.z) &&
         eq(a.roll_rad, b.roll_rad) && eq(a.pitch_rad, b.pitch_rad) && eq(a.yaw_rad, b.yaw_rad) &&
         eq(a.battery_v, b.battery_v) && eq(a.battery_pct, b.battery_pct) && a.now_us == b.now_us &&
         a.landed == b.landed && a.armed == b.armed;
}

TEST(Multicopter, SameInputsGiveBitIdenticalTelemetry) {
  const std::vector<double> slices(1500, 0.01);
  const Telemetry a = fly_scripted(slices, 7), b = fly_scripted(slices, 7);
  EXPECT_TRUE(same_bits(a, b));
  const Telemetry c = fly_scripted(slices, 8);  // another gust seed: another flight
  EXPECT_FALSE(same_bits(a, c));
}

TEST(Multicopter, ResultDoesNotDependOnTimeSlicing) {
  struct Slicing {
    double dt_s;
    int n;
  };
  const Slicing ref{0.1, 1};
  const Slicing others[] = {{0.002, 50}, {0.02, 5}, {0.05, 2}, {0.001, 100}};
  for (const Slicing& o : others) {
    World w = open_world();
    w.wind = {3.0, 200.0, 1.0, 1.5, 3};
    Multicopter a({}, w), b({}, w);
    for (Multicopter* m : {&a, &b}) {
      m->arm();
      m->takeoff(2.0);
    }
    for (int round = 0; round < 60; ++round) {
      if (round == 30) {
        a.set_velocity({3, -1, 0, 20});
        b.set_velocity({3, -1, 0, 20});
      }
      for (int i = 0; i < ref.n; ++i) a.step(ref.dt_s);
      for (int i = 0; i < o.n; ++i) b.step(o.dt_s);
    }
    EXPECT_TRUE(same_bits(a.telemetry(), b.telemetry())) << o.dt_s;
    EXPECT_GT(a.telemetry().altitude_m(), 1.5);
  }
}

TEST(Multicopter, OddSlicesCarryTheRemainder) {
  Multicopter a({}, open_world()), b({}, open_world());
  for (int i = 0; i < 30; ++i) a.step(0.0033);  // 99 ms: 49 substeps, 1 ms pending
  EXPECT_EQ(a.time_us(), 98000);
  a.step(0.001);
  b.step(0.1);
  EXPECT_EQ(a.time_us(), b.time_us());
}

TEST(Multicopter, InvalidDtIsIgnoredAndCounted) {
  Multicopter m({}, open_world());
  m.step(std::nan(""));
  m.step(-1.0);
  m.step(5.0);
  EXPECT_EQ(m.state().clamped_steps, 3u);
  EXPECT_EQ(m.time_us(), 1'000'000);
}

TEST(Multicopter, SteadyWindIsCompensatedAndTiltsIntoIt) {
  World w = open_world();
  w.wind = {5.0, 0.0, 0.0, 2.0, 1};  // from the north: air moves south
  Multicopter m({}, w);
  fly_to_hover(m);
  const Vec3 p0 = m.telemetry().pos_ned_m;
  run(m, 20.0);
  EXPECT_LT(norm(m.telemetry().pos_ned_m - p0), 0.05);  // hold keeps position
  EXPECT_LT(m.telemetry().pitch_rad, -0.05);            // nose into the wind (north)
}

TEST(Multicopter, CriticalBatteryStartsALanding) {
  MulticopterParams p;
  p.battery.initial_pct = 12.0;
  Multicopter m(p, open_world());
  fly_to_hover(m);
  run(m, 60.0);
  const auto ev = m.take_events();
  EXPECT_EQ(of_kind(ev, EventKind::battery_critical).size(), 1u);
  EXPECT_EQ(m.telemetry().landed, LandedState::on_ground);
  EXPECT_EQ(m.arm(), Result::denied_battery_low);
}

TEST(Multicopter, ClimbSetpointOnTheGroundLiftsOff) {
  Multicopter m({}, open_world());
  ASSERT_EQ(m.arm(), Result::accepted);
  ASSERT_EQ(m.set_velocity({0, 0, -1, 0}), Result::accepted);
  run(m, 2.0);
  EXPECT_EQ(m.telemetry().landed, LandedState::in_air);
  EXPECT_GT(m.telemetry().altitude_m(), 1.0);
  ASSERT_EQ(m.set_velocity({0, 0, 1, 0}), Result::accepted);
  run(m, 5.0);
  EXPECT_EQ(m.telemetry().landed, LandedState::on_ground);
}

TEST(Multicopter, InvalidParamsFallBackToDefaults) {
  MulticopterParams p;
  p.max_accel_m_s2 = -1.0;
  p.velocity_tau_s = std::nan("");
  p.max_horizontal_speed_m_s = 0.0;
  const Multicopter m(p, open_world());
  EXPECT_EQ(m.params().max_accel_m_s2, 4.0);
  EXPECT_EQ(m.params().velocity_tau_s, 0.4);
  EXPECT_EQ(m.params().max_horizontal_speed_m_s, 12.0);
}

}  // namespace
}  // namespace g2u::sim
