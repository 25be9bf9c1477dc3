// Reference pose: Reset pose (button edge or request), Zero-back alignment, Finger Lock.
#include "g2u/reference_pose.hpp"

#include <cmath>

namespace g2u {
namespace {

std::int64_t signed_diff_us(std::uint64_t a, std::uint64_t b) { return static_cast<std::int64_t>(a - b); }

}  // namespace

ReferencePose::ReferencePose(const ReferencePoseParams& params) : params_(params) {}

HandAttitude ReferencePose::attitude_of(Quat q_rel) {
  const Euler e = to_euler(q_rel);
  return {e.pitch_rad * kRadToDeg, e.roll_rad * kRadToDeg, e.yaw_rad * kRadToDeg};
}

bool ReferencePose::outside_deadzone(const HandAttitude& a, const ReferencePoseParams& p) {
  return std::fabs(a.tilt_forward_deg) > p.deadzone_tilt_deg ||
         std::fabs(a.tilt_right_deg) > p.deadzone_tilt_deg || std::fabs(a.yaw_left_deg) > p.deadzone_yaw_deg;
}

void ReferencePose::set_reference(Quat ref_q) {
  if (!is_finite(ref_q) || norm(ref_q) < 0.5) {
    ++state_.counters.rejected_q;
    return;
  }
  state_.ref_q = normalized(ref_q);
  state_.reference_set = true;
  ++state_.counters.resets;
}

bool ReferencePose::reset_edge(const ReferencePoseInput& in) const {
  // The first frame is the baseline: a button held while the console starts is not a press.
  return state_.have_frame && (in.btn & 1u) && !(state_.last_btn & 1u);
}

void ReferencePose::update_still(const ReferencePoseInput& in, double dt_s) {
  const Vec3 bias = is_finite(in.wrist_bias_deg_s) ? in.wrist_bias_deg_s : Vec3{};
  const Vec3 rate = in.wrist_rate_deg_s - bias;
  if (!is_finite(rate)) {
    state_.still = false;
    return;
  }
  // Tremor (8-12 Hz, zero mean) is not movement: judge the rate below its band. A gap or the first
  // frame starts the filter at the current rate.
  if (!state_.still_filter_set || dt_s <= 0.0 || params_.still_filter_hz <= 0.0) {
    state_.still_lp1_deg_s = rate;
    state_.still_lp2_deg_s = rate;
    state_.still_filter_set = true;
  } else {
    const double a = 1.0 - std::exp(-2.0 * kPi * params_.still_filter_hz * dt_s);
    state_.still_lp1_deg_s = state_.still_lp1_deg_s + (rate - state_.still_lp1_deg_s) * a;
    state_.still_lp2_deg_s = state_.still_lp2_deg_s + (state_.still_lp1_deg_s - state_.still_lp2_deg_s) * a;
  }
  const bool still_now = norm(state_.still_lp2_deg_s) < params_.still_gyro_deg_s;
  if (still_now && (!state_.still || dt_s <= 0.0)) state_.still_since_us = in.t_us;  // (re)start
  state_.still = still_now;
}

void ReferencePose::zero_back(Quat q, double dt_s) {
  if (params_.zero_back_rate_deg_s <= 0.0 || dt_s <= 0.0) return;
  Quat rel = conj(state_.ref_q) * q;
  if (rel.w < 0.0) rel = Quat{-rel.w, -rel.x, -rel.y, -rel.z};
  const double angle_deg = angle_of(rel) * kRadToDeg;
  if (angle_deg > params_.zero_back_max_deg || angle_deg < 1e-9) return;
  const double step_deg = std::fmin(angle_deg, params_.zero_back_rate_deg_s * dt_s);
  const Vec3 axis = normalized(Vec3{rel.x, rel.y, rel.z});
  state_.ref_q = normalized(state_.ref_q * from_axis_angle(axis, step_deg * kDegToRad));
  state_.counters.zero_back_total_deg += step_deg;
}

bool ReferencePose::finger_lock(std::uint64_t t_us, bool motion, bool reacquiring) {
  // While the estimate is re-acquired, an engaged lock's hold-off restarts: it counts from the
  // first frame the hand is known to be at neutral, not from the stale pre-gap attitude.
  if (motion || (reacquiring && state_.lock_holdoff)) {
    state_.lock_holdoff = true;
    state_.last_motion_t_us = t_us;
    return true;
  }
  if (!state_.lock_holdoff) return false;
  const std::int64_t age_us = signed_diff_us(t_us, state_.last_motion_t_us);
  if (age_us < 0) state_.last_motion_t_us = t_us;  // clock went back: restart the hold-off
  if (age_us < 0 || static_cast<double>(age_us) < params_.lock_holdoff_ms * 1000.0) return true;
  state_.lock_holdoff = false;
  return false;
}

HandPose ReferencePose::update(const ReferencePoseInput& in) {
  HandPose pose;
  pose.t_us = in.t_us;
  pose.wrist_rate_deg_s = in.wrist_rate_deg_s;
  pose.fingers = in.fingers;

  double dt_s = 0.0;
  if (state_.have_frame) {
    const std::int64_t dt_us = signed_diff_us(in.t_us, state_.last_t_us);
    if (dt_us > 0 && static_cast<double>(dt_us) <= params_.max_dt_ms * 1000.0)
      dt_s = static_cast<double>(dt_us) * 1e-6;
  }
  const bool edge = reset_edge(in);
  state_.have_frame = true;
  state_.last_t_us = in.t_us;
  state_.last_btn = in.btn;

  if (state_.reference_set && std::isfinite(in.heading_step_rad) && in.heading_step_rad != 0.0) {
    // The estimator's earth frame turned about up under us: turn the reference with it.
    state_.ref_q = normalized(from_axis_angle({0.0, 0.0, 1.0}, in.heading_step_rad) * state_.ref_q);
    ++state_.counters.heading_reanchors;
  }
  const double n = norm(in.wrist_q);
  if (!is_finite(in.wrist_q) || std::fabs(n - 1.0) > 0.01) {
    ++state_.counters.rejected_q;  // neutral attitude, fingers locked, still timer restarted
    state_.still = false;
    pose.reference_set = state_.reference_set;
    pose.finger_lock = finger_lock(in.t_us, true, in.reacquiring);
    return pose;
  }
  const Quat q = normalized(in.wrist_q);
  pose.wrist_q = q;
  if (edge || in.reset_requested) set_reference(q);

  update_still(in, dt_s);
  pose.quasi_static = state_.still && static_cast<double>(signed_diff_us(in.t_us, state_.still_since_us)) >=
                                          params_.still_min_ms * 1000.0;

  bool motion = in.motion_requested;
  if (state_.reference_set) {
    HandAttitude att = attitude_of(conj(state_.ref_q) * q);
    motion = motion || outside_deadzone(att, params_);
    if (!motion && pose.quasi_static && !in.reacquiring) zero_back(q, dt_s);
    pose.wrist_rel_q = normalized(conj(state_.ref_q) * q);
    att = attitude_of(pose.wrist_rel_q);
    pose.tilt_forward_deg = att.tilt_forward_deg;
    pose.tilt_right_deg = att.tilt_right_deg;
    pose.yaw_left_deg = att.yaw_left_deg;
  }
  pose.reference_set = state_.reference_set;
  pose.finger_lock = finger_lock(in.t_us, motion, in.reacquiring);
  return pose;
}

}  // namespace g2u
