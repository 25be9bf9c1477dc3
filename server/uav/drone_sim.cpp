// drone-sim's MAVLink autopilot endpoint: GCS frames into the autopilot facade, telemetry streams out.
#include "uav/drone_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <tuple>
#include <utility>

namespace g2u::uav {
namespace {

using namespace g2u::mavlink;

constexpr double kEarthRadiusM = 6'371'000.0;
constexpr double kPi = 3.14159265358979323846;

TimeUs period_us(double rate_hz) {
  return rate_hz > 0.0 && std::isfinite(rate_hz) ? static_cast<TimeUs>(std::llround(1e6 / rate_hz)) : -1;
}

const char* landed_name(std::uint8_t s) {
  switch (s) {
    case kLandedOnGround:
      return "on_ground";
    case kLandedInAir:
      return "in_air";
    case kLandedTakeoff:
      return "taking_off";
    case kLandedLanding:
      return "landing";
    default:
      return "undefined";
  }
}

std::int16_t cm_s(double v_m_s) {
  return static_cast<std::int16_t>(std::clamp(std::lround(v_m_s * 100.0), -32767L, 32767L));
}

/// A local NED position (origin at home_lat/lon) as latitude/longitude degE7.
std::pair<std::int32_t, std::int32_t> to_degE7(const DroneSimParams& p, Vec3 ned_m) {
  const double lat = p.home_lat_deg + ned_m.x / kEarthRadiusM * 180.0 / kPi;
  const double lon =
      p.home_lon_deg + ned_m.y / (kEarthRadiusM * std::cos(p.home_lat_deg * kPi / 180.0)) * 180.0 / kPi;
  return {static_cast<std::int32_t>(std::llround(lat * 1e7)),
          static_cast<std::int32_t>(std::llround(lon * 1e7))};
}

std::int32_t amsl_mm(const DroneSimParams& p, double altitude_m) {
  return static_cast<std::int32_t>(std::llround((p.home_amsl_m + altitude_m) * 1000.0));
}

}  // namespace

DroneSim::DroneSim(const DroneSimParams& p, sim::Px4Facade facade)
    : DroneSim(p, std::make_unique<sim::Px4Facade>(std::move(facade))) {}

DroneSim::DroneSim(const DroneSimParams& p, sim::ArduCopterFacade facade)
    : DroneSim(p, std::make_unique<sim::ArduCopterFacade>(std::move(facade))) {}

DroneSim::DroneSim(const DroneSimParams& p, std::unique_ptr<sim::AutopilotFacade> facade)
    : p_(p), facade_(std::move(facade)), encoder_(p.sysid, p.compid) {
  px4_ = facade_->status().autopilot == kAutopilotPx4;
  const TimeUs ready_period = period_us(p_.readiness_rate_hz);
  streams_ = {{Heartbeat::kId, p_.heartbeat_period_us},
              {Attitude::kId, period_us(p_.telemetry_rate_hz)},
              {LocalPositionNed::kId, period_us(p_.telemetry_rate_hz)},
              {GlobalPositionInt::kId, period_us(p_.global_rate_hz)},
              {SysStatus::kId, period_us(p_.status_rate_hz)},
              {BatteryStatus::kId, period_us(p_.status_rate_hz)},
              {ExtendedSysState::kId, period_us(p_.status_rate_hz)},
              {GpsRawInt::kId, ready_period},
              {HomePosition::kId, ready_period}};
  if (!px4_) streams_.push_back({EkfStatusReport::kId, ready_period});  // ArduPilot dialect only
}

float DroneSim::takeoff_p7_to_relative(float p7_amsl_m, double home_amsl_m) {
  if (std::isnan(p7_amsl_m)) return p7_amsl_m;  // PX4: NaN = MIS_TAKEOFF_ALT (the facade's default)
  return static_cast<float>(static_cast<double>(p7_amsl_m) - home_amsl_m);
}

std::uint32_t DroneSim::boot_ms(TimeUs now_us) const {
  return static_cast<std::uint32_t>((now_us - start_us_) / 1000);
}

// ---- input -------------------------------------------------------------------------------------

void DroneSim::on_datagram(std::span<const std::uint8_t> bytes, TimeUs now_us, DroneSimOutput& out) {
  if (!started_) poll(now_us, out);
  ++counters_.datagrams_in;
  for (const Frame& f : parser_.feed_datagram(bytes)) on_frame(f, now_us, out);
  send_notices(now_us, out);  // a refusal's STATUSTEXT follows its COMMAND_ACK at once
  report_changes(now_us, out);
}

void DroneSim::on_frame(const Frame& f, TimeUs now_us, DroneSimOutput& out) {
  ++counters_.frames_in;
  if (f.sysid == p_.sysid && f.compid == p_.compid) {  // our own echo, or a clash of ids
    ++counters_.ignored;
    return;
  }
  if (const auto hb = decode_as<Heartbeat>(f)) {
    if (hb->type != kMavTypeGcs) {
      ++counters_.ignored;
      return;
    }
    ++counters_.gcs_heartbeats;
    gcs_sysid_ = f.sysid;
    gcs_compid_ = f.compid;
    facade_->on_heartbeat(now_us);
    return;
  }
  if (const auto c = decode_as<CommandLong>(f)) {
    if (c->target_system != 0 && c->target_system != p_.sysid) {
      ++counters_.ignored;
      return;
    }
    on_command(f, *c, now_us, out);
    return;
  }
  if (const auto sp = decode_as<SetPositionTargetLocalNed>(f)) {
    if (sp->target_system != 0 && sp->target_system != p_.sysid) {
      ++counters_.ignored;
      return;
    }
    ++counters_.setpoints;
    if (facade_->on_setpoint(*sp, now_us) != sim::SetpointResult::accepted) ++counters_.setpoints_rejected;
    return;
  }
  ++counters_.ignored;
}

void DroneSim::on_command(const Frame& f, const CommandLong& c, TimeUs now_us, DroneSimOutput& out) {
  ++counters_.commands;
  CommandLong in = c;
  if (c.command == kCmdNavTakeoff && px4_) in.param[6] = takeoff_p7_to_relative(c.param[6], p_.home_amsl_m);
  const bool requested = c.command == kCmdRequestMessage;
  const auto requested_id =
      static_cast<std::uint32_t>(std::isfinite(c.param[0]) && c.param[0] >= 0 ? c.param[0] : 0);
  // A message we never send cannot be requested (ArduPilot: FAILED); the facade decides the rest.
  const MavResult result =
      requested && !can_emit(requested_id) ? MavResult::failed : facade_->on_command(in, now_us);
  // The one place a typed result becomes the wire byte.
  CommandAck ack;
  ack.command = c.command;
  ack.result = static_cast<std::uint8_t>(result);
  ack.target_system = f.sysid;
  ack.target_component = f.compid;
  send(ack, out);
  out.notes.push_back({now_us, "ack " + std::to_string(c.command) + " " + to_string(result)});
  if (c.command == kCmdSetMessageInterval && result == MavResult::accepted) {
    // A new interval applies from now: the stream's next message is due one new period later.
    for (Stream& s : streams_) {
      if (s.msgid == static_cast<std::uint32_t>(c.param[0])) {
        const TimeUs per = period_of(s);
        s.next_us = per > 0 ? now_us + per : now_us;
      }
    }
  }
  if (requested && result == MavResult::accepted) emit(requested_id, now_us, out);  // once, now
}

// ---- output ------------------------------------------------------------------------------------

TimeUs DroneSim::period_of(const Stream& s) const {
  const std::int32_t requested = facade_->message_interval_us(s.msgid);
  if (requested < 0) return -1;
  if (requested == 0) return s.default_period_us;
  return std::max<TimeUs>(requested, 1000);  // at most 1 kHz
}

void DroneSim::pilot_takeover(TimeUs now_us, DroneSimOutput& out) {
  facade_->pilot_takeover(now_us);
  emit(Heartbeat::kId, now_us, out);  // the new mode at once, as after a mode change
  send_notices(now_us, out);
  report_changes(now_us, out);
}

void DroneSim::poll(TimeUs now_us, DroneSimOutput& out) {
  if (!started_) {
    started_ = true;
    start_us_ = now_us;
    for (Stream& s : streams_) s.next_us = now_us;
  }
  facade_->update(now_us);
  last_update_us_ = now_us;
  for (Stream& s : streams_) {
    const TimeUs per = period_of(s);
    if (per < 0 || now_us < s.next_us) continue;
    emit(s.msgid, now_us, out);
    // Keep the cadence; after a long pause start again from now rather than bursting.
    s.next_us = now_us - s.next_us > per ? now_us + per : s.next_us + per;
  }
  send_notices(now_us, out);
  report_changes(now_us, out);
}

std::vector<Statustext> DroneSim::statustext_chunks(const sim::AutopilotNotice& n, bool chunked,
                                                    std::uint16_t id) {
  constexpr std::size_t kChunk = std::tuple_size_v<decltype(Statustext::text)>;  // 50
  std::vector<Statustext> out;
  if (!chunked || n.text.size() <= kChunk) {
    Statustext st;
    st.severity = n.severity;
    st.set_text(n.text);  // ArduPilot: cut at 50 characters
    out.push_back(st);
    return out;
  }
  for (std::size_t off = 0, seq = 0;; off += kChunk, ++seq) {
    Statustext st;
    st.severity = n.severity;
    st.id = id;
    st.chunk_seq = static_cast<std::uint8_t>(seq);
    st.set_text(std::string_view(n.text).substr(off, kChunk));
    out.push_back(st);
    if (n.text.size() - off < kChunk) break;  // shorter than a chunk: NUL-terminated, the last
  }
  return out;
}

void DroneSim::send_notices(TimeUs now_us, DroneSimOutput& out) {
  for (const sim::AutopilotNotice& n : facade_->take_notices()) {
    const auto chunks = statustext_chunks(n, px4_, next_text_id_);
    if (chunks.size() > 1 && ++next_text_id_ == 0) next_text_id_ = 1;
    for (const Statustext& st : chunks) send(st, out);
    out.notes.push_back({now_us, "statustext " + n.text});
  }
}

TimeUs DroneSim::next_deadline_us() const {
  TimeUs next = last_update_us_ + p_.physics_period_us;
  for (const Stream& s : streams_) {
    if (period_of(s) > 0) next = std::min(next, s.next_us);
  }
  return next;
}

bool DroneSim::can_emit(std::uint32_t msgid) const {
  return std::any_of(streams_.begin(), streams_.end(), [msgid](const Stream& s) { return s.msgid == msgid; });
}

void DroneSim::emit(std::uint32_t msgid, TimeUs now_us, DroneSimOutput& out) {
  if (msgid == GpsRawInt::kId || msgid == HomePosition::kId || msgid == EkfStatusReport::kId) {
    emit_readiness(msgid, now_us, out);
    return;
  }
  const sim::AutopilotStatus st = facade_->status();
  const Telemetry t = facade_->telemetry();
  const sim::MulticopterState& vs = facade_->vehicle().state();
  const std::uint32_t ms = boot_ms(now_us);
  switch (msgid) {
    case Heartbeat::kId: {
      Heartbeat hb;
      hb.type = st.type;
      hb.autopilot = st.autopilot;
      hb.base_mode = st.base_mode;
      hb.custom_mode = st.custom_mode;
      hb.system_status = st.system_status;
      send(hb, out);
      break;
    }
    case Attitude::kId: {
      Attitude a;
      a.time_boot_ms = ms;
      a.roll_rad = static_cast<float>(t.roll_rad);
      a.pitch_rad = static_cast<float>(t.pitch_rad);
      a.yaw_rad = static_cast<float>(t.yaw_rad);
      a.yawspeed_rad_s = static_cast<float>(vs.yaw_rate_deg_s * kPi / 180.0);
      send(a, out);
      break;
    }
    case LocalPositionNed::kId: {
      LocalPositionNed l;
      l.time_boot_ms = ms;
      l.x_m = static_cast<float>(t.pos_ned_m.x);
      l.y_m = static_cast<float>(t.pos_ned_m.y);
      l.z_m = static_cast<float>(t.pos_ned_m.z);
      l.vx_m_s = static_cast<float>(t.vel_ned_m_s.x);
      l.vy_m_s = static_cast<float>(t.vel_ned_m_s.y);
      l.vz_m_s = static_cast<float>(t.vel_ned_m_s.z);
      send(l, out);
      break;
    }
    case GlobalPositionInt::kId: {
      GlobalPositionInt g;
      g.time_boot_ms = ms;
      std::tie(g.lat_degE7, g.lon_degE7) = to_degE7(p_, t.pos_ned_m);
      g.relative_alt_mm = static_cast<std::int32_t>(std::llround(t.altitude_m() * 1000.0));
      g.alt_mm = amsl_mm(p_, t.altitude_m());
      g.vx_cm_s = cm_s(t.vel_ned_m_s.x);
      g.vy_cm_s = cm_s(t.vel_ned_m_s.y);
      g.vz_cm_s = cm_s(t.vel_ned_m_s.z);
      double hdg = t.yaw_rad * 180.0 / kPi;
      if (hdg < 0) hdg += 360.0;
      g.hdg_cdeg = static_cast<std::uint16_t>(std::lround(hdg * 100.0) % 36000);
      send(g, out);
      break;
    }
    case SysStatus::kId: {
      SysStatus s;
      constexpr std::uint32_t kSensors =
          kSensor3dGyro | kSensor3dAccel | kSensor3dMag | kSensorAbsolutePressure | kSensorGps;
      s.sensors_present = s.sensors_enabled = kSensors | kSensorPrearmCheck;
      s.sensors_health = (kSensors & ~kSensorGps) | (st.gps_fix_type >= kGpsFix3d ? kSensorGps : 0) |
                         (st.prearm_ok ? kSensorPrearmCheck : 0);
      s.load_permille = 250;
      s.voltage_battery_mV =
          static_cast<std::uint16_t>(std::clamp(std::lround(t.battery_v * 1000.0), 0L, 65534L));
      s.current_battery_cA =
          static_cast<std::int16_t>(std::clamp(std::lround(vs.battery.current_a * 100.0), 0L, 32767L));
      s.battery_remaining_pct = static_cast<std::int8_t>(std::clamp(std::lround(t.battery_pct), 0L, 100L));
      send(s, out);
      break;
    }
    case BatteryStatus::kId: {
      BatteryStatus b;
      const int cells = std::clamp(facade_->vehicle().params().battery.cells, 1, 10);
      b.voltages_mV.fill(BatteryStatus::kCellUnused);
      const long cell_mv = std::clamp(std::lround(t.battery_v * 1000.0 / cells), 0L, 65534L);
      for (int i = 0; i < cells; ++i)
        b.voltages_mV[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(cell_mv);
      b.current_battery_cA =
          static_cast<std::int16_t>(std::clamp(std::lround(vs.battery.current_a * 100.0), 0L, 32767L));
      b.current_consumed_mAh = static_cast<std::int32_t>(std::lround(vs.battery.consumed_mah));
      b.battery_function = kBatteryFunctionAll;
      b.type = kBatteryTypeLipo;
      b.battery_remaining_pct = static_cast<std::int8_t>(std::clamp(std::lround(t.battery_pct), 0L, 100L));
      send(b, out);
      break;
    }
    case ExtendedSysState::kId: {
      ExtendedSysState e;
      e.landed_state = st.landed_state;
      send(e, out);
      break;
    }
    default:
      break;
  }
}

void DroneSim::emit_readiness(std::uint32_t msgid, TimeUs now_us, DroneSimOutput& out) {
  const sim::AutopilotStatus st = facade_->status();
  const Telemetry t = facade_->telemetry();
  const auto boot_us = static_cast<std::uint64_t>(now_us - start_us_);
  if (msgid == GpsRawInt::kId) {
    GpsRawInt g;
    g.time_usec = boot_us;
    g.fix_type = st.gps_fix_type;
    g.satellites_visible = st.gps_satellites;
    if (st.gps_fix_type >= kGpsFix3d) {
      std::tie(g.lat_degE7, g.lon_degE7) = to_degE7(p_, t.pos_ned_m);
      g.alt_mm = amsl_mm(p_, t.altitude_m());
      g.eph = 121;  // HDOP 1.21, VDOP 2.00 (x100): a good simulated fix
      g.epv = 200;
      const double speed = std::hypot(t.vel_ned_m_s.x, t.vel_ned_m_s.y);
      g.vel_cm_s = static_cast<std::uint16_t>(std::clamp(std::lround(speed * 100.0), 0L, 65534L));
      double cog = std::atan2(t.vel_ned_m_s.y, t.vel_ned_m_s.x) * 180.0 / kPi;
      if (cog < 0) cog += 360.0;
      g.cog_cdeg = static_cast<std::uint16_t>(std::lround(cog * 100.0) % 36000);
      g.h_acc_mm = 300;
      g.v_acc_mm = 500;
    }
    send(g, out);
  } else if (msgid == HomePosition::kId) {
    if (!st.home_set) return;  // its presence means home is set
    HomePosition h;
    std::tie(h.latitude_degE7, h.longitude_degE7) = to_degE7(p_, st.home_ned_m);
    h.altitude_mm = amsl_mm(p_, -st.home_ned_m.z);
    h.x_m = static_cast<float>(st.home_ned_m.x);
    h.y_m = static_cast<float>(st.home_ned_m.y);
    h.z_m = static_cast<float>(st.home_ned_m.z);
    h.time_usec = boot_us;
    send(h, out);
  } else if (msgid == EkfStatusReport::kId) {
    EkfStatusReport e;
    e.flags = st.ekf_flags;
    // Normalised innovation test ratios (< 0.5 good, > 1 failing), as ArduPilot reports them.
    const bool pos = (st.ekf_flags & ekf_flags::kPosHorizAbs) != 0;
    e.velocity_variance = pos ? 0.02f : 0.3f;
    e.pos_horiz_variance = pos ? 0.01f : 0.0f;
    e.pos_vert_variance = 0.01f;
    e.compass_variance = 0.02f;
    send(e, out);
  }
}

void DroneSim::report_changes(TimeUs now_us, DroneSimOutput& out) {
  const sim::AutopilotStatus st = facade_->status();
  const bool gripper = facade_->vehicle().state().gripper_closed;
  if (!reported_ || st.armed != last_status_.armed)
    out.notes.push_back({now_us, st.armed ? "armed" : "disarmed"});
  if (!reported_ || st.mode_name != last_status_.mode_name)
    out.notes.push_back({now_us, "mode " + st.mode_name});
  if (!reported_ || st.landed_state != last_status_.landed_state) {
    out.notes.push_back({now_us, std::string("landed ") + landed_name(st.landed_state)});
  }
  if (reported_ ? st.gcs_link_ok != last_status_.gcs_link_ok : st.gcs_link_ok) {
    out.notes.push_back({now_us, st.gcs_link_ok ? "gcs connected" : "gcs lost"});
  }
  if (reported_ && gripper != last_gripper_closed_)
    out.notes.push_back({now_us, gripper ? "gripper closed" : "gripper open"});
  reported_ = true;
  last_status_ = st;
  last_gripper_closed_ = gripper;
}

}  // namespace g2u::uav
