// The state snapshot (docs/api.md, "The state snapshot"; its schema in docs/openapi.json) from the
// console's parts: the one place that decides what each field says. Pure: references in, a value
// out; the engine calls it on the loop thread at 30 Hz and for GET /api/state.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "api/snapshot.hpp"
#include "app/alarm_registry.hpp"
#include "app/glove_gate.hpp"
#include "app/glove_roster.hpp"
#include "app/latency_stats.hpp"
#include "app/preflight.hpp"
#include "app/session_core.hpp"
#include "g2u/frame_decoder.hpp"
#include "uav/uav_link.hpp"

namespace g2u::app {

/// What the engine keeps of the obeyed glove's stream besides the roster.
struct GloveStreamStats {
  std::uint64_t frames = 0;  ///< frames the pipeline used
  double battery_v = 0.0;
  bool battery_known = false;
  std::optional<std::pair<GestureKind, std::int64_t>> last_gesture;  ///< kind, t_ms
};

/// Everything a snapshot is made of. Pointers are never null except `uav` (no link yet).
struct SnapshotSources {
  TimeUs now_us = 0;
  std::int64_t t_ms = 0;  ///< console time of now_us
  std::optional<std::int64_t> session_id;
  const GloveRoster* glove = nullptr;
  const GloveGate* gate = nullptr;
  const GloveStreamStats* stream = nullptr;
  const RejectCounters* rejects = nullptr;
  const SessionCore* core = nullptr;
  const FlightCommand* command = nullptr;  ///< the command as last sent
  const uav::UavLink* uav = nullptr;
  const Preflight* preflight = nullptr;
  const std::deque<api::AutopilotMessage>* autopilot_messages = nullptr;
  const HapticCue* haptic = nullptr;
  const BoundsCheck* bounds = nullptr;  ///< the UAV against the geofence
  const AlarmRegistry* alarms = nullptr;
  const LatencyStats* pipeline_latency = nullptr;
  const LatencyStats* glove_to_setpoint = nullptr;
  std::size_t ws_clients = 0;
  std::uint64_t ws_messages_skipped = 0;
  std::uint64_t http_requests = 0;  ///< HTTP requests the server has answered
};

/// A glove counts as connected while its latest frame is younger than this (the dashboard's dot).
constexpr TimeUs kGloveConnectedUs = 1'000'000;

api::Snapshot build_snapshot(const SnapshotSources& in);

}  // namespace g2u::app
