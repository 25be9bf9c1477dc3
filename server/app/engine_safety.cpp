// The console's fault handling (Engine members kept out of engine.cpp): the vehicle leaving the
// control mode by itself (a pilot's RC switch) and the orderly shutdown on SIGTERM/SIGINT. The
// obeyed glove's pinning to its source address is app/glove_roster.hpp.
#include <csignal>
#include <cstdio>

#include "api/ws_hub.hpp"
#include "app/engine.hpp"
#include "common/clock.hpp"

namespace g2u::app {

namespace {

constexpr auto kShutdownHold = std::chrono::milliseconds(500);  // zero setpoints before exiting

}  // namespace

bool Engine::vehicle_flying() const {
  const Telemetry& t = core_.telemetry();
  return t.armed || t.landed == LandedState::in_air || t.landed == LandedState::taking_off ||
         t.landed == LandedState::landing;
}

void Engine::safety_tick(TimeUs now_us) {
  if (gate_.on_tick(now_us)) clear_alarm("glove_auth", now_us);
  // The vehicle left OFFBOARD / GUIDED by itself while flying (a pilot's RC mode switch, an
  // autopilot failsafe): the console does not switch back on its own; the operator's Hold does.
  const Telemetry& t = core_.telemetry();
  const bool flying = uav_ && uav_->kind() == "mavlink" && t.link_ok && t.armed &&
                      uav_->vehicle_status().flight_phase == "flying";
  if (!flying) {
    control_mode_.clear();
    clear_alarm("control_mode_lost", now_us);
  } else if (t.mode == "OFFBOARD" || t.mode == "GUIDED") {
    control_mode_ = t.mode;
    clear_alarm("control_mode_lost", now_us);
  } else if (!control_mode_.empty()) {
    raise_alarm("control_mode_lost",
                "the vehicle left " + control_mode_ + " (now " + t.mode +
                    "): the pilot or the autopilot has control; press Hold to take it back",
                now_us);
  }
}

FlightCommand Engine::outgoing(const FlightCommand& c) const {
  if (!shutting_down_) return c;
  FlightCommand h = c;  // shutting down: a hold (zero velocity), no gripper action
  h.forward_m_s = h.right_m_s = h.down_m_s = h.yaw_rate_deg_s = 0.0;
  h.motion_enabled = false;
  h.gripper = GripperAction::none;
  return h;
}

void Engine::shutdown(int signal) {
  if (shutting_down_) {  // a second signal: at once
    stop();
    return;
  }
  shutting_down_ = true;
  const TimeUs now = monotonic_now_us();
  const char* name = signal == SIGINT ? "SIGINT" : "SIGTERM";
  std::printf("g2u serve: %s: shutting down: holding the vehicle (zero velocity), ending the session\n",
              name);
  std::fflush(stdout);
  const std::string message =
      "the console is shutting down: the vehicle holds (zero velocity); once the console "
      "is gone the autopilot's own failsafe takes over";
  broadcast_event("console", {{"event", "shutting_down"}, {"signal", name}, {"message", message}}, now);
  raise_alarm("console_shutting_down", message, now);
  if (uav_) uav_->set_setpoint(outgoing(last_command_), now);
  last_command_ = outgoing(last_command_);
  signals_.async_wait([this](std::error_code ec, int) {
    if (!ec) stop();
  });
  shutdown_timer_.expires_after(kShutdownHold);
  shutdown_timer_.async_wait([this](std::error_code ec) {
    if (!ec) stop();
  });
}

}  // namespace g2u::app
