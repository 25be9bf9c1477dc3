// The `robust` wrist orientation estimator (after the description of VQF, Laidig & Seel 2022).
#include "g2u/robust_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace g2u {

namespace {

using Mat3 = std::array<double, 9>;  // row-major

inline Mat3 mat_mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return r;
}
inline Mat3 transposed(const Mat3& a) { return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }
inline Vec3 mat_vec(const Mat3& a, Vec3 v) {
  return {a[0] * v.x + a[1] * v.y + a[2] * v.z, a[3] * v.x + a[4] * v.y + a[5] * v.z,
          a[6] * v.x + a[7] * v.y + a[8] * v.z};
}
/// Inverse of a symmetric positive definite 3x3 matrix; false when singular.
inline bool invert(const Mat3& m, Mat3& inv) {
  const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
               c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  if (!(std::fabs(det) > 1e-300)) return false;
  const double id = 1.0 / det;
  inv = {c00 * id, (m[2] * m[7] - m[1] * m[8]) * id, (m[1] * m[5] - m[2] * m[4]) * id,
         c01 * id, (m[0] * m[8] - m[2] * m[6]) * id, (m[2] * m[3] - m[0] * m[5]) * id,
         c02 * id, (m[1] * m[6] - m[0] * m[7]) * id, (m[0] * m[4] - m[1] * m[3]) * id};
  return true;
}
/// Rotation matrix (sensor -> earth) of a unit quaternion.
inline Mat3 rotation_matrix(Quat q) {
  const double ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return {ww + xx - yy - zz, 2 * (xy - wz), 2 * (xz + wy), 2 * (xy + wz),    ww - xx + yy - zz,
          2 * (yz - wx),     2 * (xz - wy), 2 * (yz + wx), ww - xx - yy + zz};
}
inline std::array<double, 3> arr(Vec3 v) { return {v.x, v.y, v.z}; }
inline Vec3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

/// Per-sample gain k (computed for period dt0) scaled to a step of dt: 1 - (1 - k)^(dt / dt0).
inline double gain_for(double k, double dt0, double dt) {
  if (!(dt0 > 0.0) || std::fabs(dt - dt0) <= 1e-9 * dt0) return k;
  return 1.0 - std::pow(1.0 - k, dt / dt0);
}

/// Steady-state measurement variance that makes a scalar Kalman filter with process variance v per
/// sample converge to the posterior variance p: r = p (p + v) / v.
inline double steady_state_r(double p, double v) { return v > 0.0 ? p * (p + v) / v : p; }

/// Kalman update of the bias with measurement innovation nu = z - H b, noise diag(r).
void kalman_update(Mat3& p, Vec3& b, const Mat3& h, Vec3 nu, Vec3 r) {
  const Mat3 pht = mat_mul(p, transposed(h));
  Mat3 s = mat_mul(h, pht);
  s[0] += r.x;
  s[4] += r.y;
  s[8] += r.z;
  Mat3 s_inv;
  if (!invert(s, s_inv)) return;
  const Mat3 k = mat_mul(pht, s_inv);
  b = b + mat_vec(k, nu);
  const Mat3 khp = mat_mul(k, mat_mul(h, p));
  for (int i = 0; i < 9; ++i) p[i] -= khp[i];
  // Keep P symmetric against rounding.
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) p[3 * i + j] = p[3 * j + i] = 0.5 * (p[3 * i + j] + p[3 * j + i]);
}

}  // namespace

RobustEstimator::RobustEstimator(const RobustEstimatorParams& params) : params_(params) {}

LowPassCoefficients RobustEstimator::butterworth(double tau_s, double dt_s) {
  LowPassCoefficients c;
  c.init_time_s = tau_s;
  if (!(tau_s > 0.0) || !(dt_s > 0.0)) return c;  // pass-through
  // Cut-off chosen so the filter's lag on a ramp equals tau: fc = sqrt(2) / (2 pi tau).
  const double fc_hz = std::sqrt(2.0) / (2.0 * kPi * tau_s);
  const double k = std::tan(kPi * std::min(fc_hz * dt_s, 0.49));  // bilinear transform, pre-warped
  const double n = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  c.b0 = k * k * n;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k * k - 1.0) * n;
  c.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * n;
  return c;
}

template <int N>
std::array<double, N> RobustEstimator::low_pass(const std::array<double, N>& x, const LowPassCoefficients& c,
                                                double dt_s, LowPassState<N>& s) {
  std::array<double, N> y{};
  if (!s.running) {
    // Average the first tau seconds: a good start value, then the filter takes over from it.
    s.count += 1.0;
    s.time_s += dt_s;
    for (int i = 0; i < N; ++i) {
      s.sum[i] += x[i];
      y[i] = s.sum[i] / s.count;
    }
    if (s.time_s >= c.init_time_s) {
      s.running = true;
      for (int i = 0; i < N; ++i) {  // steady state of the filter for a constant input y
        s.z2[i] = (c.b2 - c.a2) * y[i];
        s.z1[i] = (c.b1 + c.b2 - c.a1 - c.a2) * y[i];
      }
    }
    return y;
  }
  for (int i = 0; i < N; ++i) {
    y[i] = c.b0 * x[i] + s.z1[i];
    s.z1[i] = c.b1 * x[i] - c.a1 * y[i] + s.z2[i];
    s.z2[i] = c.b2 * x[i] - c.a2 * y[i];
  }
  return y;
}

// The channel counts in use (and the 1-channel one the tests use).
template std::array<double, 1> RobustEstimator::low_pass<1>(const std::array<double, 1>&,
                                                            const LowPassCoefficients&, double,
                                                            LowPassState<1>&);
template std::array<double, 3> RobustEstimator::low_pass<3>(const std::array<double, 3>&,
                                                            const LowPassCoefficients&, double,
                                                            LowPassState<3>&);
template std::array<double, 12> RobustEstimator::low_pass<12>(const std::array<double, 12>&,
                                                              const LowPassCoefficients&, double,
                                                              LowPassState<12>&);

RobustEstimatorCoefficients RobustEstimator::make_coefficients(const RobustEstimatorParams& p, double dt_s) {
  RobustEstimatorCoefficients c;
  c.dt_s = dt_s;
  c.acc_lp = butterworth(p.tau_acc_s, dt_s);
  c.rest_lp = butterworth(p.rest_filter_tau_s, dt_s);
  // A cut-off fc is a time constant sqrt(2) / (2 pi fc) for butterworth().
  c.tremor_lp = p.rest_tremor_cutoff_hz > 0.0
                    ? butterworth(std::sqrt(2.0) / (2.0 * kPi * p.rest_tremor_cutoff_hz), dt_s)
                    : LowPassCoefficients{};
  auto gain = [dt_s](double tau_s) { return tau_s > 0.0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0; };
  c.k_mag = gain(p.tau_mag_s);
  // Integral gain of the vertical bias from the heading correction: with the proportional gain
  // 1/tau_mag the loop s^2 + s/tau_mag + 1/(tau_mag T) has no overshoot for T >= 4 tau_mag.
  c.k_mag_bias = p.mag_bias_time_s > 0.0 ? dt_s / p.mag_bias_time_s : 0.0;
  c.k_mag_ref = gain(p.mag_ref_tau_s);
  c.k_mag_current = gain(p.mag_current_tau_s);
  const double s0 = p.bias_sigma_init_deg_s * kDegToRad;
  c.bias_p0 = s0 * s0;
  c.bias_v = p.bias_forgetting_time_s > 0.0 ? s0 * s0 * dt_s / p.bias_forgetting_time_s : 0.0;
  const double sm = p.bias_sigma_motion_deg_s * kDegToRad;
  const double sr = p.bias_sigma_rest_deg_s * kDegToRad;
  c.bias_r_motion = steady_state_r(sm * sm, c.bias_v);
  c.bias_r_rest = steady_state_r(sr * sr, c.bias_v);
  return c;
}

Quat RobustEstimator::rotation_to_up(Vec3 a) {
  // q = normalise(1 + a.z, a x z): the half-way construction, exact for any angle below 180 deg.
  const double w = 1.0 + a.z;
  if (w < 1e-12) return {0.0, 1.0, 0.0, 0.0};  // a points down: turn over about x
  return normalized(Quat{w, a.y, -a.x, 0.0});
}

double RobustEstimator::wrap_pi(double a) {
  if (a > kPi || a <= -kPi) a = std::remainder(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void RobustEstimator::update_coefficients(double dt_s) {
  RobustEstimatorState& s = state_;
  if (s.coeff_dt_s <= 0.0) {
    s.coeff_dt_s = dt_s;
    s.dt_avg_s = dt_s;
    coeffs_ = make_coefficients(params_, dt_s);
    return;
  }
  s.dt_avg_s += 0.01 * (dt_s - s.dt_avg_s);
  if (std::fabs(s.dt_avg_s - s.coeff_dt_s) > 0.1 * s.coeff_dt_s) {
    s.coeff_dt_s = s.dt_avg_s;
    coeffs_ = make_coefficients(params_, s.coeff_dt_s);
  }
}

void RobustEstimator::update_rest(Vec3 gyr_rad_s, Vec3 acc_g, double dt_s) {
  RobustEstimatorState& s = state_;
  const Vec3 g_lp = vec(low_pass<3>(arr(gyr_rad_s), coeffs_.rest_lp, dt_s, s.rest_gyr_lp));
  const Vec3 a_lp = vec(low_pass<3>(arr(acc_g), coeffs_.rest_lp, dt_s, s.rest_acc_lp));
  // Tremor (8-12 Hz, zero mean) is not motion: the thresholds judge the signals below its band.
  const Vec3 g_f = vec(low_pass<3>(arr(gyr_rad_s), coeffs_.tremor_lp, dt_s, s.tremor_gyr_lp));
  const Vec3 a_f = vec(low_pass<3>(arr(acc_g), coeffs_.tremor_lp, dt_s, s.tremor_acc_lp));
  const double th_g = params_.rest_th_gyr_deg_s * kDegToRad;
  const double clip = params_.bias_clip_deg_s * kDegToRad;
  // The mean rate must be one the (per-axis) bias clip can represent: each axis within it.
  const bool representable = std::fabs(g_lp.x) < clip && std::fabs(g_lp.y) < clip && std::fabs(g_lp.z) < clip;
  const bool still = norm(g_f - g_lp) < th_g && norm(a_f - a_lp) < params_.rest_th_acc_g && representable;
  s.rest_time_s = still ? s.rest_time_s + dt_s : 0.0;
  s.rest = s.rest_time_s >= params_.rest_min_time_s;
  if (s.rest && params_.rest_bias_estimation) {
    const Mat3 eye{1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double r = coeffs_.bias_r_rest;
    kalman_update(s.bias_p, s.bias_rad_s, eye, g_lp - s.bias_rad_s, {r, r, r});
  }
}

void RobustEstimator::update_acc(Vec3 acc_g, double dt_s) {
  RobustEstimatorState& s = state_;
  const Vec3 a_i = rotate(s.q_gyr, acc_g);
  const Vec3 a_lp = vec(low_pass<3>(arr(a_i), coeffs_.acc_lp, dt_s, s.acc_lp));
  Vec3 a_e = rotate(s.q_acc, a_lp);
  const double n = norm(a_e);
  if (!(n > 1e-9)) return;
  a_e = a_e / n;
  s.last_acc_earth = a_e;
  const Quat corr = rotation_to_up(a_e);
  s.q_acc = normalized(corr * s.q_acc);
  if (!params_.motion_bias_estimation || s.rest) return;

  // Motion bias: a bias error e (sensor frame) makes low-passed gravity drift in the earth frame at
  // R e; the correction undoes that drift, so -correction/dt measures R e (horizontal part only).
  // R and R*b are low-passed like the accelerometer so the mapping matches the measurement's age.
  const Mat3 r = rotation_matrix(s.q_acc * s.q_gyr);
  const Vec3 rb = mat_vec(r, s.bias_rad_s);
  std::array<double, 12> in{};
  std::copy(r.begin(), r.end(), in.begin());
  in[9] = rb.x;
  in[10] = rb.y;
  in[11] = rb.z;
  const std::array<double, 12> out = low_pass<12>(in, coeffs_.acc_lp, dt_s, s.motion_lp);
  if (!s.acc_lp.running || !s.motion_lp.running) return;
  Mat3 h;
  std::copy(out.begin(), out.begin() + 9, h.begin());
  const Vec3 rb_lp{out[9], out[10], out[11]};
  const Vec3 hb = mat_vec(h, s.bias_rad_s);
  const Vec3 omega_corr{2.0 * corr.x / dt_s, 2.0 * corr.y / dt_s, 0.0};
  const Vec3 nu{-omega_corr.x + rb_lp.x - hb.x, -omega_corr.y + rb_lp.y - hb.y, 0.0};
  const double rm = coeffs_.bias_r_motion;
  const double f = params_.bias_vertical_forgetting_factor;
  kalman_update(s.bias_p, s.bias_rad_s, h, nu, {rm, rm, f > 0.0 ? rm / f : 1e30});
}

void RobustEstimator::update_mag_reference(double dt_s, double gyr_norm_rad_s) {
  RobustEstimatorState& s = state_;
  const double th_dip = params_.mag_dip_th_deg * kDegToRad;
  const double n = s.mag_norm_uT, d = s.mag_dip_rad;
  const double k_ref = gain_for(coeffs_.k_mag_ref, coeffs_.dt_s, dt_s);
  if (s.mag_ref_set) {
    const bool match = std::fabs(n - s.mag_ref_norm_uT) < params_.mag_norm_th * s.mag_ref_norm_uT &&
                       std::fabs(d - s.mag_ref_dip_rad) < th_dip;
    if (match) {
      s.mag_undisturbed_time_s += dt_s;
      if (s.mag_disturbed && s.mag_undisturbed_time_s >= params_.mag_min_undisturbed_time_s) {
        s.mag_disturbed = false;
        const double rejected = std::min(s.mag_disturbed_time_s, params_.mag_unusable_time_s);
        s.mag_recovery_time_s =
            params_.mag_rejection_factor > 0.0 ? rejected / params_.mag_rejection_factor : 0.0;
        s.mag_disturbed_time_s = 0.0;
      }
    } else {
      s.mag_undisturbed_time_s = 0.0;
      s.mag_disturbed = true;
    }
    if (s.mag_disturbed) s.mag_disturbed_time_s += dt_s;
    if (!s.mag_disturbed) {  // follow slow changes of an undisturbed field
      s.mag_ref_norm_uT += k_ref * (n - s.mag_ref_norm_uT);
      s.mag_ref_dip_rad += k_ref * (d - s.mag_ref_dip_rad);
      s.mag_cand_time_s = 0.0;
      return;
    }
  }
  // Disturbed or no reference yet: is there a new, self-consistent field?
  const bool cand_match = std::fabs(n - s.mag_cand_norm_uT) < params_.mag_norm_th * s.mag_cand_norm_uT &&
                          std::fabs(d - s.mag_cand_dip_rad) < th_dip;
  if (!cand_match) {
    s.mag_cand_norm_uT = n;
    s.mag_cand_dip_rad = d;
    s.mag_cand_time_s = 0.0;
    // No reference yet: the heading follows the candidate field provisionally; a different field
    // restarts that alignment (a heading step the reference pose is told about).
    if (!s.mag_ref_set) s.mag_heading_updates = 0.0;
    return;
  }
  s.mag_cand_norm_uT += k_ref * (n - s.mag_cand_norm_uT);
  s.mag_cand_dip_rad += k_ref * (d - s.mag_cand_dip_rad);
  // A new field must prove itself while the sensor turns (an attached magnet turns with it and
  // changes norm and dip); the very first one only needs to be steady.
  if (!s.mag_ref_set || gyr_norm_rad_s >= params_.mag_new_min_gyr_deg_s * kDegToRad)
    s.mag_cand_time_s += dt_s;
  const double needed = s.mag_ref_set ? params_.mag_new_time_s : params_.mag_new_first_time_s;
  if (s.mag_cand_time_s < needed) return;
  // The first reference is the field the heading is already aligned to: no restart, no jump.
  s.mag_ref_set = true;
  s.mag_ref_norm_uT = s.mag_cand_norm_uT;
  s.mag_ref_dip_rad = s.mag_cand_dip_rad;
  s.mag_disturbed = false;
  s.mag_disturbed_time_s = 0.0;
  s.mag_undisturbed_time_s = 0.0;
  s.mag_cand_time_s = 0.0;
}

void RobustEstimator::correct_heading(Vec3 mag_e, double dt_s, bool trusted) {
  RobustEstimatorState& s = state_;
  const double h = std::hypot(mag_e.x, mag_e.y);
  if (!(h > 1e-3 * norm(mag_e))) return;  // field (nearly) vertical: no heading information
  // North is +y in ENU: turn E' about up so the horizontal field points along +y.
  const double delta_mag = wrap_pi(0.5 * kPi - std::atan2(mag_e.y, mag_e.x));
  const double err = wrap_pi(delta_mag - s.delta_rad);
  const double k_filter = gain_for(coeffs_.k_mag, coeffs_.dt_s, dt_s);
  double k = k_filter;
  // An alignment starts at once (k = 1), then averages the field (k = 1/2, 1/3, ...) until the
  // filter gain takes over.
  const bool restart = s.mag_heading_updates <= 0.0;
  const bool averaging = s.mag_heading_updates * k < 1.0;
  if (averaging) k = std::max(k, 1.0 / (s.mag_heading_updates + 1.0));
  s.mag_heading_updates = std::min(s.mag_heading_updates + 1.0, 1e12);
  const bool recovering = s.mag_recovery_time_s > 0.0;
  if (recovering) {
    k = std::min(1.0, k * params_.mag_rejection_factor);
    s.mag_recovery_time_s = std::max(0.0, s.mag_recovery_time_s - dt_s);
  }
  s.delta_rad = wrap_pi(s.delta_rad + k * err);
  if (restart && s.heading_output) {  // the heading frame moved under an orientation already output
    s.heading_step_rad = wrap_pi(s.heading_step_rad + k * err);
    ++s.heading_alignments;
  }
  // In steady state the correction rate k err / dt is the vertical drift the bias error causes.
  if (trusted && !averaging && !recovering && !s.rest && params_.mag_bias_estimation && dt_s > 0.0)
    update_mag_bias(k_filter * err / dt_s, dt_s);
}

void RobustEstimator::update_mag_bias(double omega_h_rad_s, double dt_s) {
  RobustEstimatorState& s = state_;
  // A vertical bias error e_v (earth frame) turns the estimate about up at e_v; the correction
  // turns delta back: omega_h = -e_v. Measurement of (R b)_z: lp(u . b) - omega_h, with u the
  // sensor's up direction (row 3 of R) low-passed like the correction ages (tau_mag).
  const Mat3 r = rotation_matrix(s.q_acc * s.q_gyr);
  const std::array<double, 4> x{r[6], r[7], r[8],
                                r[6] * s.bias_rad_s.x + r[7] * s.bias_rad_s.y + r[8] * s.bias_rad_s.z};
  const double k = gain_for(coeffs_.k_mag, coeffs_.dt_s, dt_s);
  for (std::size_t i = 0; i < x.size(); ++i)
    s.mag_bias_lp[i] = s.mag_bias_lp_set ? s.mag_bias_lp[i] + k * (x[i] - s.mag_bias_lp[i]) : x[i];
  s.mag_bias_lp_set = true;
  const Vec3 hu{s.mag_bias_lp[0], s.mag_bias_lp[1], s.mag_bias_lp[2]};
  const double nu = s.mag_bias_lp[3] - omega_h_rad_s - dot(hu, s.bias_rad_s);
  // Integral step along the (low-passed) up direction: weaker when the hand turned a lot, and
  // scaled by how uncertain that bias component still is (u^T P u relative to the initial
  // variance): a bias measured at rest is not dragged by the heading correction's transients.
  const Mat3& p = s.bias_p;
  const double pu = hu.x * (p[0] * hu.x + p[1] * hu.y + p[2] * hu.z) +
                    hu.y * (p[3] * hu.x + p[4] * hu.y + p[5] * hu.z) +
                    hu.z * (p[6] * hu.x + p[7] * hu.y + p[8] * hu.z);
  const double weight = coeffs_.bias_p0 > 0.0 ? std::min(1.0, pu / coeffs_.bias_p0) : 1.0;
  const double ki = coeffs_.dt_s > 0.0 ? weight * coeffs_.k_mag_bias * dt_s / coeffs_.dt_s : 0.0;
  const double clip = params_.bias_clip_deg_s * kDegToRad;
  const Vec3 b = s.bias_rad_s + hu * (ki * nu);
  s.bias_rad_s = {clamp(b.x, -clip, clip), clamp(b.y, -clip, clip), clamp(b.z, -clip, clip)};
}

void RobustEstimator::update_mag(Vec3 mag_uT, double gyr_norm_rad_s, double dt_s) {
  RobustEstimatorState& s = state_;
  const Vec3 m_e = rotate(s.q_acc * s.q_gyr, mag_uT);
  const double n = norm(m_e);
  if (!(n > 1e-6) || !std::isfinite(n)) return;
  const double dip = std::asin(clamp(m_e.z / n, -1.0, 1.0));
  if (!s.mag_seen) {
    s.mag_seen = true;
    s.mag_norm_uT = n;
    s.mag_dip_rad = dip;
  } else {
    const double k = gain_for(coeffs_.k_mag_current, coeffs_.dt_s, dt_s);
    s.mag_norm_uT += k * (n - s.mag_norm_uT);
    s.mag_dip_rad += k * (dip - s.mag_dip_rad);
  }
  if (!params_.mag_disturbance_rejection) {
    s.mag_status = MagStatus::ok;
    correct_heading(m_e, dt_s, true);
    return;
  }
  update_mag_reference(dt_s, gyr_norm_rad_s);
  if (!s.mag_ref_set) {
    // Learning the reference: the heading is aligned to the steady candidate field at once and
    // corrected smoothly (not trusted for the bias), so a pose captured now does not see a jump
    // when the reference is set.
    s.mag_status = MagStatus::learning;
    correct_heading(m_e, dt_s, false);
  } else if (s.mag_disturbed) {
    s.mag_status =
        s.mag_disturbed_time_s >= params_.mag_unusable_time_s ? MagStatus::unusable : MagStatus::disturbed;
  } else {
    s.mag_status = MagStatus::ok;
    correct_heading(m_e, dt_s, true);
  }
}

Quat RobustEstimator::update(const ImuSample& smp, double dt_s) {
  RobustEstimatorState& s = state_;
  s.heading_step_rad = 0.0;
  const ScreenedSample sc = screen_sample(smp, dt_s, params_.limits, s.counters);
  if (!sc.integrate) return orientation();
  update_coefficients(dt_s);
  if (s.bias_p[0] <= 0.0) s.bias_p = {coeffs_.bias_p0, 0, 0, 0, coeffs_.bias_p0, 0, 0, 0, coeffs_.bias_p0};
  for (int i = 0; i < 9; i += 4) s.bias_p[i] += coeffs_.bias_v;  // the bias may wander

  const Vec3 w_raw = smp.gyr_deg_s * kDegToRad;
  const Vec3 w = w_raw - s.bias_rad_s;
  s.q_gyr = normalized(s.q_gyr * from_rotation_vector(w * dt_s));
  if (sc.acc_trusted) {
    update_rest(w_raw, smp.acc_g, dt_s);
    update_acc(smp.acc_g, dt_s);
  } else {  // a saturated sensor is never at rest, and its readings must not enter the filters
    s.rest_time_s = 0.0;
    s.rest = false;
  }
  const double clip = params_.bias_clip_deg_s * kDegToRad;
  s.bias_rad_s = {clamp(s.bias_rad_s.x, -clip, clip), clamp(s.bias_rad_s.y, -clip, clip),
                  clamp(s.bias_rad_s.z, -clip, clip)};
  // The magnetometer may run slower than the gyro (every n-th sample): its filters and timers
  // advance by the time since its previous sample (at most 1 s).
  s.mag_elapsed_s = std::min(s.mag_elapsed_s + dt_s, 1.0);
  if (params_.use_mag && sc.mag_usable) {
    update_mag(smp.mag_uT, norm(w), s.mag_elapsed_s);
    s.mag_elapsed_s = 0.0;
  } else {
    s.mag_status = MagStatus::absent;
  }
  if (!is_finite(orientation()) || !is_finite(s.bias_rad_s)) {
    const EstimatorCounters c = s.counters;
    reset();
    state_.counters = c;
    ++state_.counters.numeric_resets;
  }
  state_.heading_output = true;
  return orientation();
}

Quat RobustEstimator::reacquire(const ImuSample& smp) {
  RobustEstimatorState& s = state_;
  s.heading_step_rad = 0.0;  // the step, if any, comes with the next magnetometer sample
  const double lim = params_.limits.acc_saturation_g;
  const Vec3& a = smp.acc_g;
  if (!is_finite(a) || !(norm(a) > 0.0) || std::fabs(a.x) >= lim || std::fabs(a.y) >= lim ||
      std::fabs(a.z) >= lim)
    return orientation();
  // The filters' history belongs to the stale attitude: they restart (averaging) from the next sample.
  s.acc_lp = {}, s.motion_lp = {}, s.rest_gyr_lp = {}, s.rest_acc_lp = {}, s.tremor_gyr_lp = {},
  s.tremor_acc_lp = {};
  s.rest_time_s = 0.0, s.rest = false, s.mag_bias_lp_set = false;
  s.q_acc = normalized(rotation_to_up(normalized(rotate(s.q_acc * s.q_gyr, a))) * s.q_acc);
  s.last_acc_earth = {0.0, 0.0, 1.0};
  s.mag_heading_updates = 0.0;  // the next trusted field re-aligns the heading at once
  return orientation();
}

Quat RobustEstimator::orientation_6d() const { return normalized(state_.q_acc * state_.q_gyr); }

Quat RobustEstimator::orientation() const {
  const Quat qd = from_axis_angle({0.0, 0.0, 1.0}, state_.delta_rad);
  return normalized(qd * (state_.q_acc * state_.q_gyr));
}

void RobustEstimator::set_state(const RobustEstimatorState& s) {
  state_ = s;
  coeffs_ = s.coeff_dt_s > 0.0 ? make_coefficients(params_, s.coeff_dt_s) : RobustEstimatorCoefficients{};
}

void RobustEstimator::reset() {
  state_ = RobustEstimatorState{};
  coeffs_ = RobustEstimatorCoefficients{};
}

}  // namespace g2u
