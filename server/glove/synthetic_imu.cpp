// Synthetic GY-91 IMUs: ideal kinematics plus the datasheet-like error model (see synthetic_imu.hpp).
#include "glove/synthetic_imu.hpp"

#include <algorithm>
#include <cmath>

namespace g2u::glove {
namespace {

constexpr double kDiffStep_s = 1e-3;  // central-difference step for rates and accelerations

Quat orientation_of(const HandState& h, ImuId id) {
  if (id == ImuId::wrist) return h.wrist_q;
  return finger_orientation(h, index_of(id) - 1);
}

/// Rotation vector (axis * angle, rad) of a unit quaternion, shortest way round.
Vec3 rotation_vector(Quat q) {
  if (q.w < 0.0) q = {-q.w, -q.x, -q.y, -q.z};
  const Vec3 v{q.x, q.y, q.z};
  const double s = norm(v);
  if (s < 1e-15) return v * 2.0;
  const double angle = 2.0 * std::atan2(s, q.w);
  return v * (angle / s);
}

double quantise(double v, double lsb, double full_scale, bool on) {
  if (!on) return clamp(v, -full_scale, full_scale);
  const double counts = clamp(std::round(v / lsb), -32768.0, 32767.0);
  return counts * lsb;
}

Vec3 quantise(Vec3 v, double lsb, double full_scale, bool on) {
  return {quantise(v.x, lsb, full_scale, on), quantise(v.y, lsb, full_scale, on),
          quantise(v.z, lsb, full_scale, on)};
}

Vec3 mul(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

/// Raised-cosine envelope over [t0, t0 + duration]: ramps of ramp_s (0: 20 % of the duration).
double envelope(double t_s, double t0_s, double duration_s, double ramp_s = 0.0) {
  if (duration_s <= 0.0 || t_s <= t0_s || t_s >= t0_s + duration_s) return 0.0;
  const double u = (t_s - t0_s) / duration_s;
  const double r = ramp_s > 0.0 ? std::min(0.5, ramp_s / duration_s) : 0.2;
  if (u < r) return 0.5 * (1.0 - std::cos(kPi * u / r));
  if (u > 1.0 - r) return 0.5 * (1.0 - std::cos(kPi * (1.0 - u) / r));
  return 1.0;
}

/// Symmetric soft-iron matrix with diagonal d and off-diagonals c = (xy, xz, yz), times v.
Vec3 soft_iron(Vec3 d, Vec3 c, Vec3 v) {
  return {d.x * v.x + c.x * v.y + c.y * v.z, c.x * v.x + d.y * v.y + c.z * v.z,
          c.y * v.x + c.z * v.y + d.z * v.z};
}

double& axis(Vec3& v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); }

}  // namespace

ImuErrorParams ImuErrorParams::ideal() {
  ImuErrorParams e;
  e.noise_scale = 0.0;
  e.gyr_bias_sigma_dps = 0.0;
  e.gyr_bias_walk_dps_rts = 0.0;
  e.gyr_scale_sigma = 0.0;
  e.acc_bias_sigma_g = 0.0;
  e.acc_bias_walk_g_rts = 0.0;
  e.acc_scale_sigma = 0.0;
  e.mag_hard_iron_sigma_uT = 0.0;
  e.mag_scale_sigma = 0.0;
  e.quantise = false;
  e.spike_rate_hz = 0.0;
  e.mag_disturbance_per_min = 0.0;
  e.mag_rate_hz = 0.0;  // 0: a fresh magnetometer value every sample
  return e;
}

ImuSample ideal_sample(const HandMotion& m, double t_s, ImuId id, Vec3 earth_field_uT) {
  const double h = kDiffStep_s;
  const HandState s0 = m.at(t_s - h);
  const HandState s1 = m.at(t_s);
  const HandState s2 = m.at(t_s + h);
  const Quat q0 = orientation_of(s0, id);
  const Quat q1 = orientation_of(s1, id);
  const Quat q2 = orientation_of(s2, id);
  // Earth-frame rotation over [t-h, t+h], expressed in the sensor frame at t: a symmetric
  // difference, second-order accurate.
  const Vec3 omega_earth = rotation_vector(q2 * conj(q0)) / (2.0 * h);
  const Vec3 accel_m_s2 = (s2.pos_m - 2.0 * s1.pos_m + s0.pos_m) / (h * h);
  const Vec3 specific_force = accel_m_s2 + Vec3{0.0, 0.0, kGravity_m_s2};
  ImuSample out;
  out.gyr_deg_s = rotate(conj(q1), omega_earth) * kRadToDeg;
  out.acc_g = rotate(conj(q1), specific_force) / kGravity_m_s2;
  out.mag_uT = rotate(conj(q1), earth_field_uT);
  out.has_mag = true;
  return out;
}

SyntheticImu::SyntheticImu(const SyntheticImuParams& p, std::uint64_t seed)
    : params_(p), rng_(DetRng::derive(seed, 1)), fault_rng_(DetRng::derive(seed, 2)) {
  params_.layout_mask |= 0x01;
  DetRng real(DetRng::derive(seed, 0));
  const ImuErrorParams& e = params_.errors;
  for (ImuState& s : state_.imu) {
    for (int i = 0; i < 3; ++i) {
      axis(s.gyr_bias_dps, i) = real.normal(e.gyr_bias_sigma_dps);
      axis(s.acc_bias_g, i) = real.normal(e.acc_bias_sigma_g);
      axis(s.mag_offset_uT, i) = real.normal(e.mag_hard_iron_sigma_uT);
      axis(s.gyr_scale, i) = 1.0 + real.normal(e.gyr_scale_sigma);
      axis(s.acc_scale, i) = 1.0 + real.normal(e.acc_scale_sigma);
      axis(s.mag_scale, i) = 1.0 + real.normal(e.mag_scale_sigma);
    }
    s.mag_offset_uT = s.mag_offset_uT + e.mag_hard_iron_uT;
  }
  // Drawn after every other realisation (and only when asked for), so the default sensors'
  // readings are unchanged by this option.
  if (e.mag_soft_iron_cross_sigma > 0.0) {
    for (ImuState& s : state_.imu)
      for (int i = 0; i < 3; ++i) axis(s.mag_cross, i) = real.normal(e.mag_soft_iron_cross_sigma);
  }
  state_.next_episode_t_s = -1.0;  // drawn on the first sample
}

void SyntheticImu::draw_episodes_until(double t_s) {
  const ImuErrorParams& e = params_.errors;
  if (e.mag_disturbance_per_min <= 0.0) return;
  const double rate_hz = e.mag_disturbance_per_min / 60.0;
  if (state_.next_episode_t_s < 0.0) {
    state_.next_episode_t_s = t_s - std::log(1.0 - fault_rng_.uniform()) / rate_hz;
  }
  while (state_.next_episode_t_s <= t_s) {
    Episode ep;
    ep.t_s = state_.next_episode_t_s;
    ep.duration_s = fault_rng_.uniform(e.mag_disturbance_min_s, e.mag_disturbance_max_s);
    const Vec3 dir = normalized(Vec3{fault_rng_.normal(), fault_rng_.normal(), fault_rng_.normal()});
    ep.field_uT = dir * fault_rng_.uniform(e.mag_disturbance_min_uT, e.mag_disturbance_max_uT);
    state_.random_episodes.push_back(ep);
    state_.next_episode_t_s = ep.t_s + ep.duration_s - std::log(1.0 - fault_rng_.uniform()) / rate_hz;
  }
}

Vec3 SyntheticImu::disturbance_at(double t_s) const {
  Vec3 d;
  for (const MagDisturbance& m : params_.disturbances)
    if (!m.sensor_frame) d = d + m.field_uT * envelope(t_s, m.t_s, m.duration_s, m.ramp_s);
  for (const Episode& ep : state_.random_episodes) d = d + ep.field_uT * envelope(t_s, ep.t_s, ep.duration_s);
  return d;
}

Vec3 SyntheticImu::sensor_disturbance_at(double t_s) const {
  Vec3 d;
  for (const MagDisturbance& m : params_.disturbances)
    if (m.sensor_frame) d = d + m.field_uT * envelope(t_s, m.t_s, m.duration_s, m.ramp_s);
  return d;
}

void SyntheticImu::add_vibration(ImuSample& s, double t_s) const {
  for (const Vibration& v : params_.vibrations) {
    if (t_s < v.t_s || t_s > v.t_s + v.duration_s) continue;
    const double a = std::sin(2.0 * kPi * v.freq_hz * (t_s - v.t_s));
    s.acc_g = s.acc_g + v.acc_amp_g * a;
    s.gyr_deg_s = s.gyr_deg_s + v.gyr_amp_deg_s * a;
    s.mag_uT = s.mag_uT + v.mag_amp_uT * a;
  }
}

ImuSample SyntheticImu::corrupt(int slot, const ImuSample& ideal, double t_s, double dt_s) {
  const ImuErrorParams& e = params_.errors;
  ImuState& s = state_.imu[static_cast<std::size_t>(slot)];
  const double walk = std::sqrt(dt_s);
  const double gyr_sigma = e.noise_scale * e.gyr_noise_density_dps_rthz * std::sqrt(e.gyr_bandwidth_hz);
  const double acc_sigma = e.noise_scale * e.acc_noise_density_g_rthz * std::sqrt(e.acc_bandwidth_hz);
  ImuSample out;
  Vec3 gyr_noise, acc_noise;
  for (int i = 0; i < 3; ++i) {
    axis(s.gyr_bias_dps, i) += rng_.normal(e.gyr_bias_walk_dps_rts * walk);
    axis(s.acc_bias_g, i) += rng_.normal(e.acc_bias_walk_g_rts * walk);
    axis(gyr_noise, i) = rng_.normal(gyr_sigma);
    axis(acc_noise, i) = rng_.normal(acc_sigma);
  }
  const double gyr_lsb = e.gyr_full_scale_dps / 32768.0;
  const double acc_lsb = e.acc_full_scale_g / 32768.0;
  out.gyr_deg_s = mul(s.gyr_scale, ideal.gyr_deg_s) + s.gyr_bias_dps + gyr_noise;
  out.acc_g = mul(s.acc_scale, ideal.acc_g) + s.acc_bias_g + acc_noise;
  out.has_mag = ((params_.mag_mask >> slot) & 1u) != 0;
  if (out.has_mag) {
    if (e.mag_rate_hz <= 0.0 || t_s >= s.mag_next_t_s) {
      const Vec3 noise{rng_.normal(e.noise_scale * e.mag_noise_uT),
                       rng_.normal(e.noise_scale * e.mag_noise_uT),
                       rng_.normal(e.noise_scale * e.mag_noise_uT)};
      s.mag_held_uT = soft_iron(s.mag_scale, s.mag_cross, ideal.mag_uT) + s.mag_offset_uT + noise;
      if (e.mag_rate_hz > 0.0) {
        const double period = 1.0 / e.mag_rate_hz;
        s.mag_next_t_s = std::max(s.mag_next_t_s + period, t_s + 0.5 * period);
      }
    }
    out.mag_uT = s.mag_held_uT;
  }
  // Spikes: one channel of one sample replaced by a wild value (an I2C glitch).
  if (rng_.chance(e.spike_rate_hz * dt_s)) {
    const int channels = out.has_mag ? 9 : 6;
    const int ch = static_cast<int>(rng_.uniform() * channels) % channels;
    const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    const double frac = rng_.uniform(0.3, 1.0);
    if (ch < 3)
      axis(out.acc_g, ch) = sign * frac * e.acc_full_scale_g;
    else if (ch < 6)
      axis(out.gyr_deg_s, ch - 3) = sign * frac * e.gyr_full_scale_dps;
    else
      axis(out.mag_uT, ch - 6) = sign * frac * 1000.0;
    ++state_.spikes;
  }
  out.gyr_deg_s = quantise(out.gyr_deg_s, gyr_lsb, e.gyr_full_scale_dps, e.quantise);
  out.acc_g = quantise(out.acc_g, acc_lsb, e.acc_full_scale_g, e.quantise);
  if (out.has_mag) out.mag_uT = quantise(out.mag_uT, e.mag_lsb_uT, e.mag_range_uT, e.quantise);
  return out;
}

ImuSet SyntheticImu::sample(const HandMotion& m, double t_s) {
  const double dt_s = state_.last_t_s < 0.0 ? 0.0 : std::max(0.0, t_s - state_.last_t_s);
  state_.last_t_s = t_s;
  draw_episodes_until(t_s);
  const Vec3 field = params_.earth_field_uT + disturbance_at(t_s);
  ImuSet out{};
  for (int slot = 0; slot < kImuCount; ++slot) {
    if (((params_.layout_mask >> slot) & 1u) == 0) continue;
    ImuSample ideal = ideal_sample(m, t_s, static_cast<ImuId>(slot), field);
    if (slot == 0) {  // the wrist: fields carried with the hand, vibration
      ideal.mag_uT = ideal.mag_uT + sensor_disturbance_at(t_s);
      add_vibration(ideal, t_s);
    }
    out[static_cast<std::size_t>(slot)] = corrupt(slot, ideal, t_s, dt_s);
  }
  return out;
}

}  // namespace g2u::glove
