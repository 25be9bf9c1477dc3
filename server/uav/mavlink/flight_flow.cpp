// Flight phases on a real autopilot: takeoff completion and failure, landing, taking control.
#include "uav/mavlink/flight_flow.hpp"

#include <cmath>
#include <cstdio>

namespace g2u::mavlink {
namespace {

constexpr TimeUs kNever = std::numeric_limits<TimeUs>::max();

std::string metres(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f m", m);
  return b;
}

bool airborne(LandedState s) { return s == LandedState::in_air || s == LandedState::taking_off; }

}  // namespace

const char* to_string(FlightPhase p) {
  switch (p) {
    case FlightPhase::ground:
      return "ground";
    case FlightPhase::taking_off:
      return "taking_off";
    case FlightPhase::flying:
      return "flying";
    case FlightPhase::landing:
      return "landing";
  }
  return "unknown";
}

const char* to_string(TakeoffState s) {
  switch (s) {
    case TakeoffState::none:
      return "none";
    case TakeoffState::requested:
      return "requested";
    case TakeoffState::climbing:
      return "climbing";
    case TakeoffState::complete:
      return "complete";
    case TakeoffState::failed:
      return "failed";
  }
  return "unknown";
}

void FlightFlow::takeoff_requested(double target_m, const FlightFacts& f, TimeUs now_us) {
  (void)now_us;
  phase_ = FlightPhase::taking_off;
  takeoff_ = TakeoffState::requested;
  target_m_ = target_m;
  start_height_m_ = std::isfinite(f.height_m) ? f.height_m : 0.0;
  best_height_m_ = start_height_m_;
  climb_reported_ = false;
  accepted_us_ = 0;
  detail_ = "takeoff to " + metres(target_m) + " requested";
}

void FlightFlow::takeoff_answered(bool accepted, const std::string& why, TimeUs now_us,
                                  std::vector<FlowEvent>& out) {
  if (takeoff_ != TakeoffState::requested) return;
  if (accepted) {
    takeoff_ = TakeoffState::climbing;
    accepted_us_ = now_us;
    detail_ = "climbing to " + metres(target_m_);
    return;
  }
  FlightFacts none;
  fail(why, none, out);
}

void FlightFlow::land_requested(TimeUs now_us) {
  (void)now_us;
  phase_ = FlightPhase::landing;
  if (takeoff_ == TakeoffState::requested || takeoff_ == TakeoffState::climbing) {
    takeoff_ = TakeoffState::none;  // the operator chose to land instead
  }
  detail_ = "landing";
}

void FlightFlow::landing_aborted() {
  if (phase_ != FlightPhase::landing) return;
  phase_ = FlightPhase::flying;
  detail_ = "";
}

void FlightFlow::reset() {
  phase_ = FlightPhase::ground;
  if (takeoff_ == TakeoffState::requested || takeoff_ == TakeoffState::climbing)
    takeoff_ = TakeoffState::none;
  detail_.clear();
}

void FlightFlow::fail(const std::string& why, const FlightFacts& f, std::vector<FlowEvent>& out) {
  takeoff_ = TakeoffState::failed;
  phase_ = f.armed && airborne(f.landed) ? FlightPhase::flying : FlightPhase::ground;
  detail_ = why;
  out.push_back({FlowEventKind::takeoff_failed, why});
}

void FlightFlow::complete(const FlightFacts& f, std::vector<FlowEvent>& out) {
  takeoff_ = TakeoffState::complete;
  phase_ = FlightPhase::flying;
  detail_ = "takeoff complete at " + metres(std::isfinite(f.height_m) ? f.height_m : target_m_) +
            " (target " + metres(target_m_) + ")";
  out.push_back({FlowEventKind::takeoff_complete, detail_});
}

void FlightFlow::update(const FlightFacts& f, TimeUs now_us, std::vector<FlowEvent>& out) {
  if (!f.link_ok) return;  // nothing is known; the link-loss alarm speaks
  switch (phase_) {
    case FlightPhase::ground:
      // Flying already (the console started, or the link came back, mid-flight).
      if (f.armed && f.landed == LandedState::in_air) phase_ = FlightPhase::flying;
      return;
    case FlightPhase::flying:
      if (!f.armed || f.landed == LandedState::on_ground)
        phase_ = FlightPhase::ground;
      else if (f.landed == LandedState::landing)
        phase_ = FlightPhase::landing;  // its own landing
      return;
    case FlightPhase::landing:
      if (!f.armed || f.landed == LandedState::on_ground) {
        phase_ = FlightPhase::ground;
        detail_ = "landed";
        out.push_back({FlowEventKind::landed, "landed"});
      }
      return;
    case FlightPhase::taking_off:
      break;
  }
  if (takeoff_ != TakeoffState::climbing) return;  // waiting for the ACK
  if (std::isfinite(f.height_m) && f.height_m > best_height_m_) best_height_m_ = f.height_m;
  if (!f.armed) {
    fail("takeoff failed: the vehicle disarmed (at " + metres(best_height_m_) + ")", f, out);
    return;
  }
  if ((std::isfinite(f.height_m) && f.height_m >= p_.complete_fraction * target_m_) ||
      f.autopilot_takeoff_done) {
    complete(f, out);
    return;
  }
  const double climbed = best_height_m_ - start_height_m_;
  if (!climb_reported_ && climbed >= p_.climb_min_m) {
    climb_reported_ = true;
    out.push_back({FlowEventKind::takeoff_climbing, "climbing"});
  }
  if (std::isfinite(f.height_m)) {
    detail_ = "climbing: " + metres(f.height_m) + " of " + metres(target_m_);
  }
  const TimeUs since = now_us - accepted_us_;
  if (!climb_reported_ && since > p_.climb_timeout_us) {
    fail("takeoff failed: no climb within " + std::to_string(p_.climb_timeout_us / 1'000'000) +
             " s of the accepted takeoff (at " + metres(best_height_m_) + ")",
         f, out);
    return;
  }
  const auto limit_us = p_.climb_timeout_us + static_cast<TimeUs>(target_m_ / p_.min_climb_rate_m_s * 1e6);
  if (since > limit_us) {
    fail("takeoff failed: " + metres(best_height_m_) + " of " + metres(target_m_) + " after " +
             std::to_string(since / 1'000'000) + " s",
         f, out);
  }
}

TimeUs FlightFlow::next_deadline_us() const {
  if (phase_ != FlightPhase::taking_off || takeoff_ != TakeoffState::climbing) return kNever;
  return accepted_us_ +
         (climb_reported_ ? p_.climb_timeout_us + static_cast<TimeUs>(target_m_ / p_.min_climb_rate_m_s * 1e6)
                          : p_.climb_timeout_us) +
         1;
}

}  // namespace g2u::mavlink
