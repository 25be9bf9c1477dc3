// The console engine: the event loop, the glove and UAV links, the pipeline and the state stream.
#include "app/engine.hpp"

#include <csignal>
#include <cstdio>

#include "api/http_server.hpp"
#include "api/snapshot_json.hpp"
#include "api/ws_hub.hpp"
#include "app/clock.hpp"
#include "app/commands.hpp"
#include "app/files.hpp"
#include "app/haptic_json.hpp"
#include "app/worlds.hpp"
#include "g2u/math.hpp"
#include "glove/glove_socket.hpp"
#include "glove/scenario.hpp"
#include "glove/virtual_glove.hpp"
#include "storage/profile_store.hpp"
#include "storage/recorder.hpp"
#include "storage/telemetry_pack.hpp"
#include "uav/mavlink_link.hpp"
#include "uav/sim_link.hpp"

namespace g2u::app {

namespace {

nlohmann::json sim_event_json(const sim::SimEvent& e) {
  return {{"event", sim::to_string(e.kind)},
          {"name", e.name},
          {"pos_ned_m", {e.pos_ned_m.x, e.pos_ned_m.y, e.pos_ned_m.z}},
          {"speed_m_s", e.speed_m_s},
          {"direction", e.direction}};
}

constexpr auto kControlPeriod = std::chrono::microseconds(20'000);  // 50 Hz arbiter tick
constexpr auto kStatePeriod = std::chrono::microseconds(33'333);    // 30 Hz state stream
constexpr TimeUs kOtherGloveForgetUs = 5'000'000;
constexpr std::size_t kMaxOtherGloves = 16;     // listed in the snapshot, the rest only counted
constexpr TimeUs kEstimatePeriodUs = 10'000;    // estimates recorded at <= 100 Hz
constexpr std::size_t kAutopilotMessages = 20;  // kept for the snapshot
}  // namespace

Engine::Engine(ServeOptions options, Config config)
    : options_(std::move(options)),
      signals_(io_, SIGINT, SIGTERM),
      control_timer_(io_),
      state_timer_(io_),
      core_(config),
      wizard_(config.pipeline) {}

Engine::~Engine() = default;

void Engine::start() {
  start_us_ = monotonic_now_us();
  if (!options_.db_path.empty()) {
    recorder_ = std::make_unique<storage::Recorder>(options_.db_path, config().recorder);
    profiles_ = std::make_unique<storage::ProfileStore>(options_.db_path);
  }
  load_profile();
  glove_socket_ = std::make_unique<glove::GloveSocket>(
      io_, [this](std::string_view d, const asio::ip::udp::endpoint& from, TimeUs now) {
        on_glove_datagram(d, from, now);
      });
  glove_socket_->open(options_.glove_host, options_.glove_port);

  uav_ = make_uav_link();
  uav_->set_event_handler([this](const uav::LinkEvent& e) { on_link_event(e); });
  uav_->start([this](const Telemetry& t) { on_telemetry(t); });

  api::WsHub::Options wo;
  wo.host = options_.http_host;
  wo.port = options_.ws_port.value_or(options_.http_port == 0 ? 0 : options_.http_port + 1);
  ws_ = std::make_unique<api::WsHub>(io_, wo, [this](const std::string& resource, const std::string& origin) {
    return authorize_ws(resource, origin);
  });
  ws_->start();

  if (!options_.sim_glove.empty()) start_sim_glove();
  signals_.async_wait([this](std::error_code ec, int signal) {
    if (!ec) shutdown(signal);
  });
  schedule(control_timer_, kControlPeriod, &Engine::control_tick);
  schedule(state_timer_, kStatePeriod, &Engine::state_tick);
}

int Engine::authorize_ws(const std::string& resource, const std::string& origin) const {
  const std::string& token = options_.token;
  if (!token.empty()) {
    // The token is one query parameter: ?token=T or &token=T, matched whole.
    const auto q = resource.find('?');
    bool ok = false;
    std::size_t start = q == std::string::npos ? std::string::npos : q + 1;
    while (start != std::string::npos && start < resource.size()) {
      const auto end = resource.find('&', start);
      if (resource.compare(start, end == std::string::npos ? std::string::npos : end - start,
                           "token=" + token) == 0)
        ok = true;
      start = end == std::string::npos ? end : end + 1;
    }
    if (!ok) return 401;
  }
  // A browser page of another site must not read the live state (cross-site WebSocket): a
  // handshake that carries an Origin must come from the dashboard's own origin, i.e. the HTTP
  // port on a loopback name (or any host when a token guards the console).
  if (origin.empty()) return 0;
  const std::string prefix = "http://";
  if (origin.rfind(prefix, 0) != 0) return 403;
  const std::string host_port = origin.substr(prefix.size());
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos || host_port.substr(colon + 1) != std::to_string(http_port_)) return 403;
  if (!token.empty()) return 0;
  return api::HttpServer::loopback_host(host_port) ? 0 : 403;
}

int Engine::run() {
  io_.run();
  return kExitOk;
}

void Engine::stop() {
  asio::post(io_, [this] {
    const TimeUs now = monotonic_now_us();
    if (recorder_) recorder_->end_session(now, "shutdown");
    if (sim_glove_) sim_glove_->stop();
    if (uav_) uav_->stop();
    if (glove_socket_) glove_socket_->close();
    if (ws_) ws_->stop();
    control_timer_.cancel();
    state_timer_.cancel();
    signals_.cancel();
    io_.stop();
  });
}

void Engine::schedule(asio::steady_timer& timer, std::chrono::microseconds period, void (Engine::*fn)()) {
  // Deadline-based: the next tick is due one period after the previous deadline, so the time a
  // tick takes (a large snapshot, a loaded machine) does not stretch the period (expires_after
  // made the 30 Hz state stream run at ~23 Hz under load). A tick late by more than a period
  // restarts the schedule from now instead of bursting to catch up.
  const auto now = asio::steady_timer::clock_type::now();
  const bool first = timer.expiry() == asio::steady_timer::time_point();
  auto next = (first ? now : timer.expiry()) + period;
  if (next < now) next = now;
  timer.expires_at(next);
  timer.async_wait([this, &timer, period, fn](std::error_code ec) {
    if (ec) return;
    (this->*fn)();
    schedule(timer, period, fn);
  });
}

std::unique_ptr<uav::UavLink> Engine::make_uav_link() {
  if (options_.uav == "sim") {
    auto link = std::make_unique<uav::SimLink>(io_, config().sim, load_world(options_.world));
    link->on_event(
        [this](const sim::SimEvent& e) { broadcast_event("sim", sim_event_json(e), monotonic_now_us()); });
    return link;
  }
  return uav::make_mavlink_link(io_, options_.uav);
}

void Engine::start_sim_glove() {
  // The same virtual glove as `g2u glove-sim`, on this loop, sending to our own glove port.
  const std::string path = glove::resolve_scenario(options_.sim_glove, glove::default_scenario_dir());
  const glove::ScenarioSpec spec = glove::load_scenario_file(path);
  glove::VirtualGloveParams vp;
  vp.host = "127.0.0.1";
  vp.port = glove_socket_->port();
  vp.out = nullptr;
  vp.model.seed = options_.sim_glove_seed;
  const auto motion = std::make_shared<glove::Scenario>(spec, options_.sim_glove_seed);
  sim_glove_ = std::make_unique<glove::VirtualGlove>(
      io_, vp, glove::imu_params_for(spec, vp.model.layout_mask), motion);
  sim_glove_->start();
}

// --- Glove input ---------------------------------------------------------------------------

void Engine::on_glove_datagram(std::string_view datagram, const asio::ip::udp::endpoint& from,
                               TimeUs now_us) {
  GloveFrame frame;
  const RejectReason reason = decoder_.decode(datagram, frame);
  rejects_.add(reason);
  if (reason != RejectReason::none) return;
  if (obeyed_glove_.empty()) {
    obeyed_glove_ = config().glove_id.empty() ? frame.glove_id : config().glove_id;
  }
  if (frame.glove_id != obeyed_glove_) {
    // Remember a bounded number of other gloves: a flood of made-up ids must not grow memory.
    if (other_gloves_.size() < kMaxOtherGloves || other_gloves_.count(frame.glove_id) != 0) {
      other_gloves_[frame.glove_id] = now_us;
    } else {
      ++other_gloves_dropped_;
    }
    return;
  }
  if (!glove_source_ok(from, now_us)) return;
  if (recorder_) {
    if (!recorder_->session_id() && !auto_session_paused_) begin_session(now_us);
    recorder_->input(storage::InputKind::glove_datagram, now_us, datagram);
  }
  on_frame(frame, now_us);
}

void Engine::on_frame(const GloveFrame& frame, TimeUs receive_us) {
  const SessionCore::FrameStep step = core_.on_frame(frame, receive_us);
  const Pipeline::FrameOutput& out = step.frame;
  if (!out.used) return;
  // Datagram arrival -> decoded and through every stage.
  pipeline_latency_.add(static_cast<double>(monotonic_now_us() - receive_us));
  // Control first, bookkeeping after: the setpoint leaves before events and records are made.
  apply_command(*step.decision, receive_us);
  glove_to_setpoint_.add(static_cast<double>(monotonic_now_us() - receive_us));

  ++frames_;
  last_frame_us_ = receive_us;
  if (std::isfinite(frame.bat_v)) {
    glove_battery_v_ = frame.bat_v;
    glove_battery_known_ = true;
  }
  wizard_.on_frame(out, receive_us);
  for (const GestureEvent& g : out.gestures) {
    last_gesture_ = std::make_pair(g.kind, t_ms(receive_us));
    broadcast_event("gesture", {{"gesture", api::to_string(g.kind)}}, receive_us);
  }
  // Estimates are for review plots: 100 Hz is plenty, and replay recomputes them at full rate.
  if (recorder_ && receive_us - last_estimate_us_ >= kEstimatePeriodUs) {
    last_estimate_us_ = receive_us;
    recorder_->estimate(receive_us, out.pose);
  }
}

// --- Control -------------------------------------------------------------------------------

void Engine::apply_command(const Pipeline::Decision& d, TimeUs now_us) {
  uav_->set_setpoint(outgoing(d.command), now_us);
  if (d.command.gripper != GripperAction::none && !shutting_down_) {
    const uav::Action a =
        d.command.gripper == GripperAction::close ? uav::Action::gripper_close : uav::Action::gripper_open;
    uav_->request(a, 0.0, [this, a](const uav::ActionResult& r) {
      broadcast_event("uav", {{"action", uav::to_string(a)}, {"result", r.code}, {"message", r.message}},
                      monotonic_now_us());
    });
  }
  if (d.alarms.glove_stale) {
    raise_alarm("glove_stale", "no fresh glove frame: hovering (zero velocity)", now_us);
  } else {
    clear_alarm("glove_stale", now_us);
  }
  if (d.alarms.stale_action_requested && !stale_action_taken_) {
    stale_action_taken_ = true;
    const bool land = config().pipeline.arbiter.stale_action == StaleAction::land;
    raise_alarm("glove_lost", land ? "glove silent too long: landing" : "glove silent too long: holding",
                now_us);
    // An autopilot's own takeoff ends in a hover and its landing goes on: neither is interrupted;
    // nor is a pilot who took over (control_mode_lost: the hold would switch the mode back).
    const std::string phase = uav_->vehicle_status().flight_phase;
    if (core_.telemetry().armed && core_.telemetry().landed != LandedState::on_ground && phase == "flying" &&
        alarms_.count("control_mode_lost") == 0) {
      uav_->request(land ? uav::Action::land : uav::Action::hold, 0.0, [](const uav::ActionResult&) {});
    }
  } else if (!d.alarms.stale_action_requested && stale_action_taken_) {
    stale_action_taken_ = false;
    clear_alarm("glove_lost", now_us);
  }
  last_command_ = outgoing(d.command);
  if (recorder_) recorder_->command(now_us, d.command);
}

void Engine::control_tick() {
  const TimeUs now = monotonic_now_us();
  if (recorder_ && recorder_->session_id()) recorder_->input(storage::InputKind::tick, now, {});
  const SessionCore::TickStep step = core_.on_tick(now);
  apply_command(step.decision, now);
  if (step.haptic.send) send_haptic(step.haptic.cue, now);
  for (auto& e : wizard_.take_events()) broadcast_event("calibration", std::move(e), now);
  wizard_.on_tick(now);
  safety_tick(now);
  for (auto it = other_gloves_.begin(); it != other_gloves_.end();) {
    it = now - it->second > kOtherGloveForgetUs ? other_gloves_.erase(it) : std::next(it);
  }
  // A long glove silence ends the session, but never while the UAV is armed or in the air: a
  // glove that comes back during the flight continues it.
  const Telemetry& tel = core_.telemetry();
  const bool flying = tel.armed || tel.landed == LandedState::in_air ||
                      tel.landed == LandedState::taking_off || tel.landed == LandedState::landing;
  if (recorder_ && last_frame_us_ != 0 && now - last_frame_us_ > config().session_end_silence_ms * 1000 &&
      !flying) {
    if (recorder_->session_id()) stop_session("glove_silence");
    auto_session_paused_ = false;
  }
  if (recorder_) {
    const auto st = recorder_->stats();
    if (st.dropped > 0 || !st.healthy) {
      raise_alarm("recorder",
                  st.healthy ? "recorder queue full: rows dropped" : "recording failed: " + st.last_error,
                  now);
    }
  }
}

// --- Telemetry and haptics -----------------------------------------------------------------

void Engine::on_telemetry(const Telemetry& t) {
  if (recorder_ && recorder_->session_id()) {
    recorder_->input(storage::InputKind::telemetry, t.now_us, storage::pack_telemetry(t));
    recorder_->telemetry(t);
  }
  if (!t.link_ok)
    raise_alarm("uav_link_lost", "no telemetry from the UAV", t.now_us);
  else
    clear_alarm("uav_link_lost", t.now_us);
  const HapticDecision h = core_.on_telemetry(t);
  if (h.send) send_haptic(h.cue, t.now_us);
}

void Engine::on_link_event(const uav::LinkEvent& e) {
  const TimeUs now = monotonic_now_us();
  using Kind = uav::LinkEvent::Kind;
  switch (e.kind) {
    case Kind::autopilot_text:
      if (autopilot_messages_.size() >= kAutopilotMessages) autopilot_messages_.pop_front();
      autopilot_messages_.push_back({t_ms(now), e.severity, e.text});
      broadcast_event(
          "autopilot",
          {{"severity", e.severity}, {"severity_name", severity_name(e.severity)}, {"text", e.text}}, now);
      return;
    case Kind::takeoff_climbing:
      broadcast_event("uav", {{"action", "takeoff"}, {"result", "climbing"}, {"message", e.text}}, now);
      return;
    case Kind::takeoff_complete:
      clear_alarm("takeoff_failed", now);
      broadcast_event("uav", {{"action", "takeoff"}, {"result", "complete"}, {"message", e.text}}, now);
      return;
    case Kind::takeoff_failed:
      raise_alarm("takeoff_failed", e.text, now);
      broadcast_event("uav", {{"action", "takeoff"}, {"result", "failed"}, {"message", e.text}}, now);
      return;
    case Kind::landed:
      broadcast_event("uav", {{"action", "land"}, {"result", "landed"}, {"message", e.text}}, now);
      return;
  }
}

void Engine::send_haptic(const HapticCue& cue, TimeUs now_us) {
  if (cue.level != haptic_.level || cue.pattern != haptic_.pattern) {
    broadcast_event("haptic",
                    {{"level", cue.level}, {"intensity", cue.intensity}, {"pattern", to_string(cue.pattern)}},
                    now_us);
  }
  haptic_ = cue;
  haptic_sent_us_ = now_us;
  if (recorder_ && recorder_->session_id()) recorder_->haptic(now_us, cue);
  if (glove_endpoint_) glove_socket_->send_to(haptic_datagram(cue, ++haptic_seq_), *glove_endpoint_);
}

// --- Alarms, events, state stream ----------------------------------------------------------

void Engine::raise_alarm(const std::string& code, const std::string& message, TimeUs now_us) {
  auto [it, inserted] = alarms_.try_emplace(code);
  if (!inserted && it->second.message == message) return;
  it->second = {code, message, inserted ? t_ms(now_us) : it->second.since_ms};
  broadcast_event("alarm", {{"code", code}, {"active", true}, {"message", message}}, now_us);
}

void Engine::clear_alarm(const std::string& code, TimeUs now_us) {
  if (alarms_.erase(code) == 0) return;
  broadcast_event("alarm", {{"code", code}, {"active", false}, {"message", ""}}, now_us);
}

void Engine::broadcast_event(const std::string& kind, nlohmann::json fields, TimeUs now_us) {
  const std::string msg = api::event_message(kind, t_ms(now_us), std::move(fields));
  if (ws_) ws_->broadcast(msg, false);
  if (recorder_ && recorder_->session_id()) recorder_->event(now_us, kind, msg);
}

void Engine::state_tick() {
  // (The haptic policy schedules its own refreshes, on telemetry and on the control tick.)
  if (ws_ && ws_->stats().clients > 0) ws_->broadcast(api::to_json(snapshot()).dump(), true);
}

api::Snapshot Engine::snapshot() const {
  const TimeUs now = monotonic_now_us();
  api::Snapshot s;
  s.t_ms = t_ms(now);
  if (recorder_) s.session_id = recorder_->session_id();
  s.glove_id = obeyed_glove_;
  s.glove_connected = last_frame_us_ != 0 && now - last_frame_us_ < 1'000'000;
  s.last_frame_age_ms = last_frame_us_ == 0 ? -1 : (now - last_frame_us_) / 1000;
  s.glove_stale = last_frame_us_ == 0 || static_cast<double>(now - last_frame_us_) >
                                             config().pipeline.arbiter.stale_after_ms * 1000.0;
  const SequenceStats seq = core_.pipeline().sequence_stats();
  s.glove_rate_hz = seq.rate_hz;
  s.glove_loss_pct = seq.loss_fraction * 100.0;
  s.glove_battery_v = glove_battery_v_;
  s.glove_battery_known = glove_battery_known_;
  s.frames = frames_;
  for (std::size_t r = 1; r < kRejectReasonCount; ++r) {
    if (rejects_.by_reason[r] > 0)
      s.rejected.emplace_back(to_string(static_cast<RejectReason>(r)), rejects_.by_reason[r]);
  }
  add_glove_counters(s);
  for (const auto& [id, t] : other_gloves_) s.other_gloves.push_back(id);
  s.other_gloves_unlisted = other_gloves_dropped_;
  s.hand = core_.pipeline().pose();
  s.finger_in_layout = core_.pipeline().finger_layout();
  s.gripper_closed = core_.pipeline().gripper_closed();
  if (const char* g = core_.pipeline().gesture_in_progress()) s.gesture_in_progress = g;
  s.last_gesture = last_gesture_;
  s.command = last_command_;
  s.reacquiring = core_.pipeline().reacquiring();
  s.uav_link = uav_ ? uav_->kind() : "";
  s.telemetry = core_.telemetry();
  if (uav_) {
    const uav::VehicleStatus v = uav_->vehicle_status();
    s.flight_phase = v.flight_phase;
    s.takeoff_state = v.takeoff_state;
    s.takeoff_target_m = v.takeoff_target_m;
    s.takeoff_detail = v.takeoff_detail;
  }
  const Preflight pf = preflight(now);
  s.preflight_go = pf.go;
  for (const PreflightItem& i : pf.items)
    s.preflight.push_back({i.id, i.label, uav::to_string(i.state), i.detail});
  s.autopilot_messages.assign(autopilot_messages_.begin(), autopilot_messages_.end());
  s.haptic = haptic_;
  s.speed_thresholds_m_s = config().speed_thresholds();
  for (const auto& [code, a] : alarms_) s.alarms.push_back(a);
  s.pipeline_latency_us = pipeline_latency_.percentiles();
  s.glove_to_setpoint_us = glove_to_setpoint_.percentiles();
  if (uav_) {
    const uav::LinkHealth h = uav_->health();
    s.setpoint_rate_hz = h.setpoint_rate_hz;
    s.uav_messages_in = h.messages_in;
    s.uav_messages_out = h.messages_out;
    s.uav_errors_in = h.errors_in;
    s.uav_reconnects = h.reconnects;
    s.uav_detail = h.detail;
  }
  if (ws_) {
    const auto ws = ws_->stats();
    s.ws_clients = ws.clients;
    s.ws_messages_skipped = ws.messages_skipped;
  }
  return s;
}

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
           {{"id", obeyed_glove_},
            {"frames", frames_},
            {"simulated", !options_.sim_glove.empty()},
            {"scenario", options_.sim_glove}}},
          {"uav",
           {{"link", uav_ ? uav_->kind() : ""},
            {"connection", options_.uav},
            {"detail", uav_ ? uav_->health().detail : ""}}},
          {"recording", {{"enabled", recorder_ != nullptr}, {"db_path", options_.db_path}}}};
}

std::uint16_t Engine::http_port() const { return http_port_; }
std::uint16_t Engine::ws_port() const { return ws_ ? ws_->port() : 0; }
std::uint16_t Engine::glove_port() const { return glove_socket_ ? glove_socket_->port() : 0; }

// --- Operator requests ---------------------------------------------------------------------

void Engine::operator_input(const nlohmann::json& request, TimeUs now_us) {
  if (recorder_ && recorder_->session_id()) {
    recorder_->input(storage::InputKind::operator_input, now_us, request.dump());
  }
  core_.on_operator(request, now_us);
}

void Engine::reset_pose() {
  const TimeUs now = monotonic_now_us();
  if (!glove_fresh(now)) repin_requested_ = true;  // a glove back from another address may be obeyed
  operator_input({{"op", "reset_pose"}}, now);
  broadcast_event("pose", {{"action", "reset"}}, now);
}

bool Engine::glove_fresh(TimeUs now_us) const {
  return last_frame_us_ != 0 &&
         now_us - last_frame_us_ <= static_cast<TimeUs>(config().pipeline.arbiter.stale_after_ms * 1000);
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
  uav_->request(action, param, [this, action, answer](const uav::ActionResult& r) {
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
  std::string where;
  if (profiles_) {
    profiles_->save_profile(config().operator_name, profile);
    where = "database " + options_.db_path + ", operator '" + config().operator_name + "'";
  } else {
    const std::string path = options_.data_dir + "/profile-" + config().operator_name + ".json";
    write_text_file(path, profile.dump(2));
    where = path;
  }
  wizard_.clear();
  broadcast_event("calibration", {{"step", "save"}, {"status", "done"}, {"saved_to", where}},
                  monotonic_now_us());
  return {
      {"status", "saved"}, {"operator", config().operator_name}, {"saved_to", where}, {"profile", profile}};
}

void Engine::load_profile() {
  // The profile lives in the database; a profile file of an older console is imported once.
  std::optional<nlohmann::json> profile;
  const std::string file = options_.data_dir + "/profile-" + config().operator_name + ".json";
  if (profiles_) {
    profiles_->import_profile_file(config().operator_name, file);
    profile = profiles_->load_profile(config().operator_name);
  } else if (const auto text = read_text_file(file)) {
    profile = nlohmann::json::parse(*text, nullptr, false);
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

std::optional<std::int64_t> Engine::session_id() const {
  return recorder_ ? recorder_->session_id() : std::nullopt;
}

uav::ActionResult Engine::start_session() {
  if (!recorder_) return {false, "not_recording", "this console does not record sessions (--no-record)"};
  if (recorder_->session_id()) return {false, "session_running", "a session is already being recorded"};
  auto_session_paused_ = false;
  begin_session(monotonic_now_us());
  return {true, "started", ""};
}

void Engine::stop_session(const std::string& reason) {
  if (!recorder_ || !recorder_->session_id()) return;
  const TimeUs now = monotonic_now_us();
  const std::int64_t id = *recorder_->session_id();
  recorder_->end_session(now, reason);
  // After an operator's stop, the glove stream does not open a new session until it pauses.
  auto_session_paused_ = reason == "stop";
  broadcast_event("session", {{"action", "stopped"}, {"session_id", id}, {"reason", reason}}, now);
}

nlohmann::json Engine::session_config_json() const {
  return {{"config", to_json(config())},
          {"calibration", calibration_to_json(config().pipeline.calibration)},
          {"world", options_.world},
          {"operator", config().operator_name}};
}

void Engine::begin_session(TimeUs now_us) {
  storage::SessionInfo info;
  info.glove_id = obeyed_glove_;
  info.uav_link = options_.uav;
  info.config_json = session_config_json().dump();
  info.software_version = G2U_VERSION;
  info.started_unix_ms = unix_now_ms();
  info.start_us = now_us;
  // A session is bookkeeping: it records the console's state as it is (its replay starts from
  // it), it never resets the flight (reference pose, estimator, altitude target, telemetry).
  info.start_state = core_.save_state();
  const std::int64_t id = recorder_->begin_session(info);
  broadcast_event("session", {{"action", "started"}, {"session_id", id}}, now_us);
}

}  // namespace g2u::app
