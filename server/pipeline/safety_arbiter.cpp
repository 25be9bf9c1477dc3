// Safety arbiter: staleness, flight state, limits and altitude hold between intent and command.
#include "g2u/safety_arbiter.hpp"

#include <cmath>

namespace g2u {
namespace {

bool intent_finite(const FlightIntent& i) {
  return std::isfinite(i.forward_m_s) && std::isfinite(i.right_m_s) && std::isfinite(i.yaw_rate_deg_s) &&
         std::isfinite(i.altitude_step_m);
}

double age_ms(TimeUs now_us, TimeUs then_us) { return static_cast<double>(now_us - then_us) * 1e-3; }

}  // namespace

SafetyArbiter::SafetyArbiter(const SafetyArbiterParams& params) : params_(params) {}

bool SafetyArbiter::glove_fresh(TimeUs frame_us, TimeUs now_us, const SafetyArbiterParams& p) {
  const double age = age_ms(now_us, frame_us);
  return age <= p.stale_after_ms && age >= -p.stale_after_ms;  // a frame "from the future" is a bug
}

bool SafetyArbiter::glove_fresh(const SafetyInput& in, TimeUs now_us, const SafetyArbiterParams& p) {
  return in.has_intent && glove_fresh(in.frame_now_us, now_us, p);
}

double SafetyArbiter::gap_scale(const SafetyInput& in, TimeUs now_us, const SafetyArbiterParams& p) {
  if (!glove_fresh(in, now_us, p)) return 0.0;
  // In microseconds, so a gap of exactly ramp_after_ms or zero_after_ms falls on the documented side.
  const auto age_us = static_cast<double>(now_us - in.frame_now_us);
  const double ramp_us = p.ramp_after_ms * 1000.0, zero_us = p.zero_after_ms * 1000.0;
  if (age_us <= ramp_us) return 1.0;
  if (age_us >= zero_us) return 0.0;
  return (zero_us - age_us) / (zero_us - ramp_us);
}

bool SafetyArbiter::link_lost(const Telemetry& t, TimeUs now_us, const SafetyArbiterParams& p) {
  return !t.link_ok || age_ms(now_us, t.now_us) > p.telemetry_timeout_ms;
}

bool SafetyArbiter::new_frame(const SafetyInput& in) const {
  return !state_.have_applied || in.glove_t_us != state_.applied_glove_t_us ||
         in.frame_now_us != state_.applied_frame_now_us;
}

SafetyOutput SafetyArbiter::update(const SafetyInput& in, const Telemetry& tel, TimeUs now_us) {
  SafetyOutput out;
  SafetyAlarms& a = out.alarms;
  FlightCommand& c = out.command;
  c.now_us = now_us;
  const bool fresh = glove_fresh(in, now_us, params_);
  const bool lost = link_lost(tel, now_us, params_);
  const bool flying = tel.armed && tel.landed == LandedState::in_air && !lost;
  a.glove_stale = !fresh;
  a.gap_scale = gap_scale(in, now_us, params_);
  a.glove_gap = fresh && a.gap_scale < 1.0;
  a.uav_link_lost = lost;
  a.stale_action = params_.stale_action;
  c.glove_fresh = fresh;

  // Stale action: only while flying, once the glove has been silent long enough (or never spoke).
  const bool long_stale =
      !fresh && (!in.has_intent || age_ms(now_us, in.frame_now_us) > params_.stale_action_after_ms);
  a.stale_action_requested = long_stale && tel.armed && tel.landed == LandedState::in_air;
  a.stale_action_edge = a.stale_action_requested && !state_.stale_action_active;
  state_.stale_action_active = a.stale_action_requested;

  const bool is_new = fresh && new_frame(in);
  const bool valid = intent_finite(in.intent);
  if (is_new && !valid) ++state_.rejected_intents;
  a.rejected_input = fresh && !valid;
  const FlightIntent intent = valid ? in.intent : FlightIntent{};
  if (is_new) {
    state_.have_applied = true;
    state_.applied_glove_t_us = in.glove_t_us;
    state_.applied_frame_now_us = in.frame_now_us;
    c.gripper = intent.gripper;  // passed once per frame, in the air or not
  }

  const double alt = tel.altitude_m();
  c.motion_enabled =
      flying && fresh && (in.reference_set || !params_.require_reference) && std::isfinite(alt);
  if (!c.motion_enabled) {
    state_.target_valid = false;  // re-synchronised to the altitude when motion resumes
    c.altitude_target_m = std::isfinite(alt) ? alt : 0.0;
    return out;
  }
  if (!state_.target_valid) {
    state_.altitude_target_m = clamp(alt, params_.min_alt_m, params_.max_alt_m);
    state_.target_valid = true;
  }
  if (is_new && intent.altitude_step_m != 0.0) {
    state_.altitude_target_m =
        clamp(state_.altitude_target_m + intent.altitude_step_m, params_.min_alt_m, params_.max_alt_m);
  }
  limit_motion(intent, alt, out);
  if (a.gap_scale < 1.0) {  // a glove gap: ramp the velocity down (exactly zero at the end)
    const double k = a.gap_scale;
    c.forward_m_s = k > 0.0 ? c.forward_m_s * k : 0.0;
    c.right_m_s = k > 0.0 ? c.right_m_s * k : 0.0;
    c.yaw_rate_deg_s = k > 0.0 ? c.yaw_rate_deg_s * k : 0.0;
  }
  return out;
}

void SafetyArbiter::limit_motion(const FlightIntent& intent, double alt, SafetyOutput& out) {
  FlightCommand& c = out.command;
  const double max_speed = std::fmax(0.0, params_.max_speed_m_s);
  const double max_yaw = std::fmax(0.0, params_.max_yaw_rate_deg_s);
  double f = intent.forward_m_s, r = intent.right_m_s;
  const double speed = std::hypot(f, r);
  bool limited = false;
  if (speed > max_speed) {
    f = speed > 0.0 ? f * max_speed / speed : 0.0;
    r = speed > 0.0 ? r * max_speed / speed : 0.0;
    limited = true;
  }
  c.forward_m_s = f;
  c.right_m_s = r;
  c.yaw_rate_deg_s = clamp(intent.yaw_rate_deg_s, -max_yaw, max_yaw);
  limited = limited || c.yaw_rate_deg_s != intent.yaw_rate_deg_s;
  c.altitude_target_m = state_.altitude_target_m;
  c.down_m_s = clamp(-params_.alt_gain_1_s * (state_.altitude_target_m - alt),
                     -std::fmax(0.0, params_.max_climb_m_s), std::fmax(0.0, params_.max_descent_m_s));
  out.alarms.limited = limited;
  if (limited) ++state_.limited_commands;
}

TakeoffCheck takeoff_allowed(bool reference_set, bool glove_fresh, double alt_m, const Telemetry& tel,
                             TimeUs now_us, const SafetyArbiterParams& p) {
  TakeoffRefusal r = TakeoffRefusal::none;
  if (!reference_set)
    r = TakeoffRefusal::no_reference;
  else if (!glove_fresh)
    r = TakeoffRefusal::glove_stale;
  else if (SafetyArbiter::link_lost(tel, now_us, p))
    r = TakeoffRefusal::uav_link_lost;
  else if (tel.landed == LandedState::in_air || tel.landed == LandedState::taking_off)
    r = TakeoffRefusal::already_flying;
  else if (!std::isfinite(alt_m) || alt_m < p.min_alt_m || alt_m > p.max_alt_m)
    r = TakeoffRefusal::altitude_out_of_limits;
  return TakeoffCheck{r == TakeoffRefusal::none, r, r == TakeoffRefusal::none ? "" : to_string(r)};
}

const char* to_string(TakeoffRefusal r) {
  switch (r) {
    case TakeoffRefusal::none:
      return "";
    case TakeoffRefusal::no_reference:
      return "no reference pose: press Reset pose first";
    case TakeoffRefusal::glove_stale:
      return "no fresh glove data";
    case TakeoffRefusal::uav_link_lost:
      return "UAV link lost";
    case TakeoffRefusal::already_flying:
      return "the UAV is already flying";
    case TakeoffRefusal::altitude_out_of_limits:
      return "takeoff altitude outside the altitude limits";
  }
  return "";
}

const char* to_string(StaleAction a) { return a == StaleAction::land ? "land" : "hold"; }

}  // namespace g2u
