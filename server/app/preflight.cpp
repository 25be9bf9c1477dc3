// The go/no-go checklist from the glove's and the vehicle's facts.
#include "app/preflight.hpp"

#include <cmath>
#include <cstdio>

namespace g2u::app {

using uav::Check;

const PreflightItem* Preflight::first_failure() const {
  for (const PreflightItem& i : items) {
    if (i.state == Check::fail) return &i;
  }
  return nullptr;
}

Preflight assess_preflight(const PreflightInputs& in) {
  Preflight p;
  char b[64];
  auto add = [&p](const char* id, const char* label, Check state, std::string detail) {
    p.items.push_back({id, label, state, std::move(detail)});
  };
  std::snprintf(b, sizeof b, "%.0f Hz", in.glove_rate_hz);
  add("glove_fresh", "Glove streaming", in.glove_fresh ? Check::ok : Check::fail,
      in.glove_fresh ? b : "no fresh glove frames");
  add("glove_calibrated", "Glove calibrated", in.glove_calibrated ? Check::ok : Check::unknown,
      in.glove_calibrated ? "operator profile loaded"
                          : "no calibration profile: defaults in use (run the calibration wizard)");
  add("reference_set", "Reference pose set", in.reference_set ? Check::ok : Check::fail,
      in.reference_set ? "set" : "press Reset pose with the hand in its neutral pose");
  add("uav_link", "UAV link", in.link_ok ? Check::ok : Check::fail,
      in.link_ok ? in.link_detail : "no telemetry from the UAV");
  const uav::VehicleStatus& v = in.vehicle;
  add("prearm", "Autopilot pre-arm checks", v.prearm.state, v.prearm.detail);
  add("estimator", "Position estimate", v.estimator.state, v.estimator.detail);
  add("home", "Home position", v.home.state, v.home.detail);
  add("gps", "GPS fix", v.gps.state, v.gps.detail);
  if (!std::isfinite(in.battery_pct)) {
    add("battery", "Battery", Check::unknown, "not reported");
  } else {
    std::snprintf(b, sizeof b, "%.0f %%%s", in.battery_pct,
                  in.battery_pct < kMinTakeoffBatteryPct ? " (below 20 %)" : "");
    add("battery", "Battery", in.battery_pct < kMinTakeoffBatteryPct ? Check::fail : Check::ok, b);
  }
  add("armed", "Armed", in.armed ? Check::ok : Check::unknown,
      in.armed ? "armed" : "not armed: Arm before Takeoff");
  p.go = p.first_failure() == nullptr;
  return p;
}

}  // namespace g2u::app
