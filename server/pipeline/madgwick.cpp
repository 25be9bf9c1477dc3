// Madgwick's gradient-descent orientation filter (2010 report maths), IMU and MARG paths.
#include "g2u/madgwick.hpp"

#include <cmath>

namespace g2u {

namespace {

/// qdot = 0.5 q (x) (0, w): rate of change of the orientation from the gyro.
inline Quat gyro_rate(Quat q, Vec3 w) {
  return {0.5 * (-q.x * w.x - q.y * w.y - q.z * w.z), 0.5 * (q.w * w.x + q.y * w.z - q.z * w.y),
          0.5 * (q.w * w.y - q.x * w.z + q.z * w.x), 0.5 * (q.w * w.z + q.x * w.y - q.y * w.x)};
}

/// Adds J_g^T f_g (report eq. 25-26): gravity (0,0,1) seen in the sensor frame vs unit acc a.
inline void add_gravity_gradient(Quat q, Vec3 a, Quat& g) {
  const double f0 = 2.0 * (q.x * q.z - q.w * q.y) - a.x;
  const double f1 = 2.0 * (q.w * q.x + q.y * q.z) - a.y;
  const double f2 = 2.0 * (0.5 - q.x * q.x - q.y * q.y) - a.z;
  g.w += -2.0 * q.y * f0 + 2.0 * q.x * f1;
  g.x += 2.0 * q.z * f0 + 2.0 * q.w * f1 - 4.0 * q.x * f2;
  g.y += -2.0 * q.w * f0 + 2.0 * q.z * f1 - 4.0 * q.y * f2;
  g.z += 2.0 * q.x * f0 + 2.0 * q.y * f1;
}

/// Adds J_b^T f_b (report eq. 29-30) for the earth field b = (bx, 0, bz) vs unit mag m.
inline void add_field_gradient(Quat q, Vec3 m, double bx, double bz, Quat& g) {
  const double tbx = 2.0 * bx, tbz = 2.0 * bz, fbx = 4.0 * bx, fbz = 4.0 * bz;
  const double f0 = tbx * (0.5 - q.y * q.y - q.z * q.z) + tbz * (q.x * q.z - q.w * q.y) - m.x;
  const double f1 = tbx * (q.x * q.y - q.w * q.z) + tbz * (q.w * q.x + q.y * q.z) - m.y;
  const double f2 = tbx * (q.w * q.y + q.x * q.z) + tbz * (0.5 - q.x * q.x - q.y * q.y) - m.z;
  g.w += -tbz * q.y * f0 + (-tbx * q.z + tbz * q.x) * f1 + tbx * q.y * f2;
  g.x += tbz * q.z * f0 + (tbx * q.y + tbz * q.w) * f1 + (tbx * q.z - fbz * q.x) * f2;
  g.y += (-fbx * q.y - tbz * q.w) * f0 + (tbx * q.x + tbz * q.z) * f1 + (tbx * q.w - fbz * q.y) * f2;
  g.z += (-fbx * q.z + tbz * q.x) * f0 + (-tbx * q.w + tbz * q.y) * f1 + tbx * q.x * f2;
}

/// q + (qdot - beta * grad/|grad|) * dt, renormalised (a zero gradient means no correction).
inline Quat integrate(Quat q, Quat qdot, Quat grad, double beta, double dt_s) {
  const double gn2 = grad.w * grad.w + grad.x * grad.x + grad.y * grad.y + grad.z * grad.z;
  if (gn2 > 0.0) {
    const double k = beta / std::sqrt(gn2);
    qdot = {qdot.w - k * grad.w, qdot.x - k * grad.x, qdot.y - k * grad.y, qdot.z - k * grad.z};
  }
  const Quat r{q.w + qdot.w * dt_s, q.x + qdot.x * dt_s, q.y + qdot.y * dt_s, q.z + qdot.z * dt_s};
  return normalized(r);
}

/// Unit quaternion of a proper rotation matrix given by its rows (earth axes in sensor coordinates).
Quat from_rows(Vec3 r0, Vec3 r1, Vec3 r2) {
  const double tr = r0.x + r1.y + r2.z;
  Quat q;
  if (tr > 0.0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (r2.y - r1.z) / s, (r0.z - r2.x) / s, (r1.x - r0.y) / s};
  } else if (r0.x > r1.y && r0.x > r2.z) {
    const double s = 2.0 * std::sqrt(1.0 + r0.x - r1.y - r2.z);
    q = {(r2.y - r1.z) / s, 0.25 * s, (r0.y + r1.x) / s, (r0.z + r2.x) / s};
  } else if (r1.y > r2.z) {
    const double s = 2.0 * std::sqrt(1.0 + r1.y - r0.x - r2.z);
    q = {(r0.z - r2.x) / s, (r0.y + r1.x) / s, 0.25 * s, (r1.z + r2.y) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r2.z - r0.x - r1.y);
    q = {(r1.x - r0.y) / s, (r0.z + r2.x) / s, (r1.z + r2.y) / s, 0.25 * s};
  }
  return normalized(q);
}

}  // namespace

Quat Madgwick::step_imu(Quat q, Vec3 w, Vec3 acc, double beta, double dt_s) {
  const Quat qdot = gyro_rate(q, w);
  Quat grad{0.0, 0.0, 0.0, 0.0};
  const double an = norm(acc);
  if (an > 0.0) add_gravity_gradient(q, acc / an, grad);
  return integrate(q, qdot, grad, beta, dt_s);
}

Quat Madgwick::step_marg(Quat q, Vec3 w, Vec3 acc, Vec3 mag, double beta, double dt_s,
                         bool legacy_half_field) {
  const double an = norm(acc);
  const double mn = norm(mag);
  if (!(mn > 0.0)) return step_imu(q, w, acc, beta, dt_s);
  const Quat qdot = gyro_rate(q, w);
  Quat grad{0.0, 0.0, 0.0, 0.0};
  if (an > 0.0) {
    const Vec3 m = mag / mn;
    const Vec3 h = rotate(q, m);  // measured field in the earth frame
    add_gravity_gradient(q, acc / an, grad);
    // The report's b = (|h_xy|, 0, h_z). The original code named |h_xy| "2bx" and so used b / 2.
    const double k = legacy_half_field ? 0.5 : 1.0;
    add_field_gradient(q, m, k * std::sqrt(h.x * h.x + h.y * h.y), k * h.z, grad);
  }
  return integrate(q, qdot, grad, beta, dt_s);
}

Quat Madgwick::from_acc_mag(Vec3 acc, Vec3 mag) {
  const Vec3 up = normalized(acc);
  Vec3 west = cross(up, mag);
  if (!(norm(west) > 1e-9 * norm(mag)) || !(norm(mag) > 0.0)) {
    // No usable field: heading 0, i.e. the sensor x axis projected on the horizontal is north.
    west = cross(up, Vec3{1.0, 0.0, 0.0});
    if (!(norm(west) > 1e-6)) west = cross(up, Vec3{0.0, 1.0, 0.0});
  }
  west = normalized(west);
  const Vec3 north = cross(west, up);
  return from_rows(north, west, up);
}

Quat Madgwick::update(const ImuSample& s, double dt_s) {
  state_.heading_step_rad = 0.0;
  const ScreenedSample sc = screen_sample(s, dt_s, params_.limits, state_.counters);
  if (!sc.integrate) return orientation();
  const bool mag = params_.use_mag && sc.mag_usable;
  const Vec3 w = s.gyr_deg_s * kDegToRad;
  if (params_.init_from_first_sample && !state_.initialised) {
    if (!sc.acc_trusted || !(norm(s.acc_g) > 0.0)) return orientation();
    state_.q_nwu = from_acc_mag(s.acc_g, mag ? s.mag_uT : Vec3{});
    state_.initialised = true;
    return orientation();
  }
  state_.initialised = true;
  const Vec3 acc = sc.acc_trusted ? s.acc_g : Vec3{};  // zero acc: gyro only for this sample
  state_.q_nwu =
      mag ? step_marg(state_.q_nwu, w, acc, s.mag_uT, params_.beta, dt_s, params_.legacy_half_field)
          : step_imu(state_.q_nwu, w, acc, params_.beta, dt_s);
  return orientation();
}

Quat Madgwick::reacquire(const ImuSample& s) {
  state_.heading_step_rad = 0.0;
  const InputLimits& lim = params_.limits;
  const Vec3& a = s.acc_g;
  const double an = norm(a);
  if (!is_finite(a) || !(an > 0.0) || std::fabs(a.x) >= lim.acc_saturation_g ||
      std::fabs(a.y) >= lim.acc_saturation_g || std::fabs(a.z) >= lim.acc_saturation_g) {
    return orientation();
  }
  // The smallest rotation turning the measured up (in the earth frame of the estimate) onto +z.
  const Vec3 u = rotate(state_.q_nwu, a / an);
  const Quat tilt =
      1.0 + u.z < 1e-12 ? Quat{0.0, 1.0, 0.0, 0.0} : normalized(Quat{1.0 + u.z, u.y, -u.x, 0.0});
  Quat q = normalized(tilt * state_.q_nwu);
  const Vec3& m = s.mag_uT;
  const bool mag = params_.use_mag && s.has_mag && is_finite(m) && std::fabs(m.x) <= lim.mag_max_uT &&
                   std::fabs(m.y) <= lim.mag_max_uT && std::fabs(m.z) <= lim.mag_max_uT &&
                   norm(cross(a / an, m)) > 1e-3 * norm(m);  // not a vertical field
  if (mag) {
    // Same up, heading from the field: the two differ by a turn about up, the reported step.
    const Quat qm = from_acc_mag(a, m);
    const Quat d = qm * conj(q);
    state_.heading_step_rad = std::remainder(2.0 * std::atan2(d.z, d.w), 2.0 * kPi);
    q = qm;
  }
  state_.q_nwu = q;
  state_.initialised = true;
  return orientation();
}

Quat Madgwick::orientation() const { return kNwuToEnu * state_.q_nwu; }

void Madgwick::set_state(const MadgwickState& s) {
  state_ = s;
  // Keep a restored unit quaternion bit-exact (replay); repair only a broken one.
  const double n = norm(s.q_nwu);
  if (!is_finite(s.q_nwu) || !(n > 0.0)) {
    state_.q_nwu = Quat{};
  } else if (std::fabs(n - 1.0) > 1e-9) {
    state_.q_nwu = normalized(s.q_nwu);
  }
}

bool Madgwick::set_beta(double beta) {
  if (!std::isfinite(beta) || beta < 0.0) return false;
  params_.beta = beta;
  return true;
}

}  // namespace g2u
