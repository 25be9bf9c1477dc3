// Grip and flick gesture recognition with debounced hysteresis levels (see g2u/gestures.hpp).
#include "g2u/gestures.hpp"

#include <cmath>

namespace g2u {
namespace {

double ms_between(std::uint64_t later_us, std::uint64_t earlier_us) {
  return later_us >= earlier_us ? static_cast<double>(later_us - earlier_us) * 1e-3 : 0.0;
}

/// Feeds a raw level; returns true when the accepted (debounced) level changed.
bool debounce(DebouncedLevel& d, ClosureLevel raw, std::uint64_t t_us, double debounce_ms) {
  if (raw != d.candidate) {
    d.candidate = raw;
    d.candidate_since_us = t_us;
  }
  if (d.candidate == d.level || ms_between(t_us, d.candidate_since_us) < debounce_ms) return false;
  d.level = d.candidate;
  d.since_us = d.candidate_since_us;
  return true;
}

}  // namespace

Gestures::Gestures(const GesturesParams& params) : params_(params) {}

ClosureLevel Gestures::level_of(const HandPose& pose, unsigned mask, double open_closure,
                                double close_closure) {
  double lo = 1.0, hi = 0.0;
  bool any = false;
  for (int i = 0; i < kFingerCount; ++i) {
    if (!((mask >> i) & 1u)) continue;
    const FingerState& f = pose.fingers[i];
    if (!f.present || !std::isfinite(f.closure)) return ClosureLevel::unknown;
    lo = std::fmin(lo, f.closure);
    hi = std::fmax(hi, f.closure);
    any = true;
  }
  if (!any) return ClosureLevel::unknown;
  if (hi <= open_closure) return ClosureLevel::open;
  if (lo >= close_closure) return ClosureLevel::closed;
  return ClosureLevel::between;
}

void Gestures::suppress() {
  state_.grip = {};
  state_.flick = {};
  state_.flick_phase = GesturesState::Flick::unarmed;
  state_.pending_first = false;
  state_.second_flick = false;
}

GestureEvents Gestures::update(const HandPose& pose) {
  GestureEvents out;
  if (state_.have_time && pose.t_us < state_.last_t_us) {
    ++state_.rejected;
    return out;
  }
  state_.have_time = true;
  state_.last_t_us = pose.t_us;
  if (pose.finger_lock) {
    ++state_.suppressed;
    suppress();
    return out;
  }
  if (level_of(pose, params_.grip_fingers | params_.flick_fingers, 0.0, 1.0) == ClosureLevel::unknown) {
    ++state_.absent;  // a needed finger is missing: its detector starts over
  }
  update_grip(pose, out);
  update_flick(pose, out);
  return out;
}

void Gestures::update_grip(const HandPose& pose, GestureEvents& out) {
  const ClosureLevel raw =
      level_of(pose, params_.grip_fingers, params_.grip_open_closure, params_.grip_close_closure);
  if (raw == ClosureLevel::unknown) {
    state_.grip = {};
    return;
  }
  debounce(state_.grip, raw, pose.t_us, params_.debounce_ms);
  const double held_ms = ms_between(pose.t_us, state_.grip.since_us);
  if (state_.grip.level == ClosureLevel::closed && !state_.gripper_closed &&
      held_ms >= params_.grip_close_min_ms) {
    out.push(GestureKind::gripper_close, pose.t_us);
    state_.gripper_closed = true;
  } else if (state_.grip.level == ClosureLevel::open && state_.gripper_closed &&
             held_ms >= params_.grip_open_min_ms) {
    out.push(GestureKind::gripper_open, pose.t_us);
    state_.gripper_closed = false;
  }
}

void Gestures::update_flick(const HandPose& pose, GestureEvents& out) {
  using Flick = GesturesState::Flick;
  const ClosureLevel raw =
      level_of(pose, params_.flick_fingers, params_.flick_open_closure, params_.flick_close_closure);
  if (raw == ClosureLevel::unknown) {
    state_.flick = {};
    state_.flick_phase = Flick::unarmed;
    state_.pending_first = false;
    state_.second_flick = false;
    return;
  }
  const ClosureLevel before = state_.flick.level;
  if (debounce(state_.flick, raw, pose.t_us, params_.debounce_ms))
    flick_level_changed(before, state_.flick, out);

  const std::uint64_t t = pose.t_us;
  if (state_.flick_phase == Flick::unarmed && state_.flick.level == ClosureLevel::open &&
      ms_between(t, state_.flick.since_us) >= params_.flick_rest_min_ms) {
    state_.flick_phase = Flick::armed;
  } else if (state_.flick_phase == Flick::in_flick &&
             ms_between(t, state_.flick_start_us) > params_.flick_max_ms) {
    state_.flick_phase = Flick::unarmed;  // a long closure (grip or hold): never a flick, drop a pending one
    state_.pending_first = false;
    state_.second_flick = false;
  }
  if (state_.pending_first && state_.flick_phase != Flick::in_flick &&
      ms_between(t, state_.pending_end_us) > params_.double_window_ms) {
    out.push(GestureKind::altitude_up, t);
    state_.pending_first = false;
  }
}

void Gestures::flick_level_changed(ClosureLevel from, const DebouncedLevel& now, GestureEvents& out) {
  using Flick = GesturesState::Flick;
  GesturesState& s = state_;
  if (now.level == ClosureLevel::open && s.flick_phase == Flick::in_flick) {
    const double dur_ms = ms_between(now.since_us, s.flick_start_us);
    const bool valid =
        s.flick_reached_closed && dur_ms >= params_.flick_min_ms && dur_ms <= params_.flick_max_ms;
    if (valid && s.second_flick) {
      out.push(GestureKind::altitude_down, s.last_t_us);  // recognised now
      s.pending_first = false;
      s.second_flick = false;
      s.flick_phase = Flick::unarmed;  // rest again before the next gesture
    } else if (valid) {
      s.pending_first = true;
      s.pending_end_us = now.since_us;
      s.flick_phase = Flick::armed;  // a second flick may follow
    } else {
      s.second_flick = false;  // a partial or too short closure: not a flick, nothing changes
      s.flick_phase = Flick::armed;
    }
    return;
  }
  if (from == ClosureLevel::open && s.flick_phase == Flick::armed) {
    s.second_flick =
        s.pending_first && ms_between(now.since_us, s.pending_end_us) <= params_.double_window_ms;
    s.flick_phase = Flick::in_flick;
    s.flick_start_us = now.since_us;
    s.flick_reached_closed = false;
  }
  if (now.level == ClosureLevel::closed && s.flick_phase == Flick::in_flick) s.flick_reached_closed = true;
}

const char* Gestures::in_progress() const {
  const GesturesState& st = state_;
  if (st.flick_phase == GesturesState::Flick::in_flick || st.pending_first) return "altitude_step";
  if (st.grip.candidate == ClosureLevel::closed && !st.gripper_closed) return "gripper_close";
  if (st.grip.level == ClosureLevel::closed && !st.gripper_closed) return "gripper_close";
  if (st.grip.candidate == ClosureLevel::open && st.gripper_closed) return "gripper_open";
  if (st.grip.level == ClosureLevel::open && st.gripper_closed) return "gripper_open";
  return nullptr;
}

}  // namespace g2u
