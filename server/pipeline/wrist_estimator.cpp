// The wrist orientation estimator behind one interface: Madgwick or `robust`.
#include "g2u/wrist_estimator.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace g2u {

namespace {

std::variant<Madgwick, RobustEstimator> make_filter(const WristEstimatorParams& p) {
  if (p.kind == WristFilterKind::madgwick) {
    MadgwickParams mp = p.madgwick;
    mp.use_mag = p.use_mag && mp.use_mag;
    return Madgwick(mp);
  }
  RobustEstimatorParams rp = p.robust;
  rp.use_mag = p.use_mag && rp.use_mag;
  return RobustEstimator(rp);
}

}  // namespace

const char* to_string(WristFilterKind k) { return k == WristFilterKind::madgwick ? "madgwick" : "robust"; }

bool parse_wrist_filter_kind(const char* text, WristFilterKind& out) {
  if (text == nullptr) return false;
  if (std::strcmp(text, "madgwick") == 0) {
    out = WristFilterKind::madgwick;
    return true;
  }
  if (std::strcmp(text, "robust") == 0) {
    out = WristFilterKind::robust;
    return true;
  }
  return false;
}

WristEstimator::WristEstimator(const WristEstimatorParams& params)
    : params_(params), filter_(make_filter(params)) {}

Quat WristEstimator::update(const ImuSample& s, double dt_s) {
  if (auto* m = std::get_if<Madgwick>(&filter_)) {
    madgwick_used_mag_ = m->params().use_mag && s.has_mag && is_finite(s.mag_uT) && norm(s.mag_uT) > 0.0;
    return m->update(s, dt_s);
  }
  return std::get<RobustEstimator>(filter_).update(s, dt_s);
}

Quat WristEstimator::reacquire(const ImuSample& s) {
  if (auto* m = std::get_if<Madgwick>(&filter_)) return m->reacquire(s);
  return std::get<RobustEstimator>(filter_).reacquire(s);
}

Quat WristEstimator::orientation() const {
  return std::visit([](const auto& f) { return f.orientation(); }, filter_);
}

void WristEstimator::reset() {
  std::visit([](auto& f) { f.reset(); }, filter_);
  madgwick_used_mag_ = false;
}

WristEstimatorState WristEstimator::state() const {
  if (const auto* m = std::get_if<Madgwick>(&filter_)) return m->state();
  return std::get<RobustEstimator>(filter_).state();
}

bool WristEstimator::set_state(const WristEstimatorState& s) {
  if (auto* m = std::get_if<Madgwick>(&filter_)) {
    const auto* ms = std::get_if<MadgwickState>(&s);
    if (ms == nullptr) return false;
    m->set_state(*ms);
    return true;
  }
  const auto* rs = std::get_if<RobustEstimatorState>(&s);
  if (rs == nullptr) return false;
  std::get<RobustEstimator>(filter_).set_state(*rs);
  return true;
}

const EstimatorCounters& WristEstimator::counters() const {
  if (const auto* m = std::get_if<Madgwick>(&filter_)) return m->state().counters;
  return std::get<RobustEstimator>(filter_).state().counters;
}

MagStatus WristEstimator::mag_status() const {
  if (std::holds_alternative<Madgwick>(filter_))
    return madgwick_used_mag_ ? MagStatus::ok : MagStatus::absent;
  return std::get<RobustEstimator>(filter_).mag_status();
}

Vec3 WristEstimator::bias_deg_s() const {
  if (const auto* r = std::get_if<RobustEstimator>(&filter_)) return r->bias_deg_s();
  return {};
}

double WristEstimator::heading_step_rad() const {
  return std::visit([](const auto& f) { return f.heading_step_rad(); }, filter_);
}

// --- Re-acquisition ------------------------------------------------------------------------

bool Reacquisition::is_gap(bool first, bool time_restart, std::uint64_t dt_us, double rate_hz) const {
  if (!params_.enabled || first) return false;
  if (time_restart) return true;  // clock jump or restarted stream: no time across it at all
  double limit_us = params_.max_gap_ms * 1000.0;
  if (rate_hz > 0.0) limit_us = std::fmax(limit_us, params_.min_gap_frames * 1e6 / rate_hz);
  return static_cast<double>(dt_us) > limit_us;
}

double Reacquisition::inclination_error_deg(Vec3 acc, Quat q) {
  const double n = norm(acc);
  if (!is_finite(acc) || !(n > 0.0) || !is_finite(q)) return std::numeric_limits<double>::quiet_NaN();
  const Vec3 a = acc / n;
  const Vec3 up = rotate(conj(q), Vec3{0.0, 0.0, 1.0});  // the earth's up seen in the sensor frame
  return std::atan2(norm(cross(a, up)), dot(a, up)) * kRadToDeg;
}

void Reacquisition::restart_block(std::uint64_t t_us) {
  state_.block_since_us = t_us;
  state_.block_sum = {};
  state_.block_n = 0;
}

ReacquisitionStep Reacquisition::update(std::uint64_t t_us, const ImuSample& s, Quat q, Vec3 bias_deg_s,
                                        bool gap) {
  ReacquisitionState& st = state_;
  ReacquisitionStep out;
  if (!params_.enabled) {
    st.reacquiring = false;
    return out;
  }
  const bool had_frame = st.have_frame;
  const double dt_s =
      had_frame && t_us > st.last_t_us ? static_cast<double>(t_us - st.last_t_us) * 1e-6 : 0.0;
  st.have_frame = true;
  st.last_t_us = t_us;
  if (!had_frame || t_us < st.block_since_us || gap) restart_block(t_us);

  // Quiet gyro: the bias-corrected rate below the tremor band; a gap restarts the filter.
  const Vec3 rate = s.gyr_deg_s - (is_finite(bias_deg_s) ? bias_deg_s : Vec3{});
  if (!is_finite(rate)) {
    st.gyro_lp_set = false;
  } else if (gap || !st.gyro_lp_set || !(dt_s > 0.0) || params_.gyro_filter_hz <= 0.0) {
    st.gyro_lp1_deg_s = rate;
    st.gyro_lp2_deg_s = rate;
    st.gyro_lp_set = true;
  } else {
    const double a = 1.0 - std::exp(-2.0 * kPi * params_.gyro_filter_hz * dt_s);
    st.gyro_lp1_deg_s = st.gyro_lp1_deg_s + (rate - st.gyro_lp1_deg_s) * a;
    st.gyro_lp2_deg_s = st.gyro_lp2_deg_s + (st.gyro_lp1_deg_s - st.gyro_lp2_deg_s) * a;
  }
  st.error_deg = inclination_error_deg(s.acc_g, q);
  const Vec3 up = rotate(conj(q), Vec3{0.0, 0.0, 1.0});  // estimated up, sensor frame
  // The accelerometer is gravity (to ~1 deg, tremor aside) only for a quiet hand with |acc| ~ 1 g.
  const bool usable = st.gyro_lp_set && std::isfinite(st.error_deg) &&
                      std::fabs(norm(s.acc_g) - 1.0) < params_.acc_norm_tol_g &&
                      norm(st.gyro_lp2_deg_s) < params_.quiet_gyro_deg_s;
  if (gap) {  // the estimator was re-initialised from this very sample: it agrees by construction
    st.reacquiring = true;
    st.reacquiring_since_us = t_us;
    ++st.gaps;
    ++st.reinits;
    out.reacquiring = true;
    return out;
  }
  if (!usable) {
    restart_block(t_us);
  } else {
    st.block_sum = st.block_sum + (s.acc_g / norm(s.acc_g) - up);
    ++st.block_n;
  }
  const double block_ms = st.reacquiring ? params_.agree_ms : params_.disagree_ms;
  if (st.block_n > 0 && static_cast<double>(t_us - st.block_since_us) >= block_ms * 1000.0) {
    const Vec3 mean_up = normalized(up + st.block_sum / static_cast<double>(st.block_n));
    st.block_error_deg = std::atan2(norm(cross(mean_up, up)), dot(mean_up, up)) * kRadToDeg;
    restart_block(t_us);
    if (st.reacquiring && st.block_error_deg <= params_.agree_deg) {
      st.reacquiring = false;  // agrees again
    } else if (st.reacquiring || st.block_error_deg > params_.disagree_deg) {
      out.reinitialise = true;  // from the block's mean, which tremor does not move
      out.up = mean_up;
      ++st.reinits;
      if (!st.reacquiring) {
        st.reacquiring = true;
        st.reacquiring_since_us = t_us;
        ++st.disagreements;
      }
    }
  }
  if (st.reacquiring &&
      (t_us < st.reacquiring_since_us ||
       static_cast<double>(t_us - st.reacquiring_since_us) >= params_.max_reacquire_ms * 1000.0)) {
    st.reacquiring = false;
    ++st.timeouts;
  }
  out.reacquiring = st.reacquiring;
  return out;
}

}  // namespace g2u
