// FlightFlow: takeoff completion and failures, landing, phases from telemetry; explicit time.
#include "uav/mavlink/flight_flow.hpp"

#include <gtest/gtest.h>

namespace g2u::mavlink {
namespace {

constexpr TimeUs kS = 1'000'000;

FlightFacts facts(bool armed, LandedState landed, double height) {
  FlightFacts f;
  f.link_ok = true;
  f.armed = armed;
  f.landed = landed;
  f.height_m = height;
  return f;
}

TEST(FlightFlow, TakeoffCompletesAtNinetyPercentOfTheTarget) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.0, facts(true, LandedState::on_ground, 0.0), 0);
  EXPECT_EQ(flow.phase(), FlightPhase::taking_off);
  EXPECT_EQ(flow.takeoff_state(), TakeoffState::requested);
  flow.takeoff_answered(true, "", 100'000, ev);
  EXPECT_EQ(flow.takeoff_state(), TakeoffState::climbing);
  flow.update(facts(true, LandedState::taking_off, 1.0), 2 * kS, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::taking_off);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, FlowEventKind::takeoff_climbing);
  EXPECT_EQ(flow.detail(), "climbing: 1.0 m of 2.0 m");
  flow.update(facts(true, LandedState::in_air, 1.79), 3 * kS, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::taking_off) << "1.79 m is below 90 % of 2 m";
  flow.update(facts(true, LandedState::in_air, 1.8), 3 * kS + 1, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::flying);
  EXPECT_EQ(flow.takeoff_state(), TakeoffState::complete);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, FlowEventKind::takeoff_complete);
  EXPECT_EQ(ev[1].message, "takeoff complete at 1.8 m (target 2.0 m)");
}

TEST(FlightFlow, AutopilotSayingDoneCompletesIt) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.5, facts(true, LandedState::on_ground, 0.0), 0);
  flow.takeoff_answered(true, "", 0, ev);
  FlightFacts f = facts(true, LandedState::in_air, 2.0);
  f.autopilot_takeoff_done = true;  // PX4: AUTO.TAKEOFF -> AUTO.LOITER
  flow.update(f, kS, ev);
  EXPECT_EQ(flow.takeoff_state(), TakeoffState::complete);
}

TEST(FlightFlow, NoClimbWithinTheTimeoutFails) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.0, facts(true, LandedState::on_ground, 0.02), 0);
  flow.takeoff_answered(true, "", kS, ev);
  EXPECT_EQ(flow.next_deadline_us(), 6 * kS + 1);
  flow.update(facts(true, LandedState::on_ground, 0.1), 6 * kS, ev);
  EXPECT_TRUE(ev.empty()) << "the deadline is not past yet";
  flow.update(facts(true, LandedState::on_ground, 0.1), 6 * kS + 1, ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, FlowEventKind::takeoff_failed);
  EXPECT_EQ(ev[0].message, "takeoff failed: no climb within 5 s of the accepted takeoff (at 0.1 m)");
  EXPECT_EQ(flow.phase(), FlightPhase::ground);
  EXPECT_EQ(flow.takeoff_state(), TakeoffState::failed);
}

TEST(FlightFlow, DisarmDuringTakeoffFails) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.0, facts(true, LandedState::on_ground, 0.0), 0);
  flow.takeoff_answered(true, "", 0, ev);
  flow.update(facts(false, LandedState::on_ground, 0.0), 2 * kS, ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].message, "takeoff failed: the vehicle disarmed (at 0.0 m)");
}

TEST(FlightFlow, RefusedTakeoffFailsWithTheReason) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.0, facts(true, LandedState::on_ground, 0.0), 0);
  flow.takeoff_answered(false, "takeoff refused: not in GUIDED (MAV_RESULT_FAILED)", 10, ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, FlowEventKind::takeoff_failed);
  EXPECT_EQ(flow.detail(), "takeoff refused: not in GUIDED (MAV_RESULT_FAILED)");
  EXPECT_EQ(flow.phase(), FlightPhase::ground);
}

TEST(FlightFlow, StuckBelowTheTargetFailsInTheAirAndHandsControlOver) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.takeoff_requested(2.0, facts(true, LandedState::on_ground, 0.0), 0);
  flow.takeoff_answered(true, "", 0, ev);
  flow.update(facts(true, LandedState::in_air, 1.0), kS, ev);  // climbing
  const TimeUs limit = 5 * kS + 8 * kS;                        // 5 s + 2 m / 0.25 m/s
  flow.update(facts(true, LandedState::in_air, 1.2), limit, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::taking_off);
  flow.update(facts(true, LandedState::in_air, 1.2), limit + 1, ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].message, "takeoff failed: 1.2 m of 2.0 m after 13 s");
  EXPECT_EQ(flow.phase(), FlightPhase::flying);
}

TEST(FlightFlow, LandingEndsOnTheGroundAndCanBeAborted) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.update(facts(true, LandedState::in_air, 3.0), 0, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::flying) << "flying already when the console came";
  flow.land_requested(kS);
  EXPECT_EQ(flow.phase(), FlightPhase::landing);
  flow.landing_aborted();
  EXPECT_EQ(flow.phase(), FlightPhase::flying);
  flow.land_requested(2 * kS);
  flow.update(facts(true, LandedState::landing, 1.0), 3 * kS, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::landing);
  flow.update(facts(true, LandedState::on_ground, 0.0), 4 * kS, ev);
  EXPECT_EQ(flow.phase(), FlightPhase::ground);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, FlowEventKind::landed);
}

TEST(FlightFlow, VehicleLandingByItselfIsALanding) {
  FlightFlow flow;
  std::vector<FlowEvent> ev;
  flow.update(facts(true, LandedState::in_air, 3.0), 0, ev);
  flow.update(facts(true, LandedState::landing, 2.0), kS, ev);  // e.g. a battery failsafe
  EXPECT_EQ(flow.phase(), FlightPhase::landing);
}

}  // namespace
}  // namespace g2u::mavlink
