// The console's live state as plain data: the engine fills it on its loop, snapshot_json renders
// it for GET /api/state and the WebSocket "state" message (docs/api.md).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "g2u/haptic_policy.hpp"
#include "g2u/types.hpp"

namespace g2u::api {

struct Percentiles {
  double p50 = 0.0;
  double p99 = 0.0;
  std::uint64_t samples = 0;
};

struct Alarm {
  std::string code;  ///< glove_stale, glove_lost, uav_link_lost, recorder_overflow, ...
  std::string message;
  std::int64_t since_ms = 0;
};

/// MAVLink message signing on the UAV link (uav::LinkSigning): frames by fate.
struct UavSigningView {
  bool accept_unsigned = false;  ///< unsigned frames passed on (false: ignored)
  std::uint64_t signed_ok = 0, unsigned_accepted = 0, unsigned_rejected = 0, bad_signature = 0,
                old_timestamp = 0, signed_out = 0;
};

/// One line of the go/no-go checklist.
struct PreflightView {
  std::string id, label;
  std::string state;  ///< ok, fail, unknown, na
  std::string detail;
};

/// A text the autopilot sent (STATUSTEXT).
struct AutopilotMessage {
  std::int64_t t_ms = 0;
  std::uint8_t severity = 6;  ///< MAV_SEVERITY
  std::string text;
};

struct Snapshot {
  std::int64_t t_ms = 0;
  std::optional<std::int64_t> session_id;

  // Glove.
  std::string glove_id;
  bool glove_connected = false;
  bool glove_stale = true;
  std::int64_t last_frame_age_ms = -1;
  double glove_rate_hz = 0.0;
  double glove_loss_pct = 0.0;
  double glove_battery_v = 0.0;
  bool glove_battery_known = false;
  std::uint64_t frames = 0;
  std::vector<std::pair<std::string, std::uint64_t>> rejected;  ///< reason -> count (non-zero)
  std::vector<std::string> other_gloves;    ///< at most 16 other gloves heard in the last 5 s
  std::uint64_t other_gloves_unlisted = 0;  ///< frames from further gloves, counted only
  /// Frame authentication (docs/protocol.md): required once the operator paired a glove.
  bool glove_auth_required = false;
  std::string glove_paired_id;              ///< "" when not paired
  std::optional<std::uint32_t> glove_boot;  ///< boot counter of the newest authenticated frame
  std::uint64_t glove_auth_refused = 0;     ///< frames the authentication refused

  // Hand and gestures.
  HandPose hand;
  std::array<bool, kFingerCount> finger_in_layout{};  ///< finger reported by this glove at all
  bool gripper_closed = false;
  std::string gesture_in_progress;  ///< "" when none (see Gestures::in_progress)
  std::optional<std::pair<GestureKind, std::int64_t>> last_gesture;  ///< kind, t_ms

  FlightCommand command;

  // UAV.
  bool reacquiring = false;  ///< the wrist estimate is being re-acquired (after a gap): hovering
  std::string uav_link;
  Telemetry telemetry;
  std::string flight_phase = "ground";  ///< ground, taking_off, flying, landing
  std::string takeoff_state = "none";   ///< none, requested, climbing, complete, failed
  double takeoff_target_m = 0.0;
  std::string takeoff_detail;
  /// The vehicle's global position (GPS), where its link reports one.
  struct GlobalPosition {
    double lat_deg = 0.0, lon_deg = 0.0;
    std::optional<double> north_m, east_m;  ///< of home; unknown before home
  };
  std::optional<GlobalPosition> global;
  bool preflight_go = false;
  std::vector<PreflightView> preflight;
  std::vector<AutopilotMessage> autopilot_messages;  ///< the newest last

  // Haptics.
  HapticCue haptic;
  std::vector<double> speed_thresholds_m_s;
  BoundsCheck bounds;       ///< the UAV against the geofence (state off: none)
  GeofenceParams geofence;  ///< the geofence itself (enabled false: none)

  std::vector<Alarm> alarms;

  // Health.
  Percentiles pipeline_latency_us;
  Percentiles glove_to_setpoint_us;
  double setpoint_rate_hz = 0.0;
  std::size_t ws_clients = 0;
  std::uint64_t uav_messages_in = 0;
  std::uint64_t uav_messages_out = 0;
  std::uint64_t uav_errors_in = 0;
  std::uint64_t uav_reconnects = 0;
  std::string uav_detail;
  std::optional<UavSigningView> uav_signing;  ///< present when the link signs (--mavlink-key)
  std::uint64_t ws_messages_skipped = 0;
  std::uint64_t http_requests = 0;
};

const char* to_string(LandedState s);

}  // namespace g2u::api
