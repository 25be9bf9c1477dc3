// Finger flexion complementary filter (see g2u/finger_filter.hpp for the model and signs).
#include "g2u/finger_filter.hpp"

#include <cmath>

namespace g2u {
namespace {

/// Wraps an angle into (-180, 180] deg.
double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}

bool saturated(Vec3 v, double limit) {
  return std::fabs(v.x) >= limit || std::fabs(v.y) >= limit || std::fabs(v.z) >= limit;
}

bool sample_finite(const ImuSample& s) { return is_finite(s.acc_g) && is_finite(s.gyr_deg_s); }

/// Trust in the accelerometer flex angle, 0..1 (see the header for the three gates).
double acc_weight(const FingerFilterParams& p, Vec3 aw, Vec3 af) {
  if (saturated(aw, p.acc_saturation_g) || saturated(af, p.acc_saturation_g)) return 0.0;
  const double plane = std::fmin(std::hypot(aw.x, aw.z), std::hypot(af.x, af.z));
  const double w_plane = p.min_plane_g > 0.0 ? clamp((plane - p.min_plane_g) / p.min_plane_g, 0.0, 1.0)
                                             : (plane > 0.0 ? 1.0 : 0.0);
  const double mismatch = std::fabs(norm(af) - norm(aw));
  const double w_norm =
      p.max_norm_mismatch_g > 0.0 ? clamp(1.0 - mismatch / p.max_norm_mismatch_g, 0.0, 1.0) : 1.0;
  return w_plane * w_norm;
}

}  // namespace

Vec3 FingerFilter::flexion_acc_g(double prev_rate_deg_s, double rate_deg_s, double dt_s) const {
  if (params_.lever_m <= 0.0 || dt_s <= 0.0) return {};
  const double w = rate_deg_s * kDegToRad;
  const double w_dot = (rate_deg_s - prev_rate_deg_s) * kDegToRad / dt_s;
  return Vec3{-params_.lever_m * w * w, 0.0, -params_.lever_m * w_dot} / kGravity_m_s2;
}

FingerFilter::FingerFilter(const FingerFilterParams& params) : params_(params) {}

double FingerFilter::acc_flex_deg(Vec3 wrist_acc, Vec3 finger_acc) {
  // Rotating the finger by +theta about y turns the gravity direction seen by the finger by -theta
  // in the x-z plane, so theta is the wrist's gravity angle minus the finger's.
  const double hand = std::atan2(wrist_acc.x, wrist_acc.z);
  const double finger = std::atan2(finger_acc.x, finger_acc.z);
  return wrap_deg((hand - finger) * kRadToDeg);
}

double FingerFilter::closure_of(double flex_deg, double open_deg, double closed_deg) {
  const double span = closed_deg - open_deg;
  if (!std::isfinite(flex_deg) || !std::isfinite(span) || std::fabs(span) < 1e-9) return 0.0;
  return clamp((flex_deg - open_deg) / span, 0.0, 1.0);
}

void FingerFilter::restart() {
  for (FingerFilterState::Finger& f : state_.fingers) f.restart_pending = f.initialised;
}

std::array<FingerState, kFingerCount> FingerFilter::update(const GloveFrame& frame) {
  const ImuSample& wrist = frame.imu[index_of(ImuId::wrist)];
  const bool wrist_ok = frame.has(ImuId::wrist) && sample_finite(wrist);
  if (frame.has(ImuId::wrist) && !wrist_ok) ++state_.counters.non_finite;

  std::array<FingerState, kFingerCount> out{};
  for (int i = 0; i < kFingerCount; ++i) {
    if (wrist_ok && frame.has(static_cast<ImuId>(i + 1))) update_finger(i, frame);
    FingerFilterState::Finger& f = state_.fingers[i];
    const auto age_us = static_cast<std::int64_t>(frame.t_us - f.last_t_us);
    const bool stale = static_cast<double>(age_us) > params_.present_timeout_ms * 1000.0 ||
                       static_cast<double>(-age_us) > params_.max_dt_ms * 1000.0;  // clock restarted
    if (f.initialised && stale) {
      f = FingerFilterState::Finger{};  // absent: forget, re-initialise on return
      ++state_.counters.timeouts;
    }
    out[i] = output_of(i);
  }
  return out;
}

void FingerFilter::update_finger(int i, const GloveFrame& frame) {
  const ImuSample& wrist = frame.imu[index_of(ImuId::wrist)];
  const ImuSample& s = frame.imu[i + 1];
  FingerFilterState::Finger& f = state_.fingers[i];
  if (!sample_finite(s)) {
    ++state_.counters.non_finite;
    return;
  }
  const double rate = s.gyr_deg_s.y - wrist.gyr_deg_s.y;
  const double max_dt_us = params_.max_dt_ms * 1000.0;
  const auto dt_us = static_cast<std::int64_t>(frame.t_us - f.last_t_us);

  bool reinit = !f.initialised;
  if (f.initialised && dt_us <= 0) {
    if (static_cast<double>(-dt_us) <= max_dt_us) {  // duplicate or reordered: no integration
      ++state_.counters.non_positive_dt;
      return;
    }
    reinit = true;  // the glove clock restarted
  }
  if (f.initialised && static_cast<double>(dt_us) > max_dt_us) reinit = true;
  const bool requested = f.restart_pending && !reinit;  // a jump above counts as a jump
  if (requested) ++state_.counters.restarts;
  f.restart_pending = false;
  reinit = reinit || requested;
  const double dt_s = reinit ? 0.0 : static_cast<double>(dt_us) * 1e-6;
  const bool gyro_sat = saturated(s.gyr_deg_s, params_.gyro_saturation_deg_s) ||
                        saturated(wrist.gyr_deg_s, params_.gyro_saturation_deg_s);
  // A clipped rate would give a wrong lever-arm correction: use the raw accelerometer then.
  const Vec3 finger_acc =
      reinit || gyro_sat ? s.acc_g : s.acc_g - flexion_acc_g(f.flex_rate_deg_s, rate, dt_s);
  const double w_acc = acc_weight(params_, wrist.acc_g, finger_acc);
  const double acc_flex = acc_flex_deg(wrist.acc_g, finger_acc);
  if (reinit) {
    if (f.initialised && !requested) ++state_.counters.clock_jumps;
    // Start from the accelerometer when it is usable at all, else from the last estimate (0 new).
    f.flex_deg = w_acc > 0.0 ? acc_flex : (f.initialised ? f.flex_deg : 0.0);
    f.initialised = true;
  } else if (gyro_sat) {
    ++state_.counters.gyro_saturated;  // the integrated rate would be wrong: trust the accelerometer
    f.flex_deg = w_acc > 0.0 ? acc_flex : wrap_deg(f.flex_deg + rate * dt_s);
  } else {
    const double alpha = params_.tau_s / (params_.tau_s + dt_s);
    const double predicted = f.flex_deg + 0.5 * (f.flex_rate_deg_s + rate) * dt_s;
    const double k = (1.0 - alpha) * w_acc;
    f.flex_deg = wrap_deg(predicted + k * wrap_deg(acc_flex - predicted));
  }
  f.flex_rate_deg_s = rate;
  f.last_t_us = frame.t_us;
  f.present = true;
}

FingerState FingerFilter::output_of(int i) const {
  const FingerFilterState::Finger& f = state_.fingers[i];
  FingerState out;
  out.present = f.initialised && f.present;
  if (!out.present) return out;
  out.flex_deg = f.flex_deg;
  out.flex_rate_deg_s = f.flex_rate_deg_s;
  out.closure = closure_of(f.flex_deg, params_.open_deg[i], params_.closed_deg[i]);
  return out;
}

}  // namespace g2u
