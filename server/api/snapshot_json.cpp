// JSON rendering of the live state snapshot (docs/api.md "The state snapshot").
#include "api/snapshot_json.hpp"

#include <cmath>

namespace g2u::api {

const char* to_string(LandedState s) {
  switch (s) {
    case LandedState::unknown:
      return "unknown";
    case LandedState::on_ground:
      return "on_ground";
    case LandedState::in_air:
      return "in_air";
    case LandedState::taking_off:
      return "taking_off";
    case LandedState::landing:
      return "landing";
  }
  return "unknown";
}

namespace {

using nlohmann::json;

// JSON has no NaN: unknown values are null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json vec(Vec3 v) { return json::array({num(v.x), num(v.y), num(v.z)}); }
json quat(Quat q) { return json::array({num(q.w), num(q.x), num(q.y), num(q.z)}); }

json percentiles(const Percentiles& p) {
  return {{"p50", num(p.p50)}, {"p99", num(p.p99)}, {"samples", p.samples}};
}

json glove_json(const Snapshot& s) {
  json rejected = json::object();
  for (const auto& [reason, n] : s.rejected) rejected[reason] = n;
  return {{"id", s.glove_id},
          {"connected", s.glove_connected},
          {"stale", s.glove_stale},
          {"last_frame_age_ms", s.last_frame_age_ms < 0 ? json(nullptr) : json(s.last_frame_age_ms)},
          {"rate_hz", num(s.glove_rate_hz)},
          {"loss_pct", num(s.glove_loss_pct)},
          {"battery_v", s.glove_battery_known ? num(s.glove_battery_v) : json(nullptr)},
          {"frames", s.frames},
          {"rejected", rejected},
          {"other_gloves", s.other_gloves},
          {"other_gloves_unlisted_frames", s.other_gloves_unlisted},
          {"auth",
           {{"required", s.glove_auth_required},
            {"paired_glove", s.glove_paired_id.empty() ? json(nullptr) : json(s.glove_paired_id)},
            {"boot", s.glove_boot ? json(*s.glove_boot) : json(nullptr)},
            {"refused", s.glove_auth_refused}}}};
}

json hand_json(const Snapshot& s) {
  const HandPose& h = s.hand;
  const Euler e = to_euler(h.wrist_q);
  json fingers = json::object();
  for (int i = 0; i < kFingerCount; ++i) {
    if (!s.finger_in_layout[static_cast<std::size_t>(i)]) continue;
    const FingerState& f = h.fingers[static_cast<std::size_t>(i)];
    fingers[kImuNames[static_cast<std::size_t>(i + 1)]] = {
        {"present", f.present}, {"flex_deg", num(f.flex_deg)}, {"closure", num(f.closure)}};
  }
  return {{"reference_set", h.reference_set},
          {"q", quat(h.wrist_q)},
          {"q_rel", quat(h.wrist_rel_q)},
          {"roll_deg", num(e.roll_rad * kRadToDeg)},
          {"pitch_deg", num(e.pitch_rad * kRadToDeg)},
          {"yaw_deg", num(e.yaw_rad * kRadToDeg)},
          {"tilt_forward_deg", num(h.tilt_forward_deg)},
          {"tilt_right_deg", num(h.tilt_right_deg)},
          {"yaw_left_deg", num(h.yaw_left_deg)},
          {"rate_deg_s", vec(h.wrist_rate_deg_s)},
          {"quasi_static", h.quasi_static},
          {"finger_lock", h.finger_lock},
          {"reacquiring", s.reacquiring},
          {"fingers", fingers}};
}

// The GPS position and its place from home; null when the link reports none.
json global_json(const Snapshot& s) {
  if (!s.global) return nullptr;
  const auto opt = [](const std::optional<double>& v) { return v ? num(*v) : json(nullptr); };
  return {{"lat_deg", num(s.global->lat_deg)},
          {"lon_deg", num(s.global->lon_deg)},
          {"north_m", opt(s.global->north_m)},
          {"east_m", opt(s.global->east_m)}};
}

json uav_json(const Snapshot& s) {
  const Telemetry& t = s.telemetry;
  return {
      {"link", s.uav_link},
      {"link_ok", t.link_ok},
      {"armed", t.armed},
      {"mode", t.mode},
      {"landed", to_string(t.landed)},
      {"altitude_m", num(t.altitude_m())},
      {"ground_speed_m_s", num(t.ground_speed_m_s())},
      {"pos_ned_m", vec(t.pos_ned_m)},
      {"vel_ned_m_s", vec(t.vel_ned_m_s)},
      {"roll_deg", num(t.roll_rad * kRadToDeg)},
      {"pitch_deg", num(t.pitch_rad * kRadToDeg)},
      {"yaw_deg", num(t.yaw_rad * kRadToDeg)},
      {"battery_v", num(t.battery_v)},
      {"battery_pct", num(t.battery_pct)},
      {"gripper_closed", t.gripper_closed},
      {"global_position", global_json(s)},
      {"flight_phase", s.flight_phase},
      {"takeoff",
       {{"state", s.takeoff_state}, {"target_m", num(s.takeoff_target_m)}, {"detail", s.takeoff_detail}}}};
}

// The geofence and where the UAV is against it; null without a geofence.
json bounds_json(const Snapshot& s) {
  if (!s.geofence.enabled) return nullptr;
  const bool known = s.bounds.state != BoundsState::off;
  return {{"state", to_string(s.bounds.state)},
          {"distance_m", known ? num(s.bounds.distance_m) : json(nullptr)},
          {"side", known ? json(s.bounds.side) : json(nullptr)},
          {"margin_m", num(s.geofence.margin_m)},
          {"min_ned_m", vec(s.geofence.min_ned_m)},
          {"max_ned_m", vec(s.geofence.max_ned_m)}};
}

json preflight_json(const Snapshot& s) {
  json items = json::array();
  for (const PreflightView& i : s.preflight) {
    items.push_back({{"id", i.id}, {"label", i.label}, {"state", i.state}, {"detail", i.detail}});
  }
  return {{"go", s.preflight_go}, {"items", items}};
}

json autopilot_messages_json(const Snapshot& s) {
  json out = json::array();
  for (const AutopilotMessage& m : s.autopilot_messages) {
    out.push_back({{"t_ms", m.t_ms},
                   {"severity", m.severity},
                   {"severity_name", severity_name(m.severity)},
                   {"text", m.text}});
  }
  return out;
}

json uav_link_json(const Snapshot& s) {
  json j = {{"messages_in", s.uav_messages_in},
            {"messages_out", s.uav_messages_out},
            {"errors_in", s.uav_errors_in},
            {"reconnects", s.uav_reconnects},
            {"detail", s.uav_detail}};
  if (s.uav_signing) {
    const UavSigningView& g = *s.uav_signing;
    j["signing"] = {{"unsigned_policy", g.accept_unsigned ? "accept" : "reject"},
                    {"signed_ok", g.signed_ok},
                    {"unsigned_accepted", g.unsigned_accepted},
                    {"unsigned_rejected", g.unsigned_rejected},
                    {"bad_signature", g.bad_signature},
                    {"old_timestamp", g.old_timestamp},
                    {"signed_out", g.signed_out}};
  }
  return j;
}

}  // namespace

json to_json(const Snapshot& s) {
  const FlightCommand& c = s.command;
  json alarms = json::array();
  for (const Alarm& a : s.alarms) {
    alarms.push_back({{"code", a.code}, {"message", a.message}, {"since_ms", a.since_ms}});
  }
  json last = nullptr;
  if (s.last_gesture) last = {{"kind", to_string(s.last_gesture->first)}, {"t_ms", s.last_gesture->second}};
  return {
      {"type", "state"},
      {"t_ms", s.t_ms},
      {"session_id", s.session_id ? json(*s.session_id) : json(nullptr)},
      {"glove", glove_json(s)},
      {"hand", hand_json(s)},
      {"gesture",
       {{"gripper", s.gripper_closed ? "closed" : "open"},
        {"last", last},
        {"recognising", s.gesture_in_progress.empty() ? json(nullptr) : json(s.gesture_in_progress)}}},
      {"command",
       {{"forward_m_s", num(c.forward_m_s)},
        {"right_m_s", num(c.right_m_s)},
        {"down_m_s", num(c.down_m_s)},
        {"yaw_rate_deg_s", num(c.yaw_rate_deg_s)},
        {"altitude_target_m", num(c.altitude_target_m)},
        {"motion_enabled", c.motion_enabled}}},
      {"uav", uav_json(s)},
      {"haptic",
       {{"level", s.haptic.level},
        {"intensity", num(s.haptic.intensity)},
        {"pattern", to_string(s.haptic.pattern)},
        {"speed_thresholds_m_s", s.speed_thresholds_m_s}}},
      {"bounds", bounds_json(s)},
      {"alarms", alarms},
      {"preflight", preflight_json(s)},
      {"autopilot_messages", autopilot_messages_json(s)},
      {"health",
       {{"pipeline_latency_us", percentiles(s.pipeline_latency_us)},
        {"glove_to_setpoint_us", percentiles(s.glove_to_setpoint_us)},
        {"setpoint_rate_hz", num(s.setpoint_rate_hz)},
        {"ws_clients", s.ws_clients},
        {"ws_messages_skipped", s.ws_messages_skipped},
        {"http_requests", s.http_requests},
        {"uav_link", uav_link_json(s)}}},
  };
}

std::string event_message(const std::string& kind, std::int64_t t_ms, nlohmann::json fields) {
  fields["type"] = "event";
  fields["kind"] = kind;
  fields["t_ms"] = t_ms;
  // Texts from outside (an autopilot's STATUSTEXT is any 50 bytes) need not be UTF-8: replaced,
  // since dump() would throw on the loop and stop the console.
  return fields.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace g2u::api
