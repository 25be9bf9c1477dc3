// Ground-station MAVLink state machine: heartbeat, setpoint streaming, commands, mode, link health.
#include "uav/mavlink/gcs_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav/mavlink/flight_modes.hpp"

namespace g2u::mavlink {

namespace {
constexpr TimeUs kNow = std::numeric_limits<TimeUs>::min();
constexpr TimeUs kNever = std::numeric_limits<TimeUs>::max();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

LandedState landed_of(std::uint8_t s) {
  switch (s) {
    case kLandedOnGround:
      return LandedState::on_ground;
    case kLandedInAir:
      return LandedState::in_air;
    case kLandedTakeoff:
      return LandedState::taking_off;
    case kLandedLanding:
      return LandedState::landing;
    default:
      return LandedState::unknown;
  }
}

float clamp_to(double v, double limit) { return static_cast<float>(std::clamp(v, -limit, limit)); }
/// The SET_MESSAGE_INTERVAL lane holds every start-up request at once.
CommandQueueParams interval_lane_params(const GcsParams& p) {
  CommandQueueParams q = p.commands;
  q.max_queued = std::max(q.max_queued, p.intervals.size() + 4);
  return q;
}
}  // namespace

const char* to_string(GcsEvent e) {
  switch (e) {
    case GcsEvent::link_up:
      return "link_up";
    case GcsEvent::link_lost:
      return "link_lost";
    case GcsEvent::mode_confirmed:
      return "mode_confirmed";
    case GcsEvent::mode_failed:
      return "mode_failed";
    case GcsEvent::setpoint_stale:
      return "setpoint_stale";
    case GcsEvent::setpoint_stopped:
      return "setpoint_stopped";
    case GcsEvent::clock_went_back:
      return "clock_went_back";
  }
  return "unknown";
}

GcsProtocol::GcsProtocol(GcsParams p)
    : params_(std::move(p)),
      encoder_(params_.sysid, params_.compid),
      commands_(params_.commands),
      interval_commands_(interval_lane_params(params_)) {
  setpoint_.coordinate_frame = kFrameBodyNed;
  setpoint_.type_mask = type_mask::kVelocityYawRate;
}

TimeUs GcsProtocol::accept_time(TimeUs now_us) {
  if (!started_) {
    started_ = true;
    start_us_ = now_us;
    next_heartbeat_us_ = now_us;
    last_now_us_ = now_us;
  }
  if (now_us < last_now_us_) {
    pending_events_.push_back(GcsEvent::clock_went_back);
    return last_now_us_;
  }
  last_now_us_ = now_us;
  return now_us;
}

std::uint32_t GcsProtocol::boot_ms(TimeUs now_us) const {
  return static_cast<std::uint32_t>((now_us - start_us_) / 1000);
}

// ---- Inputs ----

void GcsProtocol::on_datagram(std::span<const std::uint8_t> bytes, TimeUs now_us) {
  parser_.push(bytes);
  Frame f;
  while (parser_.next_final(f)) on_frame(f, now_us);
}

void GcsProtocol::on_frame(const Frame& f, TimeUs now_us) {
  now_us = accept_time(now_us);
  ++counters_.frames_in;
  const auto msg = decode(f);
  if (!msg) {
    ++counters_.ignored_frames;
    return;
  }
  if (const auto* hb = std::get_if<Heartbeat>(&*msg)) {
    on_heartbeat(f, *hb, now_us);
    return;
  }
  if (!vehicle_known() || f.sysid != vehicle_sysid_) {
    ++counters_.ignored_frames;
    return;
  }
  if (const auto* ack = std::get_if<CommandAck>(&*msg)) {
    const bool for_us = ack->target_system == 0 || ack->target_system == params_.sysid;
    if (!for_us || !queue_for(ack->command).on_ack(*ack, now_us)) ++counters_.ignored_frames;
    return;
  }
  if (const auto* st = std::get_if<Statustext>(&*msg)) {
    assembler_.add(*st, now_us, new_texts_);  // any component of the vehicle may speak
    return;
  }
  if (f.compid != vehicle_compid_) {
    ++counters_.ignored_frames;
    return;
  }
  telemetry_.now_us = now_us;
  on_telemetry(*msg);
}

void GcsProtocol::on_heartbeat(const Frame& f, const Heartbeat& hb, TimeUs now_us) {
  // Other ground stations and non-autopilot components (cameras, gimbals) are not the vehicle.
  if (hb.type == kMavTypeGcs || hb.autopilot == kAutopilotInvalid) {
    ++counters_.ignored_frames;
    return;
  }
  if (!vehicle_known()) {
    if (params_.target_sysid != 0 && f.sysid != params_.target_sysid) {
      ++counters_.ignored_frames;
      return;
    }
    vehicle_sysid_ = f.sysid;
    vehicle_compid_ = f.compid;
  } else if (f.sysid != vehicle_sysid_ || f.compid != vehicle_compid_) {
    ++counters_.ignored_frames;
    return;
  }
  last_heartbeat_us_ = now_us;
  if (!link_ok_) on_connected(now_us);
  autopilot_ = hb.autopilot;
  base_mode_ = hb.base_mode;
  custom_mode_ = hb.custom_mode;
  telemetry_.now_us = now_us;
  telemetry_.link_ok = true;
  telemetry_.armed = (hb.base_mode & kModeFlagSafetyArmed) != 0;
  if (telemetry_.armed) readiness_.last_arm_refusal.clear();
  telemetry_.mode = flight_mode_name(hb.autopilot, hb.base_mode, hb.custom_mode);
}

void GcsProtocol::on_connected(TimeUs now_us) {
  link_ok_ = true;
  telemetry_ = Telemetry{};
  home_known_ = false;
  readiness_ = VehicleReadiness{};
  global_height_known_ = false;
  flow_.reset();
  pending_events_.push_back(GcsEvent::link_up);
  // Greet the vehicle at once: PX4 refuses to arm until it has heard a GCS heartbeat.
  next_heartbeat_us_ = now_us;
  for (const MessageInterval& mi : params_.intervals) {
    set_message_interval(mi.msgid, mi.interval_us, now_us);
  }
}

void GcsProtocol::on_telemetry(const Message& m) {
  Telemetry& t = telemetry_;
  if (const auto* a = std::get_if<Attitude>(&m)) {
    t.roll_rad = a->roll_rad;
    t.pitch_rad = a->pitch_rad;
    t.yaw_rad = a->yaw_rad;
  } else if (const auto* lp = std::get_if<LocalPositionNed>(&m)) {
    t.pos_ned_m = {lp->x_m, lp->y_m, lp->z_m};
    t.vel_ned_m_s = {lp->vx_m_s, lp->vy_m_s, lp->vz_m_s};
  } else if (const auto* es = std::get_if<ExtendedSysState>(&m)) {
    t.landed = landed_of(es->landed_state);
  } else if (const auto* ss = std::get_if<SysStatus>(&m)) {
    if ((ss->sensors_present & kSensorPrearmCheck) != 0) {
      readiness_.prearm_ok = (ss->sensors_health & kSensorPrearmCheck) != 0;
    }
    if (ss->voltage_battery_mV != 0xFFFF) t.battery_v = ss->voltage_battery_mV / 1000.0;
    if (ss->battery_remaining_pct >= 0) t.battery_pct = ss->battery_remaining_pct;
  } else if (const auto* bs = std::get_if<BatteryStatus>(&m)) {
    if (bs->id != 0) return;  // the main battery only
    std::uint32_t mv = 0;
    for (const auto c : bs->voltages_mV) mv += (c == BatteryStatus::kCellUnused) ? 0u : c;
    if (mv > 0) t.battery_v = mv / 1000.0;
    if (bs->battery_remaining_pct >= 0) t.battery_pct = bs->battery_remaining_pct;
  } else if (const auto* gp = std::get_if<GlobalPositionInt>(&m)) {
    home_amsl_mm_ = gp->alt_mm - gp->relative_alt_mm;
    home_known_ = true;
    global_height_m_ = gp->relative_alt_mm / 1000.0;
    global_height_known_ = true;
    if (gp->lat_degE7 != 0 || gp->lon_degE7 != 0)  // 0, 0: no global position (PX4 without a fix)
      readiness_.global_deg = std::pair{gp->lat_degE7 * 1e-7, gp->lon_degE7 * 1e-7};
  } else if (const auto* hp = std::get_if<HomePosition>(&m)) {
    readiness_.home_set = true;
    readiness_.home_amsl_m = hp->altitude_mm / 1000.0;
    readiness_.home_deg = std::pair{hp->latitude_degE7 * 1e-7, hp->longitude_degE7 * 1e-7};
  } else if (const auto* gps = std::get_if<GpsRawInt>(&m)) {
    readiness_.gps_fix_type = gps->fix_type;
    readiness_.gps_satellites =
        gps->satellites_visible == GpsRawInt::kSatellitesUnknown ? -1 : gps->satellites_visible;
  } else if (const auto* ekf = std::get_if<EkfStatusReport>(&m)) {
    readiness_.ekf_flags = ekf->flags;
  }
}

void GcsProtocol::set_velocity(const FlightCommand& c, TimeUs now_us) {
  now_us = accept_time(now_us);
  double fwd = 0, right = 0, down = 0, yaw_deg_s = 0;
  if (c.motion_enabled) {
    fwd = c.forward_m_s;
    right = c.right_m_s;
    down = c.down_m_s;
    yaw_deg_s = c.yaw_rate_deg_s;
  }
  if (!std::isfinite(fwd) || !std::isfinite(right) || !std::isfinite(down) || !std::isfinite(yaw_deg_s)) {
    ++counters_.rejected_setpoints;
    fwd = right = down = yaw_deg_s = 0;
  }
  const float vx = clamp_to(fwd, params_.max_speed_m_s);
  const float vy = clamp_to(right, params_.max_speed_m_s);
  const float vz = clamp_to(down, params_.max_speed_m_s);
  const float yr = clamp_to(yaw_deg_s, params_.max_yaw_rate_deg_s) * static_cast<float>(kDegToRad);
  if (!streaming_ || stale_reported_ || vx != setpoint_.vx_m_s || vy != setpoint_.vy_m_s ||
      vz != setpoint_.vz_m_s || yr != setpoint_.yaw_rate_rad_s) {
    setpoint_changed_ = true;
  }
  if (!streaming_) {
    streaming_ = true;
    streaming_since_us_ = 0;  // set at the first transmission
  }
  setpoint_.vx_m_s = vx;
  setpoint_.vy_m_s = vy;
  setpoint_.vz_m_s = vz;
  setpoint_.yaw_rate_rad_s = yr;
  have_setpoint_input_ = true;
  stale_reported_ = false;
  last_setpoint_input_us_ = now_us;
}

void GcsProtocol::stop_setpoints() {
  streaming_ = false;
  streaming_since_us_ = 0;
}

// ---- Commands ----

CommandQueue& GcsProtocol::queue_for(std::uint16_t command) {
  return command == kCmdSetMessageInterval ? interval_commands_ : commands_;
}

std::uint32_t GcsProtocol::submit(std::uint16_t command, const std::array<float, 7>& params, TimeUs now_us) {
  now_us = accept_time(now_us);
  CommandQueue& q = queue_for(command);
  if (!link_ok_) return q.refuse(command, CommandOutcome::no_link);
  CommandLong c;
  c.command = command;
  c.param = params;
  c.target_system = vehicle_sysid_;
  c.target_component = vehicle_compid_;
  return q.submit(c, now_us);
}

std::uint32_t GcsProtocol::arm(TimeUs now_us) {
  arm_ticket_ = submit(kCmdComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0}, now_us);
  return arm_ticket_;
}

std::uint32_t GcsProtocol::disarm(TimeUs now_us, bool force) {
  return submit(kCmdComponentArmDisarm, {0, force ? kArmDisarmForce : 0.0f, 0, 0, 0, 0, 0}, now_us);
}

std::uint32_t GcsProtocol::set_gripper(bool grab, TimeUs now_us) {
  gripper_ticket_ = submit(kCmdDoGripper, {1, grab ? 1.0f : 0.0f, 0, 0, 0, 0, 0}, now_us);
  gripper_grab_requested_ = grab;
  return gripper_ticket_;
}

std::uint32_t GcsProtocol::set_message_interval(std::uint32_t msgid, TimeUs interval_us, TimeUs now_us) {
  return submit(kCmdSetMessageInterval,
                {static_cast<float>(msgid), static_cast<float>(interval_us), 0, 0, 0, 0, 0}, now_us);
}

std::uint32_t GcsProtocol::send_command(std::uint16_t command, const std::array<float, 7>& params,
                                        TimeUs now_us) {
  return submit(command, params, now_us);
}

void GcsProtocol::engage_control(TimeUs now_us) {
  accept_time(now_us);
  // No vehicle: nothing to engage (a request kept would switch the mode by itself when the link
  // comes back; after link_up the operator engages the mode again).
  if (!link_ok_) return;
  // During a takeoff the mode is engaged when it completes (step_flow); during a landing the
  // operator's Hold ends the landing.
  if (flow_.phase() == FlightPhase::taking_off) return;
  if (flow_.phase() == FlightPhase::landing) flow_.landing_aborted();
  request_control_mode();
}

void GcsProtocol::request_control_mode() {
  mode_ = ModeState{};
  mode_.state = ModeRequest::sending;
}

void GcsProtocol::cancel_control() { mode_ = ModeState{}; }

// ---- Output ----

GcsOutput GcsProtocol::poll(TimeUs now_us) {
  now_us = accept_time(now_us);
  GcsOutput out;
  step_link(now_us, out);
  step_texts(now_us, out);
  step_mode(now_us, out);
  step_commands(now_us, out);
  step_flow(now_us, out);
  step_heartbeat(now_us, out);
  step_setpoint(now_us, out);
  out.events.insert(out.events.begin(), pending_events_.begin(), pending_events_.end());
  pending_events_.clear();
  return out;
}

void GcsProtocol::step_link(TimeUs now_us, GcsOutput& out) {
  if (!link_ok_ || now_us - last_heartbeat_us_ <= params_.link_timeout_us) return;
  link_ok_ = false;
  telemetry_.link_ok = false;
  ++counters_.link_losses;
  out.events.push_back(GcsEvent::link_lost);
  commands_.fail_all(CommandOutcome::link_lost, now_us);
  interval_commands_.fail_all(CommandOutcome::link_lost, now_us);
  if (mode_.state != ModeRequest::idle) mode_ = ModeState{};
  flow_.reset();
}

void GcsProtocol::step_mode(TimeUs now_us, GcsOutput& out) {
  const ModeRequest s = mode_.state;
  if (s == ModeRequest::idle || s == ModeRequest::confirmed || s == ModeRequest::failed) return;
  if (!link_ok_) return;
  if (in_control_mode(autopilot_, custom_mode_)) {
    mode_.state = ModeRequest::confirmed;
    out.events.push_back(GcsEvent::mode_confirmed);
    return;
  }
  const std::uint32_t mode = control_mode_for(autopilot_);
  if (mode == 0 || mode_.attempts >= params_.mode_max_attempts) {
    if (mode_.ticket != 0) return;  // let the last attempt finish first
    mode_.state = ModeRequest::failed;
    out.events.push_back(GcsEvent::mode_failed);
    return;
  }
  if (mode_.ticket != 0 || now_us < mode_.next_attempt_us) return;
  if (autopilot_ == kAutopilotPx4) {
    // PX4 refuses OFFBOARD (and leaves it) unless setpoints already stream.
    const bool lead_done =
        streaming_ && streaming_since_us_ != 0 && now_us - streaming_since_us_ >= params_.offboard_lead_us;
    if (!lead_done) {
      mode_.state = ModeRequest::waiting_for_stream;
      return;
    }
  }
  mode_.state = ModeRequest::sending;
  ++mode_.attempts;
  mode_.ticket = submit(kCmdDoSetMode, {1, static_cast<float>(mode), 0, 0, 0, 0, 0}, now_us);
}

void GcsProtocol::step_commands(TimeUs now_us, GcsOutput& out) {
  std::vector<CommandLong> to_send;
  std::vector<CommandResult> fresh;
  commands_.poll(now_us, to_send, fresh);
  interval_commands_.poll(now_us, to_send, fresh);
  for (const CommandLong& c : to_send) {
    out.frames.push_back(encoder_.encode(c));
    ++counters_.commands_sent;
  }
  release_results(std::move(fresh), now_us, out);
  for (const CommandResult& r : out.results) note_result(r, now_us);
}

void GcsProtocol::note_result(const CommandResult& r, TimeUs now_us) {
  if (r.ticket == mode_.ticket && mode_.ticket != 0) {
    mode_.ticket = 0;
    mode_.next_attempt_us = now_us + params_.mode_retry_us;  // time for a HEARTBEAT to show it
  }
  if (r.ticket == arm_ticket_ && arm_ticket_ != 0 && r.outcome != CommandOutcome::accepted) {
    readiness_.last_arm_refusal = describe(r, "arm");
  }
  if (r.ticket == gripper_ticket_ && r.outcome == CommandOutcome::accepted) {
    telemetry_.gripper_closed = gripper_grab_requested_;
  }
  if (r.ticket == takeoff_ticket_ && takeoff_ticket_ != 0) {
    takeoff_ticket_ = 0;
    std::vector<FlowEvent> events;
    flow_.takeoff_answered(r.outcome == CommandOutcome::accepted, describe(r, "takeoff"), now_us, events);
    for (FlowEvent& e : events) pending_flow_.push_back(std::move(e));
  }
}

void GcsProtocol::step_heartbeat(TimeUs now_us, GcsOutput& out) {
  if (now_us < next_heartbeat_us_) return;
  Heartbeat hb;
  hb.type = kMavTypeGcs;
  hb.autopilot = kAutopilotInvalid;
  hb.system_status = kStateActive;
  out.frames.push_back(encoder_.encode(hb));
  ++counters_.heartbeats_sent;
  next_heartbeat_us_ += params_.heartbeat_period_us;
  if (next_heartbeat_us_ <= now_us) next_heartbeat_us_ = now_us + params_.heartbeat_period_us;
}

bool GcsProtocol::setpoints_reach_vehicle() const {
  if (!streaming_ || !vehicle_known()) return false;
  const FlightPhase ph = flow_.phase();
  // ArduCopter GUIDED: a velocity target replaces the takeoff target (and a landing is LAND mode,
  // where a setpoint has no use): nothing is sent until the takeoff has completed.
  return !(autopilot_ == kAutopilotArdupilot &&
           (ph == FlightPhase::taking_off || ph == FlightPhase::landing));
}

void GcsProtocol::step_setpoint(TimeUs now_us, GcsOutput& out) {
  if (!streaming_ || !vehicle_known()) return;
  const TimeUs age = now_us - last_setpoint_input_us_;
  if (age > params_.setpoint_abandon_us) {
    stop_setpoints();
    out.events.push_back(GcsEvent::setpoint_stopped);
    return;
  }
  if (age > params_.setpoint_stale_us && !stale_reported_) {
    stale_reported_ = true;
    setpoint_.vx_m_s = setpoint_.vy_m_s = setpoint_.vz_m_s = setpoint_.yaw_rate_rad_s = 0.0f;
    setpoint_changed_ = true;
    out.events.push_back(GcsEvent::setpoint_stale);
  }
  if (!setpoints_reach_vehicle()) return;
  if (!setpoint_changed_ && now_us - last_setpoint_sent_us_ < params_.setpoint_period_us) return;
  setpoint_.time_boot_ms = boot_ms(now_us);
  setpoint_.target_system = vehicle_sysid_;
  setpoint_.target_component = vehicle_compid_;
  out.frames.push_back(encoder_.encode(setpoint_));
  ++counters_.setpoints_sent;
  last_setpoint_sent_us_ = now_us;
  setpoint_changed_ = false;
  if (streaming_since_us_ == 0) streaming_since_us_ = now_us;
}

TimeUs GcsProtocol::next_deadline_us() const {
  if (!pending_events_.empty() || !started_) return kNow;
  TimeUs t =
      std::min({next_heartbeat_us_, commands_.next_deadline_us(), interval_commands_.next_deadline_us()});
  if (link_ok_) t = std::min(t, last_heartbeat_us_ + params_.link_timeout_us + 1);
  t = std::min({t, assembler_.next_deadline_us(), flow_.next_deadline_us()});
  for (const Held& h : held_) t = std::min(t, h.acked_us + params_.refusal_reason_wait_us);
  if (!new_texts_.empty() || !pending_flow_.empty()) return kNow;
  if (setpoints_reach_vehicle()) {
    t = std::min(t, setpoint_changed_ ? kNow : last_setpoint_sent_us_ + params_.setpoint_period_us);
  }
  if (streaming_ && vehicle_known()) {
    t = std::min(t, last_setpoint_input_us_ +
                        (stale_reported_ ? params_.setpoint_abandon_us : params_.setpoint_stale_us) + 1);
  }
  if (mode_.state == ModeRequest::sending && mode_.ticket == 0) t = std::min(t, mode_.next_attempt_us);
  if (mode_.state == ModeRequest::waiting_for_stream && streaming_since_us_ != 0) {
    t = std::min(t, std::max(mode_.next_attempt_us, streaming_since_us_ + params_.offboard_lead_us));
  }
  return t;
}

}  // namespace g2u::mavlink
