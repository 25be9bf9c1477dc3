// Multicopter model, the time part: fixed substeps, guidance, dynamics, contacts, battery.
#include <cmath>

#include "uav/sim/multicopter.hpp"
#include "uav/sim/sim_math.hpp"

namespace g2u::sim {
namespace {}  // namespace

void Multicopter::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    ++s_.clamped_steps;
    return;
  }
  if (dt_s > p_.max_dt_s) {
    dt_s = p_.max_dt_s;
    ++s_.clamped_steps;
  }
  // Integer nanoseconds: 1 x 100 ms and 50 x 2 ms run exactly the same substeps.
  s_.pending_ns += std::llround(dt_s * 1e9);
  while (s_.pending_ns >= substep_ns_) {
    s_.pending_ns -= substep_ns_;
    substep();
  }
}

void Multicopter::substep() {
  s_.time_ns += substep_ns_;
  const Vec3 wind = wind_.step(h_);
  const Vec3 p0 = s_.pos_ned_m;
  if (s_.phase == Phase::on_ground) {
    step_on_ground();
  } else if (s_.armed) {
    step_flying(wind);
  } else {
    step_falling(wind);
  }
  if (s_.phase != Phase::on_ground) {
    resolve_ground();
    resolve_obstacles();
    resolve_fence();
    detect_gates(p0);
  }
  move_held_object();
  update_battery();
  s_.wind = wind_.state();
  s_.battery = battery_.state();
}

void Multicopter::step_on_ground() {
  s_.vel_ned_m_s = {};
  s_.accel_ned_m_s2 = {};
  s_.thrust_ned_m_s2 = {};
  s_.yaw_rate_deg_s = 0.0;
  s_.wind_estimate_ned_m_s = {};
  if (!s_.armed) return;
  if (s_.setpoint.down_m_s < -p_.liftoff_climb_m_s) {
    s_.phase = Phase::in_air;
    s_.guidance = Guidance::velocity;
    emit(EventKind::liftoff, "", 0.0);
    return;
  }
  s_.armed_on_ground_s += h_;
  const double limit = s_.landed_after_flight ? p_.auto_disarm_s : p_.preflight_disarm_s;
  if (s_.armed_on_ground_s >= limit) {
    s_.armed = false;
    s_.setpoint = {};
    emit(EventKind::auto_disarmed, "", 0.0);
  }
}

Vec3 Multicopter::guidance_velocity_ned(double* yaw_rate_sp_deg_s) const {
  *yaw_rate_sp_deg_s = 0.0;
  const double k = p_.position_gain_1_s;
  const Vec3 err = s_.hold_pos_ned_m - s_.pos_ned_m;
  const Vec3 xy = limit_horizontal({k * err.x, k * err.y, 0.0}, p_.hold_max_speed_m_s);
  switch (s_.phase) {
    case Phase::taking_off:
      return {xy.x, xy.y, clamp(k * err.z, -p_.takeoff_climb_rate_m_s, p_.max_descent_rate_m_s)};
    case Phase::landing:
      return {xy.x, xy.y, p_.land_descent_rate_m_s};
    case Phase::on_ground:
      return {};
    case Phase::in_air:
      break;
  }
  if (s_.guidance == Guidance::hold) {
    return {xy.x, xy.y, clamp(k * err.z, -p_.max_climb_rate_m_s, p_.max_descent_rate_m_s)};
  }
  // Body frame (heading only) to NED.
  const double c = std::cos(s_.yaw_rad), s = std::sin(s_.yaw_rad);
  const VelocitySetpoint& sp = s_.setpoint;
  *yaw_rate_sp_deg_s = sp.yaw_rate_deg_s;
  return {c * sp.forward_m_s - s * sp.right_m_s, s * sp.forward_m_s + c * sp.right_m_s, sp.down_m_s};
}

void Multicopter::step_flying(Vec3 wind) {
  double yaw_rate_sp = 0.0;
  Vec3 v_sp = limit_horizontal(guidance_velocity_ned(&yaw_rate_sp), p_.max_horizontal_speed_m_s);
  v_sp.z = clamp(v_sp.z, -p_.max_climb_rate_m_s, p_.max_descent_rate_m_s);
  // First-order tracking with an acceleration limit (the closed velocity loop of an autopilot).
  const Vec3 dv = v_sp - s_.vel_ned_m_s;
  const double tau = p_.velocity_tau_s;
  const Vec3 a_h = limit_horizontal({dv.x / tau, dv.y / tau, 0.0}, p_.max_accel_m_s2);
  const double a_z = clamp(dv.z / tau, -p_.max_vertical_accel_m_s2, p_.max_vertical_accel_m_s2);
  // The controller compensates the drag of the wind it has estimated; the error is a disturbance.
  s_.wind_estimate_ned_m_s =
      s_.wind_estimate_ned_m_s + (wind - s_.wind_estimate_ned_m_s) * (h_ / p_.wind_estimate_tau_s);
  const Vec3 wind_err = wind - s_.wind_estimate_ned_m_s;
  const Vec3 a{a_h.x + p_.drag_1_s * wind_err.x, a_h.y + p_.drag_1_s * wind_err.y, a_z};
  s_.vel_ned_m_s = s_.vel_ned_m_s + a * h_;
  s_.vel_ned_m_s = limit_horizontal(s_.vel_ned_m_s, p_.max_horizontal_speed_m_s);
  s_.pos_ned_m = s_.pos_ned_m + s_.vel_ned_m_s * h_;
  s_.accel_ned_m_s2 = a;
  update_thrust(a, wind);

  const double r_sp = clamp(yaw_rate_sp, -p_.max_yaw_rate_deg_s, p_.max_yaw_rate_deg_s);
  const double r_acc = clamp((r_sp - s_.yaw_rate_deg_s) / p_.yaw_rate_tau_s, -p_.max_yaw_accel_deg_s2,
                             p_.max_yaw_accel_deg_s2);
  s_.yaw_rate_deg_s += r_acc * h_;
  s_.yaw_rad = wrap_pi(s_.yaw_rad + s_.yaw_rate_deg_s * kDegToRad * h_);

  if (s_.phase == Phase::taking_off && -s_.pos_ned_m.z >= s_.takeoff_alt_m - p_.takeoff_tolerance_m) {
    s_.phase = Phase::in_air;
    s_.guidance = Guidance::hold;
    s_.hold_pos_ned_m.z = -s_.takeoff_alt_m;
  }
}

void Multicopter::step_falling(Vec3 wind) {
  // Motors off: gravity and drag only.
  const Vec3 a{p_.drag_1_s * (wind.x - s_.vel_ned_m_s.x), p_.drag_1_s * (wind.y - s_.vel_ned_m_s.y),
               kGravity_m_s2 - p_.drag_1_s * s_.vel_ned_m_s.z};
  s_.vel_ned_m_s = s_.vel_ned_m_s + a * h_;
  s_.pos_ned_m = s_.pos_ned_m + s_.vel_ned_m_s * h_;
  s_.accel_ned_m_s2 = a;
  s_.thrust_ned_m_s2 = {};
  s_.yaw_rate_deg_s *= 1.0 - h_ / p_.yaw_rate_tau_s;
  s_.yaw_rad = wrap_pi(s_.yaw_rad + s_.yaw_rate_deg_s * kDegToRad * h_);
}

void Multicopter::update_thrust(Vec3 a, Vec3 wind) {
  // Specific thrust = acceleration - drag - gravity (NED).
  s_.thrust_ned_m_s2 = {a.x - p_.drag_1_s * (wind.x - s_.vel_ned_m_s.x),
                        a.y - p_.drag_1_s * (wind.y - s_.vel_ned_m_s.y), a.z - kGravity_m_s2};
}

bool Multicopter::wants_descent() const {
  switch (s_.phase) {
    case Phase::landing:
      return true;
    case Phase::taking_off:
      return false;
    case Phase::on_ground:
      return true;
    case Phase::in_air:
      break;
  }
  if (s_.guidance == Guidance::hold) return s_.hold_pos_ned_m.z > -p_.takeoff_tolerance_m;
  return s_.setpoint.down_m_s > -p_.liftoff_climb_m_s;
}

void Multicopter::resolve_ground() {
  if (s_.pos_ned_m.z < 0.0) {
    s_.ground_contact_s = 0.0;
    if (s_.pos_ned_m.z < -p_.contact_release_m) s_.ground_impact = false;
    return;
  }
  const double impact = s_.vel_ned_m_s.z;
  s_.pos_ned_m.z = 0.0;
  if (impact > p_.hard_landing_m_s && !s_.ground_impact) {
    s_.ground_impact = true;
    emit(EventKind::collision, "ground", impact);
    if (s_.held_object >= 0 && impact >= p_.drop_impact_m_s) let_go(EventKind::object_dropped);
  }
  if (s_.vel_ned_m_s.z > 0.0) s_.vel_ned_m_s.z = 0.0;
  if (!s_.armed) {
    touch_down();
    return;
  }
  if (!wants_descent()) {
    s_.ground_contact_s = 0.0;
    return;
  }
  s_.ground_contact_s += h_;
  if (s_.ground_contact_s >= p_.land_detect_s) touch_down();
}

void Multicopter::touch_down() {
  const double speed = norm(s_.vel_ned_m_s);
  s_.phase = Phase::on_ground;
  s_.guidance = Guidance::hold;
  s_.setpoint = {};
  s_.vel_ned_m_s = {};
  s_.accel_ned_m_s2 = {};
  s_.thrust_ned_m_s2 = {};
  s_.yaw_rate_deg_s = 0.0;
  s_.ground_contact_s = 0.0;
  s_.armed_on_ground_s = 0.0;
  s_.landed_after_flight = true;
  s_.hold_pos_ned_m = s_.pos_ned_m;
  emit(EventKind::touchdown, "ground", speed);
}

void Multicopter::resolve_obstacles() {
  std::size_t idx = 0;
  auto handle = [this, &idx](const auto& ob) {
    std::uint8_t& flag = s_.obstacle_contact[idx++];
    const std::optional<Contact> c = sphere_contact(ob, s_.pos_ned_m, p_.radius_m);
    if (!c) {
      if (flag && !sphere_contact(ob, s_.pos_ned_m, p_.radius_m + p_.contact_release_m)) flag = 0;
      return;
    }
    // Inelastic contact: push out, remove the velocity into the solid.
    s_.pos_ned_m = s_.pos_ned_m + c->normal * c->penetration_m;
    const double vn = dot(s_.vel_ned_m_s, c->normal);
    if (vn < 0.0) s_.vel_ned_m_s = s_.vel_ned_m_s - c->normal * vn;
    if (flag) return;
    flag = 1;
    const double impact = vn < 0.0 ? -vn : 0.0;
    emit(EventKind::collision, ob.name, impact);
    if (s_.held_object >= 0 && impact >= p_.drop_impact_m_s) let_go(EventKind::object_dropped);
  };
  for (const BoxObstacle& b : world_.boxes) handle(b);
  for (const CylinderObstacle& c : world_.cylinders) handle(c);
}

void Multicopter::resolve_fence() {
  const Vec3 lo = world_.bounds_min_ned_m, hi = world_.bounds_max_ned_m;
  Vec3& p = s_.pos_ned_m;
  Vec3& v = s_.vel_ned_m_s;
  bool hit = false;
  auto axis = [&hit](double& x, double& vx, double min, double max) {
    if (x < min) {
      x = min;
      if (vx < 0.0) vx = 0.0;
      hit = true;
    } else if (x > max) {
      x = max;
      if (vx > 0.0) vx = 0.0;
      hit = true;
    }
  };
  axis(p.x, v.x, lo.x, hi.x);
  axis(p.y, v.y, lo.y, hi.y);
  axis(p.z, v.z, lo.z, 1e9);  // the ground is resolved separately
  const double m = p_.contact_release_m;
  if (hit && !s_.fence_contact) {
    s_.fence_contact = true;
    emit(EventKind::collision, "bounds", norm(v));
  } else if (!hit && p.x > lo.x + m && p.x < hi.x - m && p.y > lo.y + m && p.y < hi.y - m && p.z > lo.z + m) {
    s_.fence_contact = false;
  }
}

void Multicopter::detect_gates(Vec3 p0) {
  for (const Gate& g : world_.gates) {
    const int dir = gate_crossing(g, p0, s_.pos_ned_m);
    if (dir != 0) emit(EventKind::gate_passed, g.name, norm(s_.vel_ned_m_s), dir);
  }
}

void Multicopter::move_held_object() {
  if (s_.held_object < 0) return;
  s_.objects[s_.held_object].pos_ned_m = s_.pos_ned_m + Vec3{0.0, 0.0, p_.gripper_offset_m};
}

void Multicopter::update_battery() {
  double current_a = p_.avionics_current_a;
  if (s_.armed && s_.phase == Phase::on_ground) {
    current_a = p_.idle_current_a;
  } else if (s_.armed) {
    const double payload = s_.held_object >= 0 ? world_.objects[s_.held_object].mass_kg : 0.0;
    const double m = (p_.mass_kg + payload) / p_.mass_kg;
    const double load = m * norm(s_.thrust_ned_m_s2) / kGravity_m_s2;  // power ~ thrust^1.5
    const double climb = s_.vel_ned_m_s.z < 0.0 ? -s_.vel_ned_m_s.z : 0.0;
    current_a = p_.hover_current_a * load * std::sqrt(load) + p_.climb_current_a_per_m_s * climb;
  }
  battery_.step(current_a, h_);
  const double pct = battery_.remaining_pct();
  if (pct < p_.battery_low_pct && !s_.battery_low_sent) {
    s_.battery_low_sent = true;
    emit(EventKind::battery_low, "", pct);
  }
  if (pct < p_.battery_critical_pct && !s_.battery_critical_sent) {
    s_.battery_critical_sent = true;
    emit(EventKind::battery_critical, "", pct);
    if (s_.armed && (s_.phase == Phase::in_air || s_.phase == Phase::taking_off)) {
      s_.phase = Phase::landing;
      s_.hold_pos_ned_m = s_.pos_ned_m;
    }
  }
}

}  // namespace g2u::sim
