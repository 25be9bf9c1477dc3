// A deterministic, clock-free multicopter model with a world: velocity tracking, takeoff and landing,
// ground contact, collisions, gates, a gripper, a battery and wind. Stepped with an explicit dt.
//
// Frames: position and velocity in local NED metres (ground plane z = 0, see world.hpp); commands
// in the body frame forward/right/down (rotated by heading only, like MAVLink BODY_NED); yaw rate
// + clockwise seen from above. Internally the model advances in fixed substeps (params.substep_s),
// carrying the remainder, so the result never depends on how the caller slices time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "g2u/types.hpp"
#include "uav/sim/battery.hpp"
#include "uav/sim/wind.hpp"
#include "uav/sim/world.hpp"

namespace g2u::sim {

/// Outcome of a command.
enum class Result : std::uint8_t {
  accepted,
  denied_not_armed,    ///< needs the motors armed
  denied_in_air,       ///< only allowed on the ground (arm, takeoff, disarm without force)
  denied_on_ground,    ///< only allowed in the air (land, hold)
  denied_busy,         ///< a takeoff or landing sequence owns the vehicle (velocity setpoints)
  denied_bad_value,    ///< NaN/inf or out of the accepted range
  denied_battery_low,  ///< battery below the critical level (arming)
};
const char* to_string(Result r);

/// Flight phase (what Telemetry::landed reports).
enum class Phase : std::uint8_t { on_ground, taking_off, in_air, landing };
const char* to_string(Phase p);

/// How the vehicle is guided while in_air.
enum class Guidance : std::uint8_t { velocity, hold };

/// Velocity setpoint in the body frame (heading-rotated), what the console streams.
struct VelocitySetpoint {
  double forward_m_s = 0.0;     ///< + forward
  double right_m_s = 0.0;       ///< + right
  double down_m_s = 0.0;        ///< + down
  double yaw_rate_deg_s = 0.0;  ///< + clockwise seen from above
};

enum class EventKind : std::uint8_t {
  collision,         ///< contact began with an obstacle, "ground" (hard impact) or "bounds"
  gate_passed,       ///< direction +1 along the gate heading, -1 against it
  object_grasped,    ///< the gripper closed on an object
  grasp_missed,      ///< the gripper closed on nothing (name: the nearest too-heavy object, or "")
  object_released,   ///< the gripper opened and let the object go
  object_dropped,    ///< the object was lost in a collision
  liftoff,           ///< left the ground (takeoff accepted or climb setpoint on the ground)
  touchdown,         ///< landed (on the ground, motors still armed unless falling)
  auto_disarmed,     ///< disarmed by the model (after landing or preflight timeout)
  battery_low,       ///< crossed battery_low_pct
  battery_critical,  ///< crossed battery_critical_pct (an automatic landing starts if flying)
};
const char* to_string(EventKind k);

struct SimEvent {
  EventKind kind = EventKind::collision;
  TimeUs t_us = 0;       ///< simulation time, us
  std::string name;      ///< obstacle, gate or object name ("ground", "bounds" for those)
  Vec3 pos_ned_m;        ///< vehicle position at the event, NED m
  double speed_m_s = 0;  ///< collision: impact speed along the contact normal, m/s; else |v|
  int direction = 0;     ///< gate_passed: +1 / -1
};

/// Model parameters (user units). Defaults are a 1.5 kg quadrotor on a 4S 5 Ah pack.
struct MulticopterParams {
  double substep_s = 0.002;                ///< internal fixed step, s (0 < x <= 0.02). Default 2 ms.
  double max_dt_s = 1.0;                   ///< a longer step() is clamped to this and counted. Default 1 s.
  double velocity_tau_s = 0.4;             ///< velocity tracking time constant, s. Default 0.4.
  double max_accel_m_s2 = 4.0;             ///< horizontal acceleration limit, m/s^2. Default 4.
  double max_vertical_accel_m_s2 = 3.0;    ///< vertical acceleration limit, m/s^2. Default 3.
  double max_horizontal_speed_m_s = 12.0;  ///< hard horizontal speed limit, m/s. Default 12.
  double max_climb_rate_m_s = 3.0;         ///< m/s. Default 3.
  double max_descent_rate_m_s = 2.0;       ///< m/s. Default 2.
  double max_yaw_rate_deg_s = 120.0;       ///< deg/s. Default 120.
  double yaw_rate_tau_s = 0.15;            ///< yaw-rate time constant, s. Default 0.15.
  double max_yaw_accel_deg_s2 = 360.0;     ///< deg/s^2. Default 360.
  double position_gain_1_s = 1.0;          ///< hold / takeoff position loop gain, 1/s. Default 1.
  double hold_max_speed_m_s = 3.0;         ///< speed cap of the position loop, m/s. Default 3.
  double takeoff_climb_rate_m_s = 1.0;     ///< m/s. Default 1.
  double takeoff_tolerance_m = 0.1;        ///< takeoff done within this of the target, m. Default 0.1.
  double min_takeoff_alt_m = 0.5;          ///< m. Default 0.5.
  double max_takeoff_alt_m = 50.0;         ///< m. Default 50.
  double land_descent_rate_m_s = 0.7;      ///< m/s (PX4 MPC_LAND_SPEED). Default 0.7.
  double land_detect_s = 0.3;  ///< ground contact without climb demand before landed, s. Default 0.3.
  double liftoff_climb_m_s =
      0.3;  ///< a climb setpoint above this lifts off when armed on ground, m/s. Default 0.3.
  double auto_disarm_s = 2.0;  ///< disarm this long after touchdown, s. Default 2.
  double preflight_disarm_s =
      10.0;  ///< disarm when armed on the ground without taking off, s (PX4 COM_DISARM_PRFLT). Default 10.
  double hard_landing_m_s = 2.0;    ///< ground impact faster than this is a collision, m/s. Default 2.
  double radius_m = 0.3;            ///< collision sphere radius around the position, m. Default 0.3.
  double contact_release_m = 0.05;  ///< a contact ends when the gap exceeds this, m. Default 0.05.
  double drop_impact_m_s = 1.5;     ///< a collision at least this fast drops the payload, m/s. Default 1.5.
  double mass_kg = 1.5;             ///< vehicle mass without payload, kg. Default 1.5.
  double gripper_offset_m = 0.15;   ///< gripper point below the position, m. Default 0.15.
  double gripper_max_payload_kg = 1.0;   ///< heavier objects are not grasped, kg. Default 1.
  double drag_1_s = 0.25;                ///< linear air drag per unit mass, 1/s. Default 0.25.
  double wind_estimate_tau_s = 1.5;      ///< the controller's wind estimate lags by this, s. Default 1.5.
  double hover_current_a = 18.0;         ///< current in hover, A. Default 18.
  double climb_current_a_per_m_s = 2.0;  ///< extra current per m/s of climb, A. Default 2.
  double idle_current_a = 2.0;           ///< armed on the ground, A. Default 2.
  double avionics_current_a = 0.3;       ///< disarmed, A. Default 0.3.
  double battery_low_pct = 20.0;         ///< %. Default 20.
  double battery_critical_pct = 10.0;    ///< %: no arming, automatic landing. Default 10.
  std::size_t max_queued_events = 256;   ///< older events are dropped (and counted) beyond this. Default 256.
  BatteryParams battery;
};

/// Dynamic state of one graspable object.
struct ObjectState {
  Vec3 pos_ned_m;  ///< grasp point, NED m
  bool held = false;
};

/// Everything that evolves (get/set/reset: replay and save/restore).
struct MulticopterState {
  std::int64_t time_ns = 0;     ///< simulation time, ns
  std::int64_t pending_ns = 0;  ///< time not yet simulated (less than one substep), ns
  bool armed = false;
  Phase phase = Phase::on_ground;
  Guidance guidance = Guidance::hold;
  Vec3 pos_ned_m, vel_ned_m_s, accel_ned_m_s2;  ///< accel: of the last substep
  double yaw_rad = 0.0;                         ///< heading, rad, (-pi, pi], 0 = north, + clockwise
  double yaw_rate_deg_s = 0.0;                  ///< actual yaw rate
  Vec3 thrust_ned_m_s2;       ///< specific thrust of the last substep, NED m/s^2 (hover: 0,0,-g);
                              ///< roll and pitch are derived from it (body z points against it)
  VelocitySetpoint setpoint;  ///< last accepted setpoint (clamped to the limits)
  Vec3 hold_pos_ned_m;        ///< target of hold / takeoff / landing (xy) guidance
  double takeoff_alt_m = 0.0;
  double ground_contact_s = 0.0;  ///< time touching the ground while flying
  double armed_on_ground_s = 0.0;
  bool landed_after_flight = false;
  bool ground_impact = false;  ///< in a (hard) contact with the ground
  bool fence_contact = false;
  std::vector<std::uint8_t> obstacle_contact;  ///< per obstacle: boxes, then cylinders
  bool gripper_closed = false;
  int held_object = -1;  ///< index into objects, -1 none
  std::vector<ObjectState> objects;
  Vec3 wind_estimate_ned_m_s;
  WindState wind;
  BatteryState battery;
  bool battery_low_sent = false, battery_critical_sent = false;
  std::uint64_t rejected_commands = 0;  ///< commands that returned anything but accepted
  std::uint64_t clamped_steps = 0;      ///< step() calls with dt beyond max_dt_s or invalid
  std::uint64_t dropped_events = 0;     ///< events lost because nobody drained the queue
};

class Multicopter {
 public:
  explicit Multicopter(const MulticopterParams& p = {}, World world = {});

  /// Advances the simulation by dt_s (s). dt <= 0 or non-finite is ignored and counted; dt above
  /// max_dt_s is clamped and counted. Runs whole substeps; the remainder carries to the next call.
  void step(double dt_s);

  Result arm();
  /// Without force only on the ground; force in the air cuts the motors (the vehicle falls).
  Result disarm(bool force = false);
  /// Climb to alt_m (m above the ground) at the takeoff rate, then hold. Armed and on the ground.
  Result takeoff(double alt_m);
  /// Descend at the landing rate, touch down, disarm after auto_disarm_s.
  Result land();
  /// Zero velocity, hold the current position (also stops a takeoff or aborts a landing).
  Result hold();
  /// Streams a body-frame velocity setpoint (clamped to the limits). Armed; in_air, or on the
  /// ground where a climb above liftoff_climb_m_s lifts off.
  Result set_velocity(const VelocitySetpoint& sp);
  /// close: grasp the nearest object within reach; open: release what is held.
  Result gripper(GripperAction a);

  /// Telemetry as a link reports it: now_us is simulation time, mode "SIM", link_ok true.
  Telemetry telemetry() const;
  /// Events since the last call, oldest first.
  std::vector<SimEvent> take_events();

  const MulticopterState& state() const { return s_; }
  void set_state(const MulticopterState& s);
  /// Back to the world's start pose: disarmed on the ground, full battery, objects in place.
  void reset();
  const MulticopterParams& params() const { return p_; }
  const World& world() const { return world_; }
  TimeUs time_us() const { return s_.time_ns / 1000; }
  struct Attitude {
    double roll_rad = 0.0, pitch_rad = 0.0;
  };
  /// Roll and pitch from the thrust direction (what an attitude controller would hold).
  Attitude attitude() const;
  /// Current of the last substep, A.
  double current_a() const { return s_.battery.current_a; }

 private:
  void substep();
  void step_on_ground();
  void step_flying(Vec3 wind_ned);
  void step_falling(Vec3 wind_ned);
  bool wants_descent() const;
  Vec3 guidance_velocity_ned(double* yaw_rate_sp_deg_s) const;
  void update_thrust(Vec3 accel_ned, Vec3 wind_ned);
  void resolve_ground();
  void resolve_obstacles();
  void resolve_fence();
  void detect_gates(Vec3 p0);
  void update_battery();
  void move_held_object();
  void let_go(EventKind why);
  void touch_down();
  void emit(EventKind k, const std::string& name, double speed_m_s, int direction = 0);
  Result count(Result r);

  MulticopterParams p_;
  World world_;
  MulticopterState s_;
  Wind wind_;
  Battery battery_;
  std::int64_t substep_ns_ = 2'000'000;
  double h_ = 0.002;
  std::vector<SimEvent> events_;
};

}  // namespace g2u::sim
