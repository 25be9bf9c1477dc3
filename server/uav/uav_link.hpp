// The console's view of a UAV: a velocity-setpoint sink, an action API and a telemetry source.
//
// Implementations: uav/sim_link (the built-in simulator, default) and uav/mavlink_link (MAVLink v2
// to PX4/ArduPilot). All calls happen on the console's event loop thread; nothing blocks.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "g2u/types.hpp"
#include "uav/mavlink/enums.hpp"

namespace g2u::uav {

enum class Action : std::uint8_t { arm, disarm, takeoff, land, hold, gripper_close, gripper_open };

inline const char* to_string(Action a) {
  switch (a) {
    case Action::arm:
      return "arm";
    case Action::disarm:
      return "disarm";
    case Action::takeoff:
      return "takeoff";
    case Action::land:
      return "land";
    case Action::hold:
      return "hold";
    case Action::gripper_close:
      return "gripper_close";
    case Action::gripper_open:
      return "gripper_open";
  }
  return "unknown";
}

/// Outcome of an action, reported once (possibly later, after acks and retries).
struct ActionResult {
  bool ok = false;
  std::string code;     ///< "accepted", "denied", "timeout", "not_connected", ...
  std::string message;  ///< for the operator
};

/// Link health for /api/state.
/// MAVLink message signing on a link (docs/mavlink.md "Signing"): what happened to the frames.
struct LinkSigning {
  bool unsigned_accepted_policy = false;  ///< false: unsigned frames are ignored (the default)
  std::uint64_t signed_ok = 0;            ///< frames with a valid signature and a newer timestamp
  std::uint64_t unsigned_accepted = 0;    ///< unsigned frames passed on (accept-unsigned policy)
  std::uint64_t unsigned_rejected = 0;    ///< unsigned frames ignored
  std::uint64_t bad_signature = 0;        ///< frames signed with another key, or altered: ignored
  std::uint64_t old_timestamp = 0;        ///< valid signature, replayed or too old a timestamp: ignored
  std::uint64_t signed_out = 0;           ///< frames we signed and sent
  std::uint64_t rejected() const { return unsigned_rejected + bad_signature + old_timestamp; }
};

struct LinkHealth {
  bool connected = false;
  std::uint64_t messages_in = 0;
  std::uint64_t messages_out = 0;
  std::uint64_t errors_in = 0;  ///< bad CRC, undecodable input
  std::uint64_t reconnects = 0;
  double setpoint_rate_hz = 0.0;       ///< measured over the last second
  std::string detail;                  ///< e.g. "PX4 sys 1 comp 1", "sim"
  std::optional<LinkSigning> signing;  ///< present when the link has a signing key
};

/// A readiness fact: passes, fails, not reported (does not block), or does not apply.
enum class Check : std::uint8_t { ok, fail, unknown, na };
inline const char* to_string(Check c) {
  switch (c) {
    case Check::ok:
      return "ok";
    case Check::fail:
      return "fail";
    case Check::unknown:
      return "unknown";
    case Check::na:
      return "na";
  }
  return "unknown";
}

struct CheckItem {
  Check state = Check::unknown;
  std::string detail;  ///< for the operator: "3D fix, 10 satellites", "PreArm: Need Position Estimate"
};

/// What the vehicle says about its flight and its readiness (docs/mavlink.md, "Ready to fly?").
struct VehicleStatus {
  std::string flight_phase = "ground";  ///< ground, taking_off, flying, landing
  std::string takeoff_state = "none";   ///< none, requested, climbing, complete, failed
  double takeoff_target_m = 0.0;
  std::string takeoff_detail;
  CheckItem prearm;     ///< the autopilot's own pre-arm checks
  CheckItem estimator;  ///< a position estimate (ArduPilot EKF)
  CheckItem home;       ///< home position set
  CheckItem gps;        ///< GNSS fix
  /// The vehicle's global position where it reports one (MAVLink GLOBAL_POSITION_INT).
  struct GeoPosition {
    double lat_deg = 0.0, lon_deg = 0.0;
    /// North, east of home (HOME_POSITION), m, on a flat earth: what the live map draws. Not
    /// known before home is.
    std::optional<double> north_m, east_m;
  };
  std::optional<GeoPosition> global;
};

/// North and east metres from `from` to `to` (lat, lon in deg) on a flat earth of the WGS-84
/// equatorial radius: within a flight's few hundred metres, well under a metre of error.
inline std::pair<double, double> geo_offset_m(std::pair<double, double> from, std::pair<double, double> to) {
  constexpr double kEarthRadius_m = 6378137.0;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  return {(to.first - from.first) * kDeg * kEarthRadius_m,
          (to.second - from.second) * kDeg * kEarthRadius_m * std::cos(from.first * kDeg)};
}

/// Something the vehicle said or did, for the operator (recorded and streamed as events).
struct LinkEvent {
  enum class Kind : std::uint8_t {
    autopilot_text,
    takeoff_climbing,
    takeoff_complete,
    takeoff_failed,
    landed
  };
  Kind kind = Kind::autopilot_text;
  /// MAV_SEVERITY for autopilot_text (0 emergency .. 7 debug); default info.
  std::uint8_t severity = mavlink::kSeverityInfo;
  std::string text;
};

class UavLink {
 public:
  using TelemetryHandler = std::function<void(const Telemetry&)>;
  using ActionDone = std::function<void(const ActionResult&)>;
  using EventHandler = std::function<void(const LinkEvent&)>;

  virtual ~UavLink() = default;
  /// "sim" or "mavlink".
  virtual std::string kind() const = 0;
  /// Opens sockets and timers. Throws std::runtime_error with a clear message on failure.
  virtual void start(TelemetryHandler on_telemetry) = 0;
  virtual void stop() = 0;
  /// The current setpoint. The link streams the latest one at its own rate (>= 20 Hz) and sends
  /// at once when it changes. The engine calls this on every pipeline output and on its tick.
  virtual void set_setpoint(const FlightCommand& cmd, TimeUs now_us) = 0;
  /// Requests an action; `done` is called exactly once on the loop. param: takeoff altitude (m).
  virtual void request(Action action, double param, ActionDone done) = 0;
  virtual Telemetry telemetry() const = 0;
  virtual LinkHealth health() const = 0;
  virtual VehicleStatus vehicle_status() const = 0;
  /// Where LinkEvents go (called on the loop).
  void set_event_handler(EventHandler h) { on_link_event_ = std::move(h); }

 protected:
  void emit_event(const LinkEvent& e) const {
    if (on_link_event_) on_link_event_(e);
  }

 private:
  EventHandler on_link_event_;
};

}  // namespace g2u::uav
