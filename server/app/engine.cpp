// The console engine: the event loop, the glove and UAV links, the pipeline and the state stream.
#include "app/engine.hpp"

#include <csignal>
#include <cstdio>

#include "api/http_server.hpp"
#include "api/snapshot_json.hpp"
#include "api/ws_hub.hpp"
#include "app/commands.hpp"
#include "app/files.hpp"
#include "app/haptic_json.hpp"
#include "app/link_events.hpp"
#include "app/worlds.hpp"
#include "common/clock.hpp"
#include "g2u/math.hpp"
#include "glove/glove_socket.hpp"
#include "glove/scenario.hpp"
#include "glove/virtual_glove.hpp"
#include "ros_publish/glove_publisher.hpp"
#include "storage/recorder.hpp"
#include "storage/telemetry_pack.hpp"
#include "uav/mavlink_link.hpp"
#include "uav/ros/ros_link.hpp"
#include "uav/sim_link.hpp"

namespace g2u::app {

namespace {

constexpr auto kControlPeriod = std::chrono::microseconds(20'000);  // 50 Hz arbiter tick
constexpr TimeUs kCollisionAlarmUs = 5'000'000;  // a collision alarm stays up 5 s after the last contact
constexpr auto kStatePeriod = std::chrono::microseconds(33'333);  // 30 Hz state stream
constexpr TimeUs kEstimatePeriodUs = 10'000;                      // estimates recorded at <= 100 Hz
constexpr std::size_t kAutopilotMessages = 20;                    // kept for the snapshot

GloveAddress address(const asio::ip::udp::endpoint& e) {
  return e.address().to_string() + ":" + std::to_string(e.port());
}
}  // namespace

Engine::Engine(ServeOptions options, const Config& config)
    : options_(std::move(options)),
      signals_(io_, SIGINT, SIGTERM),
      control_timer_(io_),
      state_timer_(io_),
      core_(config),
      wizard_(config.pipeline),
      sessions_(
          [this](TimeUs now) { return session_info(now); },
          [this](nlohmann::json fields, TimeUs now) { broadcast_event("session", std::move(fields), now); }),
      access_(options_.token),
      roster_(config.glove_id) {}

Engine::~Engine() = default;

void Engine::start() {
  start_us_ = monotonic_now_us();
  if (!options_.db_path.empty()) {
    recorder_ = std::make_unique<storage::Recorder>(options_.db_path, config().recorder);
    sessions_.attach(recorder_.get());
  }
  profiles_ = std::make_unique<ProfileIo>(options_.db_path, options_.data_dir);
  load_profile();
  load_pairing();
  glove_socket_ = std::make_unique<glove::GloveSocket>(
      io_, [this](std::string_view d, const asio::ip::udp::endpoint& from, TimeUs now) {
        on_glove_datagram(d, from, now);
      });
  glove_socket_->open(options_.glove_host, options_.glove_port);

  if (options_.ros_publish) ros_publish_ = rospub::make_glove_publisher(options_.ros);
  uav_ = make_uav_link();
  uav_->set_event_handler([this](const uav::LinkEvent& e) { on_link_event(e); });
  uav_->start([this](const Telemetry& t) { on_telemetry(t); });

  api::WsHub::Options wo;
  wo.host = options_.http_host;
  wo.port = options_.ws_port.value_or(options_.http_port == 0 ? 0 : options_.http_port + 1);
  ws_ = std::make_unique<api::WsHub>(
      io_, wo, [this](const api::AccessRequest& handshake) { return access_.check(handshake).status; });
  ws_->start();

  if (!options_.sim_glove.empty()) start_sim_glove();
  signals_.async_wait([this](std::error_code ec, int signal) {
    if (!ec) shutdown(signal);
  });
  schedule(control_timer_, kControlPeriod, &Engine::control_tick);
  schedule(state_timer_, kStatePeriod, &Engine::state_tick);
}

int Engine::run() {
  io_.run();
  return kExitOk;
}

void Engine::stop() {
  asio::post(io_, [this] {
    const TimeUs now = monotonic_now_us();
    if (recorder_) recorder_->end_session(now, "shutdown");
    save_pairing_mark();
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
    const sim::World world = load_world(options_.world);
    // The world's bounds are the geofence (alarm "bounds", haptic level 5); the session's config
    // snapshot records it, so a replay warns where the flight did.
    Config c = config();
    c.pipeline.haptics.geofence.enabled = true;
    c.pipeline.haptics.geofence.min_ned_m = world.bounds_min_ned_m;
    c.pipeline.haptics.geofence.max_ned_m = world.bounds_max_ned_m;
    core_.restart(c);
    world_ = world_json(options_.world);
    auto link = std::make_unique<uav::SimLink>(io_, config().sim, world);
    link->on_event([this](const sim::SimEvent& e) { on_sim_event(e); });
    return link;
  }
  if (options_.uav.rfind("ros:", 0) == 0)
    return uav::roslink::make_ros_link(io_, options_.uav.substr(4), options_.ros);
  return uav::make_mavlink_link(io_, options_.uav, options_.mavlink_signing);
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
  if (pairing_) {  // the paired glove's id and key, a boot after the one the pairing resumes from
    vp.model.glove_id = pairing_->glove_id;
    vp.model.sign = true;
    std::copy(pairing_->key.begin(), pairing_->key.end(), vp.model.key.bytes);
    vp.model.boot = sim_glove_boot(pairing_->resume);
  }
  const auto motion = std::make_shared<glove::Scenario>(spec, options_.sim_glove_seed);
  sim_glove_ = std::make_unique<glove::VirtualGlove>(
      io_, vp, glove::imu_params_for(spec, vp.model.layout_mask), motion);
  sim_glove_->start();
}

// --- Glove input ---------------------------------------------------------------------------

void Engine::on_glove_datagram(std::string_view datagram, const asio::ip::udp::endpoint& from,
                               TimeUs now_us) {
  // The sender's text is made only when the sender changes: no allocation per frame.
  if (last_from_text_.empty() || from != last_from_) {
    last_from_ = from;
    last_from_text_ = address(from);
  }
  // With a paired glove the tag is checked before the JSON is parsed (docs/protocol.md).
  if (const RejectReason r = gate_.check_tag(datagram, last_from_text_, now_us); r != RejectReason::none)
    return refuse_glove(r, now_us);
  GloveFrame frame;
  const RejectReason reason = decoder_.decode(datagram, frame);
  rejects_.add(reason);
  if (reason != RejectReason::none) return;
  if (const RejectReason r = gate_.check_order(frame, last_from_text_, now_us); r != RejectReason::none)
    return refuse_glove(r, now_us);
  if (gate_.take_new_boot()) save_pairing_mark();
  const TimeUs idle_us = config().session_end_silence_ms * 1000;
  const GloveRoster::Verdict v = roster_.on_frame(frame.glove_id, last_from_text_, now_us,
                                                  config().pipeline.arbiter, idle_us, vehicle_flying());
  if (v == GloveRoster::Verdict::intruder) raise_alarm("glove_intruder", roster_.intruder_message(), now_us);
  if (v != GloveRoster::Verdict::obey) return;
  if (const std::string note = roster_.take_repin_note(); !note.empty()) {
    std::printf("g2u serve: %s\n", note.c_str());
    std::fflush(stdout);
  }
  glove_endpoint_ = from;
  sessions_.on_glove_frame(now_us);
  if (sessions_.open()) recorder_->input(storage::InputKind::glove_datagram, now_us, datagram);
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
  if (ros_publish_)
    ros_publish_->frame(out.pose, out.calibrated.imu[index_of(ImuId::wrist)], out.gestures, receive_us);

  ++stream_.frames;
  if (std::isfinite(frame.bat_v)) {
    stream_.battery_v = frame.bat_v;
    stream_.battery_known = true;
  }
  wizard_.on_frame(out, receive_us);
  for (const GestureEvent& g : out.gestures) {
    stream_.last_gesture = std::make_pair(g.kind, t_ms(receive_us));
    broadcast_event("gesture", {{"gesture", to_string(g.kind)}}, receive_us);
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
        !alarms_.active("control_mode_lost")) {
      uav_->request(land ? uav::Action::land : uav::Action::hold, 0.0, [](const uav::ActionResult&) {});
    }
  } else if (!d.alarms.stale_action_requested && stale_action_taken_) {
    stale_action_taken_ = false;
    clear_alarm("glove_lost", now_us);
  }
  last_command_ = outgoing(d.command);
  if (ros_publish_) ros_publish_->command(last_command_, now_us);  // after the setpoint went out
  if (recorder_) recorder_->command(now_us, d.command);
}

void Engine::control_tick() {
  const TimeUs now = monotonic_now_us();
  if (sessions_.open()) recorder_->input(storage::InputKind::tick, now, {});
  const SessionCore::TickStep step = core_.on_tick(now);
  apply_command(step.decision, now);
  follow_bounds(step.haptic.bounds, now);
  if (step.haptic.send) send_haptic(step.haptic.cue, now);
  if (collision_us_ != 0 && now - collision_us_ > kCollisionAlarmUs) {
    clear_alarm("collision", now);
    collision_us_ = 0;
  }
  for (auto& e : wizard_.take_events()) broadcast_event("calibration", std::move(e), now);
  wizard_.on_tick(now);
  safety_tick(now);
  signing_tick(now);
  if (roster_.on_tick(now)) clear_alarm("glove_intruder", now);
  sessions_.on_tick(now, roster_.last_frame_us(), config().session_end_silence_ms * 1000, vehicle_flying());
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
  if (sessions_.open()) {
    recorder_->input(storage::InputKind::telemetry, t.now_us, storage::pack_telemetry(t));
    recorder_->telemetry(t);
  }
  if (!t.link_ok)
    raise_alarm("uav_link_lost", "no telemetry from the UAV", t.now_us);
  else
    clear_alarm("uav_link_lost", t.now_us);
  const HapticDecision h = core_.on_telemetry(t);
  follow_bounds(h.bounds, t.now_us);
  if (h.send) send_haptic(h.cue, t.now_us);
}

void Engine::follow_bounds(const BoundsCheck& b, TimeUs now_us) {
  bounds_ = b;
  if (b.state == bounds_alarm_) return;
  bounds_alarm_ = b.state;
  char m[128];
  if (b.state == BoundsState::near) {
    std::snprintf(m, sizeof m, "the UAV is %.1f m from the %s bound of the world", b.distance_m, b.side);
    raise_alarm("bounds", m, now_us);
  } else if (b.state == BoundsState::outside) {
    if (b.distance_m > -0.05)
      std::snprintf(m, sizeof m, "the UAV is at the %s bound of the world", b.side);
    else
      std::snprintf(m, sizeof m, "the UAV is outside the world: %.1f m beyond the %s bound", -b.distance_m,
                    b.side);
    raise_alarm("bounds", m, now_us);
  } else {
    clear_alarm("bounds", now_us);
  }
}

void Engine::on_sim_event(const sim::SimEvent& e) {
  const TimeUs now = monotonic_now_us();
  broadcast_event("sim", sim_event_fields(e), now);
  if (e.kind != sim::EventKind::collision) return;
  char m[128];
  std::snprintf(m, sizeof m, "collision with %s at %.1f m/s", e.name.c_str(), e.speed_m_s);
  raise_alarm("collision", m, now);
  collision_us_ = now;
}

void Engine::on_link_event(const uav::LinkEvent& e) {
  const TimeUs now = monotonic_now_us();
  if (e.kind == uav::LinkEvent::Kind::autopilot_text) {
    if (autopilot_messages_.size() >= kAutopilotMessages) autopilot_messages_.pop_front();
    autopilot_messages_.push_back({t_ms(now), e.severity, e.text});
  }
  LinkEventView v = describe_link_event(e);
  if (v.takeoff_failed == LinkEventView::Alarm::raise) raise_alarm("takeoff_failed", e.text, now);
  if (v.takeoff_failed == LinkEventView::Alarm::clear) clear_alarm("takeoff_failed", now);
  broadcast_event(v.kind, std::move(v.fields), now);
}

void Engine::send_haptic(const HapticCue& cue, TimeUs now_us) {
  if (cue.level != haptic_.level || cue.pattern != haptic_.pattern) {
    broadcast_event("haptic",
                    {{"level", cue.level}, {"intensity", cue.intensity}, {"pattern", to_string(cue.pattern)}},
                    now_us);
  }
  haptic_ = cue;
  haptic_sent_us_ = now_us;
  if (ros_publish_) ros_publish_->haptic(cue, now_us);
  if (sessions_.open()) recorder_->haptic(now_us, cue);
  if (glove_endpoint_) glove_socket_->send_to(haptic_datagram(cue, ++haptic_seq_), *glove_endpoint_);
}

// --- Alarms, events, state stream ----------------------------------------------------------

void Engine::raise_alarm(const std::string& code, const std::string& message, TimeUs now_us) {
  if (auto e = alarms_.raise(code, message, t_ms(now_us))) broadcast_event("alarm", std::move(*e), now_us);
}

void Engine::clear_alarm(const std::string& code, TimeUs now_us) {
  if (auto e = alarms_.clear(code)) broadcast_event("alarm", std::move(*e), now_us);
}

void Engine::broadcast_event(const std::string& kind, nlohmann::json fields, TimeUs now_us) {
  const std::string msg = api::event_message(kind, t_ms(now_us), std::move(fields));
  if (ws_) ws_->broadcast(msg, false);
  if (sessions_.open()) recorder_->event(now_us, kind, msg);
}

void Engine::state_tick() {
  // (The haptic policy schedules its own refreshes, on telemetry and on the control tick.)
  // The snapshot quotes the autopilot's texts, which need not be UTF-8 (api::event_message).
  if (ws_ && ws_->stats().clients > 0)
    ws_->broadcast(api::to_json(snapshot()).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                   true);
}

}  // namespace g2u::app
