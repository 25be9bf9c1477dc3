// The console's ground-station side of MAVLink, as a pure clock-free state machine (no sockets).
//
// Inputs: received datagrams/frames and operator/pipeline requests, each with the console time
// now_us. Output: poll(now_us) returns the frames to send, finished commands and events. The
// caller (an Asio adapter) sends the frames and calls poll() again by next_deadline_us() at the
// latest. Behaviour (docs/mavlink.md, "Ground-station protocol" and "Flight flows"):
// - HEARTBEAT (GCS: type 6, autopilot 8, state 4) every heartbeat_period_us, from the first poll.
// - Velocity setpoints (SET_POSITION_TARGET_LOCAL_NED, BODY_NED frame 8, type_mask 1479: vx, vy,
//   vz and yaw rate together, as ArduCopter wants) every setpoint_period_us and at once on change,
//   only to a known vehicle. Input older than setpoint_stale_us streams zero velocity (hover);
//   older than setpoint_abandon_us stops streaming so the autopilot's own failsafe takes over.
// - COMMAND_LONG through CommandQueue (retries until COMMAND_ACK, timeout, result reported);
//   operator commands are sent strictly one after another, SET_MESSAGE_INTERVAL in its own lane.
// - engage_control(): PX4 OFFBOARD (DO_SET_MODE 1, 6) once setpoints have streamed for
//   offboard_lead_us; ArduCopter GUIDED (DO_SET_MODE 1, 4); both confirmed from HEARTBEAT
//   custom_mode and re-sent (mode_retry_us after each ACK) until it matches or mode_max_attempts.
// - Link: the vehicle is the first HEARTBEAT from a non-GCS autopilot (or target_sysid); no
//   HEARTBEAT for link_timeout_us = link lost (pending commands fail, mode request dropped);
//   HEARTBEATs again = reconnected (telemetry reset, message intervals re-requested).
// - Flight phases (FlightFlow): a takeoff runs until it has completed before the glove flies
//   (ArduCopter: no setpoints during takeoff or landing, they would replace its target; PX4:
//   OFFBOARD only after AUTO.TAKEOFF); a takeoff that does not climb is reported failed.
// - The autopilot's words: STATUSTEXT joined from its chunks (GcsOutput::texts); a refused
//   command carries the warnings the autopilot gave with it (CommandResult::reason).
// - Readiness facts: SYS_STATUS pre-arm bit, EKF_STATUS_REPORT, HOME_POSITION, GPS_RAW_INT.
// docs/mavlink.md describes every rule.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "g2u/types.hpp"
#include "uav/mavlink/codec.hpp"
#include "uav/mavlink/command_queue.hpp"
#include "uav/mavlink/flight_flow.hpp"
#include "uav/mavlink/statustext.hpp"

namespace g2u::mavlink {

/// A SET_MESSAGE_INTERVAL request sent on every (re)connection.
struct MessageInterval {
  std::uint32_t msgid = 0;
  TimeUs interval_us = 0;  ///< -1 disables the message, 0 restores the default rate
};

struct GcsParams {
  std::uint8_t sysid = 255;                     ///< our system id (usual GCS id)
  std::uint8_t compid = kCompIdMissionPlanner;  ///< MAV_COMP_ID_MISSIONPLANNER
  std::uint8_t target_sysid = 0;                ///< vehicle system id; 0 = the first vehicle heard
  TimeUs heartbeat_period_us = 1'000'000;       ///< 1 Hz
  TimeUs setpoint_period_us = 50'000;           ///< 20 Hz (PX4 needs > 2 Hz, ArduCopter > 1/3 Hz)
  TimeUs setpoint_stale_us = 500'000;           ///< input this old: stream zero velocity; 0.5 s
  TimeUs setpoint_abandon_us = 3'000'000;       ///< input this old: stop streaming; 3 s
  TimeUs link_timeout_us = 3'000'000;           ///< no vehicle HEARTBEAT this long = link lost; 3 s
  TimeUs offboard_lead_us = 1'000'000;          ///< PX4: stream this long before OFFBOARD; 1 s
  TimeUs mode_retry_us = 1'500'000;             ///< after a DO_SET_MODE ACK, wait this long for the
                                                ///< HEARTBEAT to show the mode (> 1 HEARTBEAT period)
  int mode_max_attempts = 5;                    ///< DO_SET_MODE sends before giving up
  double max_speed_m_s = 15.0;                  ///< last-resort clamp per axis (the arbiter limits first)
  double max_yaw_rate_deg_s = 180.0;            ///< last-resort clamp
  /// A refused command waits this long after its ACK for the autopilot's STATUSTEXTs that say why
  /// (they may come after the COMMAND_ACK); 0.3 s.
  TimeUs refusal_reason_wait_us = 300'000;
  std::vector<MessageInterval> intervals = {
      {Attitude::kId, 50'000},           {LocalPositionNed::kId, 50'000},
      {GlobalPositionInt::kId, 200'000}, {ExtendedSysState::kId, 1'000'000},
      {BatteryStatus::kId, 1'000'000},   {SysStatus::kId, 1'000'000},
      {GpsRawInt::kId, 1'000'000},       {HomePosition::kId, 1'000'000},
      {EkfStatusReport::kId, 1'000'000}};
  CommandQueueParams commands;
  FlightFlowParams flow;
};

/// What the vehicle has said about being ready to fly (nullopt / false: not reported yet).
struct VehicleReadiness {
  std::optional<bool> prearm_ok;             ///< SYS_STATUS pre-arm check bit: health when present
  std::optional<std::uint16_t> ekf_flags;    ///< EKF_STATUS_REPORT.flags (ArduPilot)
  bool home_set = false;                     ///< HOME_POSITION received
  double home_amsl_m = 0.0;                  ///< home altitude above mean sea level (when home_set)
  std::optional<std::uint8_t> gps_fix_type;  ///< GPS_RAW_INT.fix_type
  int gps_satellites = -1;                   ///< -1 unknown
  /// GLOBAL_POSITION_INT's latitude, longitude (deg), once one other than 0, 0 came.
  std::optional<std::pair<double, double>> global_deg;
  /// HOME_POSITION's latitude, longitude (deg).
  std::optional<std::pair<double, double>> home_deg;
  /// The last arm refusal's reason (cleared when armed): PX4 does not report its pre-arm state
  /// in SYS_STATUS, so a refused arm is the only word of it.
  std::string last_arm_refusal;
};

enum class GcsEvent : std::uint8_t {
  link_up,           ///< first HEARTBEAT of the vehicle, or its return after link loss
  link_lost,         ///< no HEARTBEAT for link_timeout_us
  mode_confirmed,    ///< HEARTBEAT shows the control mode (OFFBOARD / GUIDED)
  mode_failed,       ///< mode_max_attempts sends without the HEARTBEAT showing it, or no support
  setpoint_stale,    ///< setpoint input stale: now streaming zero velocity
  setpoint_stopped,  ///< setpoint input abandoned: streaming stopped
  clock_went_back,   ///< now_us decreased; the older time was kept
};
const char* to_string(GcsEvent e);

struct GcsOutput {
  std::vector<std::vector<std::uint8_t>> frames;  ///< to send, in this order
  std::vector<CommandResult> results;             ///< commands finished since the last poll
  std::vector<GcsEvent> events;
  std::vector<AutopilotText> texts;  ///< STATUSTEXT, joined, in arrival order
  std::vector<FlowEvent> flow;       ///< takeoff complete/failed, landed
};

/// "MAV_RESULT_FAILED" etc.; "no ACK" (255) when none arrived.
const char* mav_result_name(std::uint8_t mav_result);
/// For the operator: "arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)",
/// "arm accepted", "takeoff timed out: no answer after 4 transmission(s)".
std::string describe(const CommandResult& r, const std::string& action);

/// State of the control-mode request (engage_control()).
enum class ModeRequest : std::uint8_t { idle, waiting_for_stream, sending, confirmed, failed };

struct GcsCounters {
  std::uint64_t frames_in = 0;       ///< frames handed to on_frame
  std::uint64_t ignored_frames = 0;  ///< from other systems/components, or before a vehicle
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t setpoints_sent = 0;
  std::uint64_t commands_sent = 0;       ///< COMMAND_LONG transmissions incl. retries
  std::uint64_t rejected_setpoints = 0;  ///< non-finite input replaced by zero
  std::uint64_t link_losses = 0;
};

class GcsProtocol {
 public:
  explicit GcsProtocol(GcsParams p = {});

  // ---- Inputs ----
  /// One received UDP datagram (parsed with datagram semantics, see Parser::feed_datagram).
  void on_datagram(std::span<const std::uint8_t> bytes, TimeUs now_us);
  /// One verified frame (when the caller parses itself).
  void on_frame(const Frame& f, TimeUs now_us);

  /// The latest velocity setpoint from the safety arbiter: forward/right/down m/s and
  /// yaw_rate_deg_s are used (zero when !motion_enabled); other fields are ignored. Call at the
  /// pipeline rate; a change is sent at the next poll().
  void set_velocity(const FlightCommand& c, TimeUs now_us);
  /// Stops streaming setpoints at once.
  void stop_setpoints();

  std::uint32_t arm(TimeUs now_us);
  std::uint32_t disarm(TimeUs now_us, bool force = false);  ///< force: p2 = kArmDisarmForce
  /// Takeoff to alt_m above home. ArduPilot: GUIDED first when not in it, p7 = alt_m (relative).
  /// PX4 wants AMSL: p7 = home AMSL + alt_m (HOME_POSITION, else GLOBAL_POSITION_INT) when known,
  /// else NaN (PX4's default altitude); a pending OFFBOARD request is dropped (it would end the
  /// takeoff). The flight flow then runs the takeoff until it completes or fails.
  std::uint32_t takeoff(double alt_m, TimeUs now_us);
  /// Lands; the mode request is dropped so nothing takes the vehicle out of its landing.
  std::uint32_t land(TimeUs now_us);
  std::uint32_t set_gripper(bool grab,
                            TimeUs now_us);  ///< DO_GRIPPER p1 = 1, p2 = 1 grab / 0 release
  std::uint32_t set_message_interval(std::uint32_t msgid, TimeUs interval_us, TimeUs now_us);
  /// Any other COMMAND_LONG (targets are filled in).
  std::uint32_t send_command(std::uint16_t command, const std::array<float, 7>& params, TimeUs now_us);

  /// Requests the autopilot's setpoint-following mode (PX4 OFFBOARD, ArduCopter GUIDED). During a
  /// takeoff it waits for the takeoff to complete; during a landing it ends the landing (Hold).
  void engage_control(TimeUs now_us);
  /// Drops the mode request (does not change the vehicle's mode).
  void cancel_control();

  // ---- Output ----
  /// Everything due at now_us. Call after inputs and at the latest by next_deadline_us().
  GcsOutput poll(TimeUs now_us);
  /// The next time poll() has work (heartbeat, setpoint, retry, timeouts).
  TimeUs next_deadline_us() const;

  // ---- State ----
  const Telemetry& telemetry() const { return telemetry_; }
  bool link_ok() const { return link_ok_; }
  bool vehicle_known() const { return vehicle_sysid_ != 0; }
  std::uint8_t vehicle_sysid() const { return vehicle_sysid_; }
  std::uint8_t vehicle_compid() const { return vehicle_compid_; }
  std::uint8_t autopilot() const { return autopilot_; }  ///< MAV_AUTOPILOT of the vehicle
  std::uint32_t custom_mode() const { return custom_mode_; }
  ModeRequest mode_request() const { return mode_.state; }
  bool streaming() const { return streaming_; }
  /// Setpoints are streaming and reach the vehicle (not withheld during an ArduCopter takeoff or
  /// landing).
  bool setpoints_reach_vehicle() const;
  const FlightFlow& flight() const { return flow_; }
  const VehicleReadiness& readiness() const { return readiness_; }
  /// Height above home from GLOBAL_POSITION_INT (else -LOCAL_POSITION_NED z); NaN unknown.
  double height_m() const;
  /// The last texts the autopilot sent (at most kRecentTexts), oldest first.
  static constexpr std::size_t kRecentTexts = 20;
  const std::deque<AutopilotText>& recent_texts() const { return recent_texts_; }
  const GcsCounters& counters() const { return counters_; }
  const Parser& parser() const { return parser_; }
  const GcsParams& params() const { return params_; }

 private:
  struct ModeState {
    ModeRequest state = ModeRequest::idle;
    int attempts = 0;
    std::uint32_t ticket = 0;  ///< the DO_SET_MODE in flight, 0 when none
    TimeUs next_attempt_us = 0;
  };

  TimeUs accept_time(TimeUs now_us);
  void on_heartbeat(const Frame& f, const Heartbeat& hb, TimeUs now_us);
  void on_connected(TimeUs now_us);
  void on_telemetry(const Message& m);
  std::uint32_t submit(std::uint16_t command, const std::array<float, 7>& params, TimeUs now_us);
  CommandQueue& queue_for(std::uint16_t command);
  void step_link(TimeUs now_us, GcsOutput& out);
  void step_heartbeat(TimeUs now_us, GcsOutput& out);
  void step_setpoint(TimeUs now_us, GcsOutput& out);
  void step_mode(TimeUs now_us, GcsOutput& out);
  void step_commands(TimeUs now_us, GcsOutput& out);
  void note_result(const CommandResult& r, TimeUs now_us);
  void step_texts(TimeUs now_us, GcsOutput& out);
  void release_results(std::vector<CommandResult> fresh, TimeUs now_us, GcsOutput& out);
  void step_flow(TimeUs now_us, GcsOutput& out);
  FlightFacts facts() const;
  std::string warnings_since(TimeUs since_us, std::uint16_t command) const;
  void request_control_mode();
  std::uint32_t boot_ms(TimeUs now_us) const;

  GcsParams params_;
  Encoder encoder_;
  Parser parser_;
  CommandQueue commands_;           ///< operator commands, strictly in order (arm before takeoff)
  CommandQueue interval_commands_;  ///< SET_MESSAGE_INTERVAL, a lane of its own so start-up
                                    ///< configuration never delays an operator command
  Telemetry telemetry_;
  GcsCounters counters_;
  std::vector<GcsEvent> pending_events_;

  TimeUs last_now_us_ = 0;
  bool started_ = false;
  TimeUs start_us_ = 0;
  TimeUs next_heartbeat_us_ = 0;

  std::uint8_t vehicle_sysid_ = 0, vehicle_compid_ = 0;
  std::uint8_t autopilot_ = kAutopilotInvalid;
  std::uint8_t base_mode_ = 0;
  std::uint32_t custom_mode_ = 0;
  bool link_ok_ = false;
  TimeUs last_heartbeat_us_ = 0;
  std::int32_t home_amsl_mm_ = 0;
  bool home_known_ = false;

  SetPositionTargetLocalNed setpoint_;  ///< the setpoint to stream (velocities only)
  bool have_setpoint_input_ = false;
  bool setpoint_changed_ = false;
  bool streaming_ = false;
  bool stale_reported_ = false;
  TimeUs last_setpoint_input_us_ = 0;
  TimeUs last_setpoint_sent_us_ = 0;
  TimeUs streaming_since_us_ = 0;

  ModeState mode_;
  std::uint32_t gripper_ticket_ = 0;
  bool gripper_grab_requested_ = false;

  StatustextAssembler assembler_;
  std::vector<AutopilotText> new_texts_;    ///< joined since the last poll
  std::deque<AutopilotText> recent_texts_;  ///< for refusal reasons and the dashboard
  struct Held {
    CommandResult result;
    TimeUs acked_us = 0;
  };
  std::vector<Held> held_;               ///< refused results waiting for their reason
  std::vector<FlowEvent> pending_flow_;  ///< flow events made outside poll()
  FlightFlow flow_;
  std::uint32_t takeoff_ticket_ = 0;
  std::uint32_t arm_ticket_ = 0;
  bool px4_takeoff_mode_seen_ = false;
  VehicleReadiness readiness_;
  double global_height_m_ = 0.0;
  bool global_height_known_ = false;
};

}  // namespace g2u::mavlink
