// The state snapshot from the console's parts (snapshot_builder.hpp).
#include "app/snapshot_builder.hpp"

namespace g2u::app {

namespace {

void add_glove(const SnapshotSources& in, api::Snapshot& s) {
  const GloveRoster& g = *in.glove;
  const SafetyArbiterParams& arbiter = in.core->config().pipeline.arbiter;
  const std::optional<TimeUs> last = g.last_frame_us();
  s.glove_id = g.obeyed_id();
  s.glove_connected = last && in.now_us - *last < kGloveConnectedUs;
  s.last_frame_age_ms = last ? (in.now_us - *last) / 1000 : -1;
  s.glove_stale = !g.fresh(in.now_us, arbiter);
  const SequenceStats seq = in.core->pipeline().sequence_stats();
  s.glove_rate_hz = seq.rate_hz;
  s.glove_loss_pct = seq.loss_fraction * 100.0;
  s.glove_battery_v = in.stream->battery_v;
  s.glove_battery_known = in.stream->battery_known;
  s.frames = in.stream->frames;
  // glove.rejected: the decoder's reasons, then the sequence tracker's, then the wrong source.
  for (std::size_t r = 1; r < kRejectReasonCount; ++r) {
    if (in.rejects->by_reason[r] > 0)
      s.rejected.emplace_back(to_string(static_cast<RejectReason>(r)), in.rejects->by_reason[r]);
  }
  for (const SeqClass k : {SeqClass::duplicate, SeqClass::reordered}) {
    if (seq.counters.count(k) > 0) s.rejected.emplace_back(to_string(k), seq.counters.count(k));
  }
  if (g.intruder_frames() > 0) s.rejected.emplace_back("wrong_source", g.intruder_frames());
  for (const auto& [id, t] : g.others()) s.other_gloves.push_back(id);
  s.other_gloves_unlisted = g.others_unlisted_frames();
  s.glove_auth_required = in.gate->required();
  s.glove_paired_id = in.gate->paired_id();
  if (const auto mark = in.gate->mark(); mark && in.gate->required()) s.glove_boot = mark->boot;
  s.glove_auth_refused = in.gate->refused();
}

void add_uav(const SnapshotSources& in, api::Snapshot& s) {
  s.telemetry = in.core->telemetry();
  if (!in.uav) return;
  s.uav_link = in.uav->kind();
  const uav::VehicleStatus v = in.uav->vehicle_status();
  s.flight_phase = v.flight_phase;
  s.takeoff_state = v.takeoff_state;
  s.takeoff_target_m = v.takeoff_target_m;
  s.takeoff_detail = v.takeoff_detail;
  if (v.global)
    s.global = api::Snapshot::GlobalPosition{v.global->lat_deg, v.global->lon_deg, v.global->north_m,
                                             v.global->east_m};
  const uav::LinkHealth h = in.uav->health();
  s.setpoint_rate_hz = h.setpoint_rate_hz;
  s.uav_messages_in = h.messages_in;
  s.uav_messages_out = h.messages_out;
  s.uav_errors_in = h.errors_in;
  s.uav_reconnects = h.reconnects;
  s.uav_detail = h.detail;
  if (h.signing) {
    const uav::LinkSigning& g = *h.signing;
    s.uav_signing = api::UavSigningView{g.unsigned_accepted_policy,
                                        g.signed_ok,
                                        g.unsigned_accepted,
                                        g.unsigned_rejected,
                                        g.bad_signature,
                                        g.old_timestamp,
                                        g.signed_out};
  }
}

}  // namespace

api::Snapshot build_snapshot(const SnapshotSources& in) {
  api::Snapshot s;
  s.t_ms = in.t_ms;
  s.session_id = in.session_id;
  add_glove(in, s);
  const Pipeline& p = in.core->pipeline();
  s.hand = p.pose();
  s.finger_in_layout = p.finger_layout();
  s.gripper_closed = p.gripper_closed();
  if (const char* g = p.gesture_in_progress()) s.gesture_in_progress = g;
  s.last_gesture = in.stream->last_gesture;
  s.command = *in.command;
  s.reacquiring = p.reacquiring();
  add_uav(in, s);
  s.preflight_go = in.preflight->go;
  for (const PreflightItem& i : in.preflight->items)
    s.preflight.push_back({i.id, i.label, uav::to_string(i.state), i.detail});
  s.autopilot_messages.assign(in.autopilot_messages->begin(), in.autopilot_messages->end());
  s.haptic = *in.haptic;
  s.bounds = *in.bounds;
  s.geofence = in.core->config().pipeline.haptics.geofence;
  s.speed_thresholds_m_s = in.core->config().speed_thresholds();
  s.alarms = in.alarms->list();
  s.pipeline_latency_us = in.pipeline_latency->percentiles();
  s.glove_to_setpoint_us = in.glove_to_setpoint->percentiles();
  s.ws_clients = in.ws_clients;
  s.ws_messages_skipped = in.ws_messages_skipped;
  s.http_requests = in.http_requests;
  return s;
}

}  // namespace g2u::app
