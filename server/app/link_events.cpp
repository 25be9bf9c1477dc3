// The UAV link's events as console events (link_events.hpp).
#include "app/link_events.hpp"

namespace g2u::app {

namespace {

LinkEventView action_event(const char* action, const char* result, const std::string& message) {
  return {"uav", {{"action", action}, {"result", result}, {"message", message}}, LinkEventView::Alarm::none};
}

}  // namespace

LinkEventView describe_link_event(const uav::LinkEvent& e) {
  using Kind = uav::LinkEvent::Kind;
  switch (e.kind) {
    case Kind::autopilot_text:
      return {"autopilot",
              {{"severity", e.severity}, {"severity_name", severity_name(e.severity)}, {"text", e.text}},
              LinkEventView::Alarm::none};
    case Kind::takeoff_climbing:
      return action_event("takeoff", "climbing", e.text);
    case Kind::takeoff_complete: {
      LinkEventView v = action_event("takeoff", "complete", e.text);
      v.takeoff_failed = LinkEventView::Alarm::clear;
      return v;
    }
    case Kind::takeoff_failed: {
      LinkEventView v = action_event("takeoff", "failed", e.text);
      v.takeoff_failed = LinkEventView::Alarm::raise;
      return v;
    }
    case Kind::landed:
      return action_event("land", "landed", e.text);
  }
  return action_event("unknown", "unknown", e.text);
}

nlohmann::json sim_event_fields(const sim::SimEvent& e) {
  return {{"event", sim::to_string(e.kind)},
          {"name", e.name},
          {"pos_ned_m", {e.pos_ned_m.x, e.pos_ned_m.y, e.pos_ned_m.z}},
          {"speed_m_s", e.speed_m_s},
          {"direction", e.direction}};
}

}  // namespace g2u::app
