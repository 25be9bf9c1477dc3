// The console's view of a flight's phases on a real autopilot: takeoff until it has completed,
// glove control in the air, landing until the vehicle is down. Pure and clock-free.
//
// Why it exists: an autopilot's own takeoff and landing must not be cancelled by the console. On
// ArduCopter (GUIDED) any velocity target replaces a takeoff target, so the console withholds its
// setpoints until the takeoff has completed; on PX4 the takeoff runs in AUTO.TAKEOFF and OFFBOARD
// is engaged only after it. A takeoff that does not climb is reported as failed with the reason.
//
// Takeoff complete: the height above home is within (1 - complete_fraction) of the target, or
// (PX4) the autopilot left AUTO.TAKEOFF for AUTO.LOITER in the air. Failed: the takeoff command
// refused; the vehicle disarmed; no climb of climb_min_m within climb_timeout_us of the ACK; the
// target not reached within climb_timeout_us + target / min_climb_rate_m_s.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "g2u/types.hpp"

namespace g2u::mavlink {

enum class FlightPhase : std::uint8_t { ground, taking_off, flying, landing };
enum class TakeoffState : std::uint8_t { none, requested, climbing, complete, failed };
const char* to_string(FlightPhase p);
const char* to_string(TakeoffState s);

struct FlightFlowParams {
  double complete_fraction = 0.9;       ///< complete at this fraction of the target height. Default 0.9
  TimeUs climb_timeout_us = 5'000'000;  ///< after the ACK, this long to climb climb_min_m. Default 5 s
  double climb_min_m = 0.3;             ///< the climb that shows the takeoff runs, m. Default 0.3
  double min_climb_rate_m_s = 0.25;     ///< slowest climb accepted for the whole takeoff, m/s. Default 0.25
};

/// What the flow watches, from the vehicle's telemetry.
struct FlightFacts {
  bool link_ok = false;
  bool armed = false;
  LandedState landed = LandedState::unknown;
  double height_m = std::numeric_limits<double>::quiet_NaN();  ///< above home; NaN unknown
  bool autopilot_takeoff_done = false;  ///< PX4: AUTO.TAKEOFF ended in AUTO.LOITER in the air
};

enum class FlowEventKind : std::uint8_t { takeoff_climbing, takeoff_complete, takeoff_failed, landed };
struct FlowEvent {
  FlowEventKind kind = FlowEventKind::takeoff_complete;
  std::string message;  ///< for the operator: "takeoff complete at 1.9 m (target 2.0 m)"
};

class FlightFlow {
 public:
  explicit FlightFlow(FlightFlowParams p = {}) : p_(p) {}

  /// A takeoff to target_m above home was sent (its ACK is pending).
  void takeoff_requested(double target_m, const FlightFacts& f, TimeUs now_us);
  /// The takeoff's COMMAND_ACK: accepted, or refused with the operator message `why`.
  void takeoff_answered(bool accepted, const std::string& why, TimeUs now_us, std::vector<FlowEvent>& out);
  /// A landing was sent.
  void land_requested(TimeUs now_us);
  /// The operator took control back during a landing (Hold): the vehicle is flying again.
  void landing_aborted();
  /// New telemetry (or a poll): advances the phases, appends what happened.
  void update(const FlightFacts& f, TimeUs now_us, std::vector<FlowEvent>& out);
  /// The link was lost or came back: the vehicle's state is unknown, start from telemetry.
  void reset();

  FlightPhase phase() const { return phase_; }
  TakeoffState takeoff_state() const { return takeoff_; }
  double target_m() const { return target_m_; }
  /// "climbing: 1.2 of 2.0 m", the failure reason, "" when none.
  const std::string& detail() const { return detail_; }
  /// When update() must run even without telemetry (a takeoff deadline); INT64_MAX when none.
  TimeUs next_deadline_us() const;

 private:
  void fail(const std::string& why, const FlightFacts& f, std::vector<FlowEvent>& out);
  void complete(const FlightFacts& f, std::vector<FlowEvent>& out);

  FlightFlowParams p_;
  FlightPhase phase_ = FlightPhase::ground;
  TakeoffState takeoff_ = TakeoffState::none;
  double target_m_ = 0.0;
  double start_height_m_ = 0.0;
  double best_height_m_ = 0.0;
  bool climb_reported_ = false;
  TimeUs accepted_us_ = 0;
  std::string detail_;
};

}  // namespace g2u::mavlink
