// What the UAV link's events mean to the console (docs/api.md, "Events"): the event operators see
// and the session records, and the alarm it raises or clears. Pure: the engine broadcasts.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "uav/sim/multicopter.hpp"
#include "uav/uav_link.hpp"

namespace g2u::app {

struct LinkEventView {
  enum class Alarm { none, raise, clear };
  std::string kind;       ///< the event's kind: "autopilot" (a STATUSTEXT) or "uav" (an action's progress)
  nlohmann::json fields;  ///< the event's fields
  Alarm takeoff_failed = Alarm::none;  ///< the takeoff_failed alarm (raised with the event's text)
};

LinkEventView describe_link_event(const uav::LinkEvent& e);

/// The simulator's event (collision, gate passed, ...) as a "sim" event's fields.
nlohmann::json sim_event_fields(const sim::SimEvent& e);

}  // namespace g2u::app
