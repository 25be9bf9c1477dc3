// Deterministic wind: SplitMix64 PRNG and Ornstein-Uhlenbeck gusts.
#include "uav/sim/wind.hpp"

#include <cmath>

namespace g2u::sim {

std::uint64_t SplitMix64::next_u64() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SplitMix64::next_symmetric() {
  // 53 high bits -> [0, 1), then to [-1, 1).
  const double u = static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
  return 2.0 * u - 1.0;
}

Wind::Wind(const WindParams& p) : p_(p) {
  if (!(p_.speed_m_s >= 0.0) || !std::isfinite(p_.speed_m_s)) p_.speed_m_s = 0.0;
  if (!(p_.gust_m_s >= 0.0) || !std::isfinite(p_.gust_m_s)) p_.gust_m_s = 0.0;
  if (!(p_.gust_tau_s > 0.0) || !std::isfinite(p_.gust_tau_s)) p_.gust_tau_s = 2.0;
  if (!std::isfinite(p_.from_deg)) p_.from_deg = 0.0;
  // Air moves toward from_deg + 180.
  const double to_rad = (p_.from_deg + 180.0) * kDegToRad;
  mean_ned_m_s_ = {p_.speed_m_s * std::cos(to_rad), p_.speed_m_s * std::sin(to_rad), 0.0};
  reset();
}

void Wind::reset() { s_ = WindState{{}, p_.seed}; }

Vec3 Wind::velocity_ned_m_s() const { return mean_ned_m_s_ + s_.gust_ned_m_s; }

Vec3 Wind::step(double dt_s) {
  if (p_.gust_m_s <= 0.0 || !(dt_s > 0.0)) return velocity_ned_m_s();
  SplitMix64 rng(s_.rng_state);
  // Exact OU discretisation: g' = a g + sigma sqrt(1 - a^2) n, n ~ unit variance (sum of three
  // uniforms on [-1, 1): variance 3 * 1/3 = 1, close enough to Gaussian for gusts).
  if (dt_s != cached_dt_s_) {
    cached_dt_s_ = dt_s;
    cached_a_ = std::exp(-dt_s / p_.gust_tau_s);
    cached_k_ = p_.gust_m_s * std::sqrt(1.0 - cached_a_ * cached_a_);
  }
  const double a = cached_a_, k = cached_k_;
  auto draw = [&rng] { return rng.next_symmetric() + rng.next_symmetric() + rng.next_symmetric(); };
  s_.gust_ned_m_s.x = a * s_.gust_ned_m_s.x + k * draw();
  s_.gust_ned_m_s.y = a * s_.gust_ned_m_s.y + k * draw();
  s_.rng_state = rng.state();
  return velocity_ned_m_s();
}

}  // namespace g2u::sim
