// An ArduCopter-like autopilot facade (ArduPilot 4.x) around the simulated multicopter: what a
// ground station sees of ArduCopter, as a pure state machine fed decoded messages with their
// arrival time (see autopilot_facade.hpp).
//
// Modelled: MAV_AUTOPILOT_ARDUPILOTMEGA heartbeats with ArduCopter mode numbers (boot STABILIZE);
// the EKF needing ekf_ready_s before it has a position (until then arming fails with "PreArm: Need
// Position Estimate", GUIDED/LOITER/RTL/BRAKE are refused "requires position", no home, no GPS
// fix); armable modes; DISARM_DELAY auto-disarm on the ground; NAV_TAKEOFF only armed in GUIDED
// with param7 in metres above home; GUIDED velocity targets that replace whatever the vehicle was
// doing (a takeoff included), GUID_TIMEOUT; LAND disarming at touchdown; RTL; a gripper only when
// configured; FAILED (not DENIED) for refusals, as ArduPilot answers; no GCS failsafe
// (FS_GCS_ENABLE 0). STATUSTEXT as ArduPilot words it (<= 50 characters, never chunked).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uav/sim/autopilot_facade.hpp"

namespace g2u::sim {

/// ArduCopter flight modes; the value is HEARTBEAT.custom_mode (Mode::Number, mavlink::kCopter*).
enum class CopterMode : std::uint8_t {
  stabilize = mavlink::kCopterStabilize,
  alt_hold = mavlink::kCopterAltHold,
  auto_mission = mavlink::kCopterAuto,
  guided = mavlink::kCopterGuided,
  loiter = mavlink::kCopterLoiter,
  rtl = mavlink::kCopterRtl,
  land = mavlink::kCopterLand,
  brake = mavlink::kCopterBrake,
};
/// "STABILIZE", "ALT_HOLD", "AUTO", "GUIDED", "LOITER", "RTL", "LAND", "BRAKE".
const char* to_string(CopterMode m);

struct ArduCopterParams {
  double ekf_ready_s = 8.0;  ///< time from boot to an EKF position (home, GPS 3D fix), s. Default 8
                             ///< (SITL takes about 40 s).
  double disarm_delay_s =
      10.0;  ///< DISARM_DELAY: armed on the ground this long disarms, s; 0 never. Default 10.
  double guided_timeout_s =
      3.0;  ///< GUID_TIMEOUT: GUIDED velocity control stops without a new target, s. Default 3.
  double gcs_timeout_s =
      5.0;  ///< FS_GCS_TIMEOUT: no GCS heartbeat this long = link not ok (no action), s. Default 5.
  bool gripper = false;             ///< GRIP_ENABLE: a gripper is configured. Default false (SITL has none).
  double ground_tolerance_m = 0.2;  ///< a takeoff replaced by a velocity target this close to the ground
                                    ///< stays on the ground, m. Default 0.2.
  double takeoff_climb_m_s = 2.5;   ///< WPNAV_SPEED_UP in GUIDED takeoff, m/s. Default 2.5.
  double land_speed_m_s = 0.5;      ///< LAND_SPEED, m/s. Default 0.5.
  double rtl_alt_m = 15.0;          ///< RTL_ALT: RTL first climbs to this above home, m. Default 15.
  double rtl_speed_m_s = 5.0;       ///< horizontal return speed (WPNAV_SPEED), m/s. Default 5.
  int gps_satellites = 10;          ///< satellites once the fix is 3D. Default 10.
};

/// Counters for tests and health.
struct ArduCopterCounters {
  std::uint64_t heartbeats = 0, commands = 0, setpoints = 0, setpoints_rejected = 0;
  std::uint64_t setpoints_ignored = 0;  ///< outside GUIDED
  std::uint64_t guided_timeouts = 0, auto_disarms = 0, late_inputs = 0;
};

class ArduCopterFacade final : public AutopilotFacade {
 public:
  explicit ArduCopterFacade(const ArduCopterParams& p = {}, const Multicopter& vehicle = Multicopter{});

  void on_heartbeat(TimeUs now_us) override;
  mavlink::MavResult on_command(const mavlink::CommandLong& cmd, TimeUs now_us) override;
  SetpointResult on_setpoint(const mavlink::PositionTargetFields& sp, TimeUs now_us) override;
  void update(TimeUs now_us) override;
  void pilot_takeover(TimeUs now_us) override;

  AutopilotStatus status() const override;
  Telemetry telemetry() const override;
  std::vector<AutopilotNotice> take_notices() override;
  std::int32_t message_interval_us(std::uint32_t msg_id) const override { return intervals_.get(msg_id); }
  Multicopter& vehicle() override { return vehicle_; }
  const Multicopter& vehicle() const override { return vehicle_; }

  CopterMode mode() const { return mode_; }
  bool ekf_ready() const;
  const ArduCopterCounters& counters() const { return counters_; }
  const ArduCopterParams& params() const { return p_; }

 private:
  void advance(TimeUs now_us);
  bool gcs_ok() const;
  bool flying() const;
  mavlink::MavResult handle_arm(const mavlink::CommandLong& c);
  mavlink::MavResult handle_takeoff(const mavlink::CommandLong& c);
  mavlink::MavResult handle_gripper(const mavlink::CommandLong& c);
  mavlink::MavResult handle_request_message(const mavlink::CommandLong& c) const;
  /// Copter::set_mode: checks, then the mode's entry action.
  mavlink::MavResult set_mode(std::uint32_t number);
  void enter_mode(CopterMode m);
  /// A GUIDED velocity target (NED) replaces what the vehicle does, a takeoff included.
  void apply_velocity(const VelocitySetpoint& body);
  void settle_on_ground();
  void run_rtl();
  void disarmed();  ///< the vehicle just disarmed: notice, state
  void notice(std::uint8_t severity, std::string text);

  ArduCopterParams p_;
  Multicopter vehicle_;
  CopterMode mode_ = CopterMode::stabilize;
  bool started_ = false;
  TimeUs epoch_us_ = 0;
  TimeUs now_us_ = 0;
  bool ekf_announced_ = false;
  TimeUs last_heartbeat_us_ = 0;
  bool heard_gcs_ = false;
  bool was_armed_ = false;
  TimeUs ground_idle_since_us_ = 0;  ///< armed on the ground since (DISARM_DELAY)
  bool velocity_control_ = false;    ///< GUIDED following velocity targets
  bool guided_stopped_ = false;      ///< GUID_TIMEOUT applied to the current target
  TimeUs last_target_us_ = 0;
  bool rtl_landing_ = false;
  double takeoff_ground_z_ = 0.0;  ///< NED z the current takeoff started from
  Vec3 home_ned_m_;
  MessageIntervals intervals_;
  std::vector<AutopilotNotice> notices_;
  ArduCopterCounters counters_;
};

}  // namespace g2u::sim
