// What the routes ask of the loop (Engine members kept out of engine.cpp): the snapshot, the
// console's info, and the operator's requests: Reset pose, UAV actions, calibration and its
// profile, config changes, sessions. Each request is recorded as a session input before it is
// applied, so a replay takes the same path.
#include <stdexcept>

#include "api/http_server.hpp"
#include "api/ws_hub.hpp"
#include "app/engine.hpp"
#include "app/files.hpp"
#include "common/clock.hpp"
#include "g2u/math.hpp"
#include "glove/glove_socket.hpp"
#include "storage/recorder.hpp"

namespace g2u::app {

nlohmann::json Engine::info() const {
  const std::string ws_url =
      "ws://" + (options_.http_host == "0.0.0.0" ? std::string("127.0.0.1") : options_.http_host) + ":" +
      std::to_string(ws_port()) + "/ws";
  return {{"name", "g2u"},
          {"version", G2U_VERSION},
          {"http_port", http_port()},
          {"ws_port", ws_port()},
          {"ws_url", ws_url},
          {"glove_port", glove_port()},
          {"token_required", !options_.token.empty()},
          {"glove",
           {{"id", roster_.obeyed_id()},
            {"frames", stream_.frames},
            {"simulated", !options_.sim_glove.empty()},
            {"scenario", options_.sim_glove}}},
          {"uav",
           {{"link", uav_ ? uav_->kind() : ""},
            {"connection", options_.uav},
            {"detail", uav_ ? uav_->health().detail : ""}}},
          {"recording", {{"enabled", recorder_ != nullptr}, {"db_path", options_.db_path}}}};
}

api::Snapshot Engine::snapshot() const {
  const TimeUs now = monotonic_now_us();
  const Preflight pf = preflight(now);
  SnapshotSources in;
  in.now_us = now;
  in.t_ms = t_ms(now);
  in.session_id = sessions_.id();
  in.glove = &roster_;
  in.gate = &gate_;
  in.stream = &stream_;
  in.rejects = &rejects_;
  in.core = &core_;
  in.command = &last_command_;
  in.uav = uav_.get();
  in.preflight = &pf;
  in.autopilot_messages = &autopilot_messages_;
  in.haptic = &haptic_;
  in.bounds = &bounds_;
  in.alarms = &alarms_;
  in.pipeline_latency = &pipeline_latency_;
  in.glove_to_setpoint = &glove_to_setpoint_;
  if (ws_) {
    const auto ws = ws_->stats();
    in.ws_clients = ws.clients;
    in.ws_messages_skipped = ws.messages_skipped;
  }
  if (http_) in.http_requests = http_->requests();
  return build_snapshot(in);
}

void Engine::attach_http(const api::HttpServer& http) {
  http_ = &http;
  http_port_ = http.port();
  access_.set_http_port(http_port_);
}

std::uint16_t Engine::http_port() const { return http_port_; }
std::uint16_t Engine::ws_port() const { return ws_ ? ws_->port() : 0; }
std::uint16_t Engine::glove_port() const { return glove_socket_ ? glove_socket_->port() : 0; }

void Engine::operator_input(const nlohmann::json& request, TimeUs now_us) {
  if (sessions_.open()) {
    recorder_->input(storage::InputKind::operator_input, now_us, request.dump());
  }
  core_.on_operator(request, now_us);
}

void Engine::reset_pose() {
  const TimeUs now = monotonic_now_us();
  roster_.on_reset_pose(now, config().pipeline.arbiter);
  operator_input({{"op", "reset_pose"}}, now);
  broadcast_event("pose", {{"action", "reset"}}, now);
}

Preflight Engine::preflight(TimeUs now_us) const {
  PreflightInputs in;
  in.glove_fresh = glove_fresh(now_us);
  in.glove_rate_hz = core_.pipeline().sequence_stats().rate_hz;
  const GloveCalibration& cal = config().pipeline.calibration;
  in.glove_calibrated = cal.neutral.present || cal.fingers[0].calibrated ||
                        norm(cal.imu[0].gyro_bias_deg_s) > 0.0 || norm(cal.imu[0].mag_hard_iron_uT) > 0.0;
  in.reference_set = core_.pipeline().pose().reference_set;
  const Telemetry& t = core_.telemetry();
  in.link_ok = t.link_ok && uav_ != nullptr;
  in.link_detail = uav_ ? uav_->health().detail : "";
  in.armed = t.armed;
  in.battery_pct = t.battery_pct;
  if (uav_) in.vehicle = uav_->vehicle_status();
  return assess_preflight(in);
}

std::optional<uav::ActionResult> Engine::uav_action(uav::Action action, double param,
                                                    uav::UavLink::ActionDone answer) {
  const TimeUs now = monotonic_now_us();
  if (action == uav::Action::takeoff) {
    const TakeoffCheck check = takeoff_allowed(core_.pipeline().pose().reference_set, glove_fresh(now), param,
                                               core_.telemetry(), now, config().pipeline.arbiter);
    if (!check.allowed) return uav::ActionResult{false, "takeoff_refused", check.message};
    const Preflight pf = preflight(now);
    if (const PreflightItem* f = pf.first_failure()) {
      return uav::ActionResult{false, "takeoff_refused", "not ready: " + f->label + ": " + f->detail};
    }
    if (!core_.telemetry().armed) {
      return uav::ActionResult{false, "takeoff_refused", "not ready: the vehicle is not armed (Arm first)"};
    }
    clear_alarm("takeoff_failed", now);
    operator_input({{"op", "takeoff"}, {"alt_m", param}}, now);
  }
  if (action == uav::Action::hold) {
    // Hold latches zero velocity until the hand returns to neutral: part of the replayed input.
    operator_input({{"op", "hold"}}, now);
  }
  uav_->request(action, param, [this, action, answer = std::move(answer)](const uav::ActionResult& r) {
    broadcast_event("uav", {{"action", uav::to_string(action)}, {"result", r.code}, {"message", r.message}},
                    monotonic_now_us());
    if (answer) answer(r);
  });
  return std::nullopt;
}

std::optional<CalibrationWizard::Refusal> Engine::start_calibration(const std::string& step) {
  auto refused = wizard_.start(step, monotonic_now_us());
  for (auto& e : wizard_.take_events()) broadcast_event("calibration", std::move(e), monotonic_now_us());
  return refused;
}

ConfigErrors Engine::set_config(const nlohmann::json& j) {
  Config next = core_.config();
  ConfigErrors errors = apply_json(next, j);
  if (!errors.empty()) return errors;
  const TimeUs now = monotonic_now_us();
  operator_input({{"op", "config"}, {"config", to_json(next)}}, now);
  if (!options_.config_path.empty()) write_text_file(options_.config_path, to_json(next).dump(2));
  broadcast_event("config", {{"changed", j}}, now);
  return {};
}

nlohmann::json Engine::save_calibration() {
  const GloveCalibration c = wizard_.result(config().pipeline.calibration);
  operator_input({{"op", "calibration"}, {"calibration", calibration_to_json(c)}}, monotonic_now_us());
  if (c.neutral.present) operator_input({{"op", "reset_pose"}}, monotonic_now_us());
  const nlohmann::json profile = calibration_to_json(c);
  const std::string where = profiles_->save(config().operator_name, profile);
  wizard_.clear();
  broadcast_event("calibration", {{"step", "save"}, {"status", "done"}, {"saved_to", where}},
                  monotonic_now_us());
  return {
      {"status", "saved"}, {"operator", config().operator_name}, {"saved_to", where}, {"profile", profile}};
}

void Engine::load_profile() {
  std::optional<nlohmann::json> profile;
  try {
    profile = profiles_->load(config().operator_name);
  } catch (const std::exception& e) {
    throw std::runtime_error("operator profile '" + config().operator_name + "': " + e.what() +
                             " (recalibrate, or remove the profile)");
  }
  if (!profile) return;
  try {
    Config c = core_.config();
    c.pipeline.calibration = calibration_from_json(*profile);
    core_.restart(c);
  } catch (const std::exception& e) {
    throw std::runtime_error("operator profile '" + config().operator_name + "': " + e.what() +
                             " (recalibrate, or remove the profile)");
  }
}

uav::ActionResult Engine::start_session() { return sessions_.start(monotonic_now_us()); }

void Engine::stop_session(const std::string& reason) { sessions_.stop(monotonic_now_us(), reason); }

storage::SessionInfo Engine::session_info(TimeUs now_us) const {
  storage::SessionInfo info;
  info.glove_id = roster_.obeyed_id();
  info.uav_link = options_.uav;
  info.config_json = nlohmann::json{{"config", to_json(config())},
                                    {"calibration", calibration_to_json(config().pipeline.calibration)},
                                    {"world", options_.world},
                                    {"geofence", geofence_to_json(config().pipeline.haptics.geofence)},
                                    {"operator", config().operator_name}}
                         .dump();
  info.software_version = G2U_VERSION;
  info.started_unix_ms = unix_now_ms();
  info.start_us = now_us;
  // A session is bookkeeping: it records the console's state as it is (its replay starts from
  // it), it never resets the flight (reference pose, estimator, altitude target, telemetry).
  info.start_state = core_.save_state();
  return info;
}

}  // namespace g2u::app
