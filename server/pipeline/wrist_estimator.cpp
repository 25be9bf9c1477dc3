// The wrist orientation estimator behind one interface: Madgwick or `robust`.
#include "g2u/wrist_estimator.hpp"

#include <cstring>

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
    madgwick_used_mag_ = m->params().use_mag && s.has_mag && is_finite(s.mag_uT) &&
                         norm(s.mag_uT) > 0.0;
    return m->update(s, dt_s);
  }
  return std::get<RobustEstimator>(filter_).update(s, dt_s);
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
  if (std::holds_alternative<Madgwick>(filter_)) return madgwick_used_mag_ ? MagStatus::ok : MagStatus::absent;
  return std::get<RobustEstimator>(filter_).mag_status();
}

Vec3 WristEstimator::bias_deg_s() const {
  if (const auto* r = std::get_if<RobustEstimator>(&filter_)) return r->bias_deg_s();
  return {};
}

double WristEstimator::heading_step_rad() const {
  if (const auto* r = std::get_if<RobustEstimator>(&filter_)) return r->heading_step_rad();
  return 0.0;
}

}  // namespace g2u
