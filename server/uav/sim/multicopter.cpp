// Multicopter model: commands and their rules, fixed-substep dynamics, contacts, gripper, battery.
#include "uav/sim/multicopter.hpp"

#include <cmath>

#include "uav/sim/sim_math.hpp"

namespace g2u::sim {
namespace {

constexpr double kNsPerS = 1e9;

bool finite_sp(const VelocitySetpoint& s) {
  return std::isfinite(s.forward_m_s) && std::isfinite(s.right_m_s) && std::isfinite(s.down_m_s) &&
         std::isfinite(s.yaw_rate_deg_s);
}

double positive_or(double v, double def) { return (std::isfinite(v) && v > 0.0) ? v : def; }

}  // namespace

const char* to_string(Result r) {
  switch (r) {
    case Result::accepted:
      return "accepted";
    case Result::denied_not_armed:
      return "denied_not_armed";
    case Result::denied_in_air:
      return "denied_in_air";
    case Result::denied_on_ground:
      return "denied_on_ground";
    case Result::denied_busy:
      return "denied_busy";
    case Result::denied_bad_value:
      return "denied_bad_value";
    case Result::denied_battery_low:
      return "denied_battery_low";
  }
  return "unknown";
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::on_ground:
      return "on_ground";
    case Phase::taking_off:
      return "taking_off";
    case Phase::in_air:
      return "in_air";
    case Phase::landing:
      return "landing";
  }
  return "unknown";
}

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::collision:
      return "collision";
    case EventKind::gate_passed:
      return "gate_passed";
    case EventKind::object_grasped:
      return "object_grasped";
    case EventKind::grasp_missed:
      return "grasp_missed";
    case EventKind::object_released:
      return "object_released";
    case EventKind::object_dropped:
      return "object_dropped";
    case EventKind::liftoff:
      return "liftoff";
    case EventKind::touchdown:
      return "touchdown";
    case EventKind::auto_disarmed:
      return "auto_disarmed";
    case EventKind::battery_low:
      return "battery_low";
    case EventKind::battery_critical:
      return "battery_critical";
  }
  return "unknown";
}

Multicopter::Multicopter(const MulticopterParams& p, World world)
    : p_(p), world_(std::move(world)), wind_(world_.wind), battery_(p.battery) {
  p_.substep_s = clamp(positive_or(p_.substep_s, 0.002), 1e-4, 0.02);
  substep_ns_ = std::llround(p_.substep_s * kNsPerS);
  h_ = static_cast<double>(substep_ns_) / kNsPerS;
  // Anything that must be positive falls back to its default when it is not (or is NaN).
  const MulticopterParams d;
  for (auto field : {&MulticopterParams::max_dt_s,
                     &MulticopterParams::velocity_tau_s,
                     &MulticopterParams::max_accel_m_s2,
                     &MulticopterParams::max_vertical_accel_m_s2,
                     &MulticopterParams::max_horizontal_speed_m_s,
                     &MulticopterParams::max_climb_rate_m_s,
                     &MulticopterParams::max_descent_rate_m_s,
                     &MulticopterParams::max_yaw_rate_deg_s,
                     &MulticopterParams::yaw_rate_tau_s,
                     &MulticopterParams::max_yaw_accel_deg_s2,
                     &MulticopterParams::position_gain_1_s,
                     &MulticopterParams::hold_max_speed_m_s,
                     &MulticopterParams::takeoff_climb_rate_m_s,
                     &MulticopterParams::takeoff_tolerance_m,
                     &MulticopterParams::min_takeoff_alt_m,
                     &MulticopterParams::max_takeoff_alt_m,
                     &MulticopterParams::land_descent_rate_m_s,
                     &MulticopterParams::radius_m,
                     &MulticopterParams::wind_estimate_tau_s,
                     &MulticopterParams::mass_kg}) {
    p_.*field = positive_or(p_.*field, d.*field);
  }
  reset();
}

void Multicopter::reset() {
  s_ = MulticopterState{};
  s_.pos_ned_m = world_.start.pos_ned_m;
  s_.hold_pos_ned_m = s_.pos_ned_m;
  s_.yaw_rad = wrap_pi(world_.start.heading_deg * kDegToRad);
  s_.obstacle_contact.assign(world_.boxes.size() + world_.cylinders.size(), 0);
  for (const GraspableObject& o : world_.objects) s_.objects.push_back({o.pos_ned_m, false});
  wind_.reset();
  battery_.reset();
  s_.wind = wind_.state();
  s_.battery = battery_.state();
  events_.clear();
}

void Multicopter::set_state(const MulticopterState& s) {
  s_ = s;
  s_.obstacle_contact.resize(world_.boxes.size() + world_.cylinders.size(), 0);
  s_.objects.resize(world_.objects.size());
  if (s_.held_object >= static_cast<int>(s_.objects.size())) s_.held_object = -1;
  wind_.set_state(s_.wind);
  battery_.set_state(s_.battery);
}

Result Multicopter::count(Result r) {
  if (r != Result::accepted) ++s_.rejected_commands;
  return r;
}

void Multicopter::emit(EventKind k, const std::string& name, double speed_m_s, int direction) {
  if (events_.size() >= p_.max_queued_events) {
    events_.erase(events_.begin());
    ++s_.dropped_events;
  }
  events_.push_back({k, time_us(), name, s_.pos_ned_m, speed_m_s, direction});
}

std::vector<SimEvent> Multicopter::take_events() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

// ---- commands ----------------------------------------------------------------------------------

Result Multicopter::arm() {
  if (s_.armed) return Result::accepted;
  if (s_.phase != Phase::on_ground) return count(Result::denied_in_air);
  if (battery_.remaining_pct() < p_.battery_critical_pct) return count(Result::denied_battery_low);
  s_.armed = true;
  s_.setpoint = {};
  s_.armed_on_ground_s = 0.0;
  s_.landed_after_flight = false;
  return Result::accepted;
}

Result Multicopter::disarm(bool force) {
  if (!s_.armed) return Result::accepted;
  if (s_.phase != Phase::on_ground && !force) return count(Result::denied_in_air);
  s_.armed = false;
  return Result::accepted;
}

Result Multicopter::takeoff(double alt_m) {
  if (!std::isfinite(alt_m) || alt_m < p_.min_takeoff_alt_m || alt_m > p_.max_takeoff_alt_m ||
      alt_m > -world_.bounds_min_ned_m.z - p_.radius_m) {
    return count(Result::denied_bad_value);
  }
  if (!s_.armed) return count(Result::denied_not_armed);
  if (s_.phase != Phase::on_ground) return count(Result::denied_in_air);
  s_.phase = Phase::taking_off;
  s_.takeoff_alt_m = alt_m;
  s_.hold_pos_ned_m = {s_.pos_ned_m.x, s_.pos_ned_m.y, -alt_m};
  s_.setpoint = {};
  emit(EventKind::liftoff, "", 0.0);
  return Result::accepted;
}

Result Multicopter::land() {
  if (!s_.armed) return count(Result::denied_not_armed);
  if (s_.phase == Phase::on_ground) return count(Result::denied_on_ground);
  if (s_.phase != Phase::landing) {
    s_.phase = Phase::landing;
    s_.hold_pos_ned_m = s_.pos_ned_m;
  }
  return Result::accepted;
}

Result Multicopter::hold() {
  if (!s_.armed) return count(Result::denied_not_armed);
  if (s_.phase == Phase::on_ground) return count(Result::denied_on_ground);
  s_.phase = Phase::in_air;
  s_.guidance = Guidance::hold;
  s_.hold_pos_ned_m = s_.pos_ned_m;
  s_.setpoint = {};
  return Result::accepted;
}

Result Multicopter::set_velocity(const VelocitySetpoint& sp) {
  if (!finite_sp(sp)) return count(Result::denied_bad_value);
  if (!s_.armed) return count(Result::denied_not_armed);
  if (s_.phase == Phase::taking_off || s_.phase == Phase::landing) return count(Result::denied_busy);
  VelocitySetpoint c = sp;
  const Vec3 h = limit_horizontal({c.forward_m_s, c.right_m_s, 0.0}, p_.max_horizontal_speed_m_s);
  c.forward_m_s = h.x;
  c.right_m_s = h.y;
  c.down_m_s = clamp(c.down_m_s, -p_.max_climb_rate_m_s, p_.max_descent_rate_m_s);
  c.yaw_rate_deg_s = clamp(c.yaw_rate_deg_s, -p_.max_yaw_rate_deg_s, p_.max_yaw_rate_deg_s);
  s_.setpoint = c;
  if (s_.phase == Phase::in_air) s_.guidance = Guidance::velocity;
  return Result::accepted;
}

Result Multicopter::gripper(GripperAction a) {
  if (a == GripperAction::none) return count(Result::denied_bad_value);
  if (a == GripperAction::open) {
    if (s_.held_object >= 0) let_go(EventKind::object_released);
    s_.gripper_closed = false;
    return Result::accepted;
  }
  if (s_.gripper_closed) return Result::accepted;
  s_.gripper_closed = true;
  const Vec3 grip = s_.pos_ned_m + Vec3{0.0, 0.0, p_.gripper_offset_m};
  int best = -1, heavy = -1;
  double best_d = 0.0;
  for (std::size_t i = 0; i < s_.objects.size(); ++i) {
    const double d = norm(s_.objects[i].pos_ned_m - grip);
    if (d > world_.objects[i].grasp_radius_m) continue;
    if (world_.objects[i].mass_kg > p_.gripper_max_payload_kg) {
      heavy = static_cast<int>(i);
      continue;
    }
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  if (best >= 0) {
    s_.held_object = best;
    s_.objects[best].held = true;
    emit(EventKind::object_grasped, world_.objects[best].name, 0.0);
  } else {
    emit(EventKind::grasp_missed, heavy >= 0 ? world_.objects[heavy].name : "", 0.0);
  }
  return Result::accepted;
}

void Multicopter::let_go(EventKind why) {
  ObjectState& o = s_.objects[s_.held_object];
  const GraspableObject& def = world_.objects[s_.held_object];
  const double bottom_alt = -o.pos_ned_m.z - def.height_m;
  const double support = support_altitude(world_, o.pos_ned_m.x, o.pos_ned_m.y, bottom_alt);
  o.pos_ned_m.z = -(support + def.height_m);
  o.held = false;
  emit(why, def.name, 0.0);
  s_.held_object = -1;
}

// ---- telemetry ---------------------------------------------------------------------------------

Multicopter::Attitude Multicopter::attitude() const {
  // The body z axis points against the specific thrust; no thrust (on the ground, falling): level.
  const Vec3 t = s_.thrust_ned_m_s2;
  if (t.z >= 0.0) return {};
  const double c = std::cos(s_.yaw_rad), s = std::sin(s_.yaw_rad);
  const double t_fwd = c * t.x + s * t.y, t_right = -s * t.x + c * t.y, up = -t.z;
  Attitude a;
  a.pitch_rad = std::atan2(-t_fwd, up);                          // forward push: nose down
  a.roll_rad = std::atan2(t_right * std::cos(a.pitch_rad), up);  // right push: right side down
  return a;
}

Telemetry Multicopter::telemetry() const {
  Telemetry t;
  t.now_us = time_us();
  t.link_ok = true;
  t.armed = s_.armed;
  switch (s_.phase) {
    case Phase::on_ground:
      t.landed = LandedState::on_ground;
      break;
    case Phase::taking_off:
      t.landed = LandedState::taking_off;
      break;
    case Phase::in_air:
      t.landed = LandedState::in_air;
      break;
    case Phase::landing:
      t.landed = LandedState::landing;
      break;
  }
  t.mode = "SIM";
  t.pos_ned_m = s_.pos_ned_m;
  t.vel_ned_m_s = s_.vel_ned_m_s;
  const Attitude att = attitude();
  t.roll_rad = att.roll_rad;
  t.pitch_rad = att.pitch_rad;
  t.yaw_rad = s_.yaw_rad;
  t.battery_v = battery_.voltage_v();
  t.battery_pct = battery_.remaining_pct();
  t.gripper_closed = s_.gripper_closed;
  return t;
}

}  // namespace g2u::sim
