// The built-in simulator as a UAV link.
#include "uav/sim_link.hpp"

#include <algorithm>
#include <cstdio>

#include "common/clock.hpp"
#include "uav/mavlink/enums.hpp"

namespace g2u::uav {

namespace {

ActionResult result_of(sim::Result r, Action a) {
  ActionResult out;
  out.ok = r == sim::Result::accepted;
  out.code = out.ok ? "accepted" : "denied";
  out.message =
      std::string(to_string(a)) + (out.ok ? " accepted" : std::string(" refused: ") + sim::to_string(r));
  return out;
}

}  // namespace

SimLink::SimLink(asio::io_context& io, sim::MulticopterParams params, sim::World world,
                 double telemetry_rate_hz)
    : timer_(io),
      model_(params, std::move(world)),
      period_(static_cast<std::int64_t>(1e6 / std::clamp(telemetry_rate_hz, 1.0, 1000.0))) {}

void SimLink::start(TelemetryHandler on_telemetry) {
  on_telemetry_ = std::move(on_telemetry);
  running_ = true;
  last_step_ = std::chrono::steady_clock::now();
  next_ = last_step_ + period_;
  last_ = model_.telemetry();
  last_.now_us = monotonic_now_us();
  timer_.expires_at(next_);
  timer_.async_wait([this](std::error_code ec) {
    if (!ec) tick();
  });
}

void SimLink::stop() {
  running_ = false;
  timer_.cancel();
}

void SimLink::tick() {
  if (!running_) return;
  // Step by the real time that passed, so the simulated drone flies in real time.
  const auto now = std::chrono::steady_clock::now();
  const double dt_s = std::chrono::duration<double>(now - last_step_).count();
  last_step_ = now;
  model_.step(dt_s);
  last_ = model_.telemetry();
  last_.now_us = monotonic_now_us();
  ++telemetry_sent_;
  for (const sim::SimEvent& e : model_.take_events()) {
    if (on_event_) on_event_(e);
  }
  follow_phase();
  if (on_telemetry_) on_telemetry_(last_);
  // Drift-free schedule: from the previous deadline, skipping missed ones.
  next_ += period_;
  if (next_ < now) next_ = now + period_;
  timer_.expires_at(next_);
  timer_.async_wait([this](std::error_code ec) {
    if (!ec) tick();
  });
}

// The model runs its own takeoff and landing (like an autopilot); report how they end.
void SimLink::follow_phase() {
  const sim::Phase ph = model_.state().phase;
  if (ph == last_phase_) return;
  char b[96];
  if (last_phase_ == sim::Phase::taking_off && ph == sim::Phase::in_air) {
    takeoff_state_ = "complete";
    std::snprintf(b, sizeof b, "takeoff complete at %.1f m (target %.1f m)", last_.altitude_m(),
                  takeoff_target_m_);
    emit_event({LinkEvent::Kind::takeoff_complete, mavlink::kSeverityInfo, b});
  } else if (last_phase_ == sim::Phase::taking_off && ph == sim::Phase::on_ground) {
    takeoff_state_ = "failed";
    emit_event({LinkEvent::Kind::takeoff_failed, mavlink::kSeverityWarning,
                "takeoff failed: the vehicle is on the ground"});
  } else if (last_phase_ == sim::Phase::landing && ph == sim::Phase::on_ground) {
    emit_event({LinkEvent::Kind::landed, mavlink::kSeverityInfo, "landed"});
  }
  last_phase_ = ph;
}

VehicleStatus SimLink::vehicle_status() const {
  VehicleStatus v;
  switch (model_.state().phase) {
    case sim::Phase::on_ground:
      v.flight_phase = "ground";
      break;
    case sim::Phase::taking_off:
      v.flight_phase = "taking_off";
      break;
    case sim::Phase::in_air:
      v.flight_phase = "flying";
      break;
    case sim::Phase::landing:
      v.flight_phase = "landing";
      break;
  }
  v.takeoff_state = model_.state().phase == sim::Phase::taking_off ? "climbing" : takeoff_state_;
  v.takeoff_target_m = takeoff_target_m_;
  v.prearm = {Check::ok, "simulator"};
  v.estimator = {Check::na, "simulator: exact state"};
  v.home = {Check::ok, "world origin"};
  v.gps = {Check::na, "simulator: no GPS"};
  return v;
}

void SimLink::set_setpoint(const FlightCommand& cmd, TimeUs now_us) {
  ++setpoints_;
  recent_setpoints_us_.push_back(now_us);
  if (recent_setpoints_us_.size() > 4096) {
    recent_setpoints_us_.erase(recent_setpoints_us_.begin(), recent_setpoints_us_.begin() + 2048);
  }
  // Like an autopilot in offboard/guided: velocity setpoints steer only an armed vehicle in the
  // air; on the ground, during takeoff and landing the model owns the vehicle.
  if (!model_.state().armed || model_.state().phase != sim::Phase::in_air) return;
  sim::VelocitySetpoint sp;
  if (cmd.motion_enabled) {
    sp.forward_m_s = cmd.forward_m_s;
    sp.right_m_s = cmd.right_m_s;
    sp.yaw_rate_deg_s = cmd.yaw_rate_deg_s;
  }
  sp.down_m_s = cmd.down_m_s;
  if (model_.set_velocity(sp) != sim::Result::accepted) ++denied_;
}

void SimLink::request(Action action, double param, ActionDone done) {
  sim::Result r = sim::Result::accepted;
  switch (action) {
    case Action::arm:
      r = model_.arm();
      break;
    case Action::disarm:
      r = model_.disarm(false);
      break;
    case Action::takeoff:
      r = model_.takeoff(param);
      if (r == sim::Result::accepted) {
        takeoff_target_m_ = param;
        takeoff_state_ = "climbing";
      }
      break;
    case Action::land:
      r = model_.land();
      break;
    case Action::hold:
      r = model_.hold();
      break;
    case Action::gripper_close:
      r = model_.gripper(GripperAction::close);
      break;
    case Action::gripper_open:
      r = model_.gripper(GripperAction::open);
      break;
  }
  if (done) done(result_of(r, action));
}

Telemetry SimLink::telemetry() const { return last_; }

LinkHealth SimLink::health() const {
  LinkHealth h;
  h.connected = running_;
  h.messages_in = telemetry_sent_;
  h.messages_out = setpoints_;
  h.detail = "simulator, world '" + model_.world().name + "'";
  if (!recent_setpoints_us_.empty()) {
    const TimeUs newest = recent_setpoints_us_.back();
    const auto n = std::count_if(recent_setpoints_us_.begin(), recent_setpoints_us_.end(),
                                 [newest](TimeUs t) { return newest - t < 1'000'000; });
    h.setpoint_rate_hz = static_cast<double>(n);
  }
  return h;
}

}  // namespace g2u::uav
