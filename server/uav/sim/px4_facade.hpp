// A PX4-like autopilot facade around the simulated multicopter: a pure state machine (no sockets,
// no MAVLink encoding) fed decoded ground-station messages with their arrival time, enforcing
// PX4's rules: arming checks, OFFBOARD only with a live setpoint stream, offboard-loss and
// GCS-link-loss failsafes, and COMMAND_ACK results with real MAV_RESULT codes. Readiness: for
// ready_after_s after start the preflight checks fail (arming DENIED, as while PX4's estimator
// settles); then GPS has a 3D fix and home is the start point.
//
// Time: every input carries now_us (console monotonic microseconds, non-decreasing); the facade
// first advances the vehicle to now_us, then handles the input. The first call sets the epoch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uav/sim/autopilot_facade.hpp"

namespace g2u::sim {

/// What the facade does when a failsafe triggers in the air.
enum class FailsafeAction : std::uint8_t { none, hold, land };

/// The facade's mode (what HEARTBEAT.custom_mode reports: mavlink::px4_custom_mode numbers).
enum class FlightMode : std::uint8_t { auto_loiter, auto_takeoff, auto_land, offboard, posctl };
const char* to_string(FlightMode m);
std::uint32_t custom_mode_of(FlightMode m);

struct Px4FacadeParams {
  double offboard_max_gap_s = 0.5;  ///< setpoints must come at least this often (>= 2 Hz), s. Default 0.5.
  double offboard_warmup_s = 1.0;   ///< ... for this long before OFFBOARD is accepted, s. Default 1.
  double offboard_loss_s = 1.0;     ///< COM_OF_LOSS_T: no setpoint this long leaves OFFBOARD, s. Default 1.
  FailsafeAction offboard_loss_action = FailsafeAction::hold;  ///< Default hold (AUTO.LOITER).
  double gcs_loss_s = 10.0;  ///< COM_DL_LOSS_T: no GCS heartbeat this long is link loss, s. Default 10.
  FailsafeAction gcs_loss_action = FailsafeAction::hold;  ///< Default hold.
  bool require_gcs_for_arming =
      true;  ///< refuse arming without a live GCS heartbeat (force bypasses). Default true.
  double default_takeoff_alt_m =
      2.5;                     ///< MIS_TAKEOFF_ALT, used when NAV_TAKEOFF param7 is NaN, m. Default 2.5.
  int gripper_count = 1;       ///< DO_GRIPPER param1 accepts 1..count (0 is not valid). Default 1.
  double ready_after_s = 0.0;  ///< preflight checks fail (estimator settling, no GPS fix, no home)
                               ///< this long after start, s (force bypasses). Default 0.
  int gps_satellites = 10;     ///< satellites reported once the fix is 3D. Default 10.
};

/// The common status plus PX4's own mode and the offboard stream check.
struct Px4Status : AutopilotStatus {
  FlightMode mode = FlightMode::auto_loiter;
  bool offboard_stream_ok = false;  ///< setpoints streaming well enough to enter OFFBOARD
};

using Px4Notice = AutopilotNotice;

/// Counters for tests and health.
struct Px4Counters {
  std::uint64_t heartbeats = 0, commands = 0, setpoints = 0, setpoints_rejected = 0;
  std::uint64_t offboard_losses = 0, gcs_losses = 0, late_inputs = 0;  ///< late: now_us went back
};

class Px4Facade final : public AutopilotFacade {
 public:
  explicit Px4Facade(const Px4FacadeParams& p = {}, Multicopter vehicle = Multicopter{});

  void on_heartbeat(TimeUs now_us) override;
  mavlink::MavResult on_command(const mavlink::CommandLong& cmd, TimeUs now_us) override;
  SetpointResult on_setpoint(const mavlink::PositionTargetFields& sp, TimeUs now_us) override;
  /// Advances the vehicle to now_us and runs the failsafes. Call at the telemetry rate (>= 50 Hz).
  void update(TimeUs now_us) override;
  void pilot_takeover(TimeUs now_us) override;

  AutopilotStatus status() const override { return px4_status(); }
  Px4Status px4_status() const;
  /// The vehicle's telemetry with now_us = the facade's time and mode = the PX4 mode name.
  Telemetry telemetry() const override;
  std::vector<AutopilotNotice> take_notices() override;
  std::int32_t message_interval_us(std::uint32_t msg_id) const override { return intervals_.get(msg_id); }
  const Px4Counters& counters() const { return counters_; }
  Multicopter& vehicle() override { return vehicle_; }
  const Multicopter& vehicle() const override { return vehicle_; }

 private:
  void advance(TimeUs now_us);
  bool gcs_ok() const;
  bool stream_ok() const;
  bool ready() const;  ///< past ready_after_s: estimator settled, GPS fix, home set
  mavlink::MavResult handle_arm(const mavlink::CommandLong& c);
  mavlink::MavResult handle_takeoff(const mavlink::CommandLong& c);
  mavlink::MavResult handle_land();
  mavlink::MavResult handle_set_mode(const mavlink::CommandLong& c);
  mavlink::MavResult handle_gripper(const mavlink::CommandLong& c);
  mavlink::MavResult enter_offboard();
  void apply_failsafe(FailsafeAction a);
  void follow_vehicle_phase();
  void notice(std::uint8_t severity, std::string text);

  Px4FacadeParams p_;
  Multicopter vehicle_;
  FlightMode mode_ = FlightMode::auto_loiter;
  bool started_ = false;
  TimeUs epoch_us_ = 0;
  TimeUs now_us_ = 0;
  TimeUs last_heartbeat_us_ = 0;
  bool heard_gcs_ = false;
  bool gcs_lost_ = false;
  TimeUs last_setpoint_us_ = 0;
  TimeUs stream_start_us_ = 0;
  bool have_setpoint_ = false;
  VelocitySetpoint setpoint_;
  Vec3 home_ned_m_;  ///< the start point
  MessageIntervals intervals_;
  std::vector<AutopilotNotice> notices_;
  Px4Counters counters_;
};

}  // namespace g2u::sim
