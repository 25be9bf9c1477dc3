// The console's fault handling (Engine members kept out of engine.cpp): the obeyed glove pinned to
// its source address, the vehicle leaving the control mode by itself (a pilot's RC switch), the
// orderly shutdown on SIGTERM/SIGINT, and the glove counters of the snapshot.
#include <csignal>
#include <cstdio>

#include "api/ws_hub.hpp"
#include "app/clock.hpp"
#include "app/engine.hpp"

namespace g2u::app {

namespace {
constexpr TimeUs kIntruderForgetUs = 5'000'000;                 // glove_intruder clears after this quiet
constexpr auto kShutdownHold = std::chrono::milliseconds(500);  // zero setpoints before exiting

std::string address(const asio::ip::udp::endpoint& e) {
  return e.address().to_string() + ":" + std::to_string(e.port());
}
}  // namespace

bool Engine::vehicle_flying() const {
  const Telemetry& t = core_.telemetry();
  return t.armed || t.landed == LandedState::in_air || t.landed == LandedState::taking_off ||
         t.landed == LandedState::landing;
}

// The obeyed glove is pinned to the address of its first accepted frame. While it streams, frames
// with its id from any other address are not obeyed (counted, glove_intruder alarm), and such an
// address is remembered as a rival. Once the pinned glove is stale (silent for the arbiter's
// stale_after_ms) a new address takes the pin (the glove rebooted: the pipeline's re-acquisition
// follows), but a rival only after the operator's Reset pose (its next frame is the new neutral
// pose) or after session.end_silence_ms of silence with the vehicle disarmed on the ground.
bool Engine::glove_source_ok(const asio::ip::udp::endpoint& from, TimeUs now_us) {
  if (glove_endpoint_ && *glove_endpoint_ != from) {
    const TimeUs silent_us = now_us - pinned_last_us_;
    const bool pinned_fresh =
        silent_us <= static_cast<TimeUs>(config().pipeline.arbiter.stale_after_ms * 1000);
    if (pinned_fresh) rival_ = from;
    const bool rival = rival_ && *rival_ == from;
    const bool idle = silent_us > config().session_end_silence_ms * 1000 && !vehicle_flying();
    if (pinned_fresh || (rival && !repin_requested_ && !idle)) {
      ++intruder_frames_;
      intruder_last_us_ = now_us;
      raise_alarm("glove_intruder",
                  "glove " + obeyed_glove_ + " also streams from " + address(from) +
                      ": ignored (the console obeys " + address(*glove_endpoint_) +
                      "; Reset pose while that one is silent moves it)",
                  now_us);
      return false;
    }
    std::printf("g2u serve: glove %s now obeyed at %s (was %s, silent %lld ms)\n", obeyed_glove_.c_str(),
                address(from).c_str(), address(*glove_endpoint_).c_str(),
                static_cast<long long>(silent_us / 1000));
    std::fflush(stdout);
    rival_.reset();
  }
  glove_endpoint_ = from;
  pinned_last_us_ = now_us;
  repin_requested_ = false;
  return true;
}

void Engine::safety_tick(TimeUs now_us) {
  if (intruder_last_us_ != 0 && now_us - intruder_last_us_ > kIntruderForgetUs) {
    intruder_last_us_ = 0;
    clear_alarm("glove_intruder", now_us);
  }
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

void Engine::add_glove_counters(api::Snapshot& s) const {
  const SequenceCounters& c = core_.pipeline().sequence_stats().counters;
  for (const SeqClass k : {SeqClass::duplicate, SeqClass::reordered}) {
    if (c.count(k) > 0) s.rejected.emplace_back(to_string(k), c.count(k));
  }
  if (intruder_frames_ > 0) s.rejected.emplace_back("wrong_source", intruder_frames_);
}

}  // namespace g2u::app
