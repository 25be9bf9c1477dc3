// The UAV link's events as console events: kinds, fields and the takeoff_failed alarm.
#include "app/link_events.hpp"

#include <gtest/gtest.h>

namespace g2u::app {
namespace {

using Kind = uav::LinkEvent::Kind;
using Alarm = LinkEventView::Alarm;

TEST(LinkEvents, AutopilotTextKeepsItsSeverity) {
  const LinkEventView v = describe_link_event({Kind::autopilot_text, 4, "PreArm: Need Position Estimate"});
  EXPECT_EQ(v.kind, "autopilot");
  EXPECT_EQ(v.fields["severity"], 4);
  EXPECT_EQ(v.fields["severity_name"], severity_name(4));
  EXPECT_EQ(v.fields["text"], "PreArm: Need Position Estimate");
  EXPECT_EQ(v.takeoff_failed, Alarm::none);
}

TEST(LinkEvents, TakeoffProgressAndTheAlarm) {
  struct Row {
    Kind kind;
    const char* action;
    const char* result;
    Alarm alarm;
  };
  const Row rows[] = {
      {Kind::takeoff_climbing, "takeoff", "climbing", Alarm::none},
      {Kind::takeoff_complete, "takeoff", "complete", Alarm::clear},
      {Kind::takeoff_failed, "takeoff", "failed", Alarm::raise},
      {Kind::landed, "land", "landed", Alarm::none},
  };
  for (const Row& r : rows) {
    const LinkEventView v = describe_link_event({r.kind, 6, "detail text"});
    EXPECT_EQ(v.kind, "uav") << r.result;
    EXPECT_EQ(v.fields["action"], r.action) << r.result;
    EXPECT_EQ(v.fields["result"], r.result);
    EXPECT_EQ(v.fields["message"], "detail text") << r.result;
    EXPECT_EQ(v.takeoff_failed, r.alarm) << r.result;
  }
}

TEST(LinkEvents, SimEventFields) {
  sim::SimEvent e;
  e.kind = sim::EventKind::gate_passed;
  e.name = "gate1";
  e.pos_ned_m = {1, 2, -3};
  e.speed_m_s = 2.5;
  e.direction = -1;
  const nlohmann::json j = sim_event_fields(e);
  EXPECT_EQ(j["event"], sim::to_string(sim::EventKind::gate_passed));
  EXPECT_EQ(j["name"], "gate1");
  EXPECT_EQ(j["pos_ned_m"], nlohmann::json::array({1.0, 2.0, -3.0}));
  EXPECT_EQ(j["speed_m_s"], 2.5);
  EXPECT_EQ(j["direction"], -1);
}

}  // namespace
}  // namespace g2u::app
