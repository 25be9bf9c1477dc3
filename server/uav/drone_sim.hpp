// The autopilot side of MAVLink for `g2u drone-sim`: a simulated autopilot (the PX4-like or the
// ArduCopter-like facade, sim::AutopilotFacade) behind a MAVLink v2 endpoint (decode GCS frames ->
// facade inputs, facade state -> telemetry streams), pure and clock-free (no sockets): the shell in
// app/drone_sim_cmd.cpp owns the socket, clock and signals.
//
// On the wire it behaves as PX4 SITL / ArduCopter SITL do toward a ground station (sysid 1, compid
// MAV_COMP_ID_AUTOPILOT1, MAV_TYPE_QUADROTOR, MAV_AUTOPILOT PX4 or ArduPilot from the facade): HEARTBEAT at 1
// Hz; ATTITUDE and LOCAL_POSITION_NED at the telemetry rate; GLOBAL_POSITION_INT, SYS_STATUS (pre-arm bit),
// BATTERY_STATUS, EXTENDED_SYS_STATE at the status rate; GPS_RAW_INT, HOME_POSITION (once home is set) and,
// for ArduPilot, EKF_STATUS_REPORT at the readiness rate; SET_MESSAGE_INTERVAL changes any of them,
// REQUEST_MESSAGE sends one at once; COMMAND_ACK at once for every COMMAND_LONG addressed to it;
// STATUSTEXT for the facade's notices (PX4: texts over 50 characters in chunks sharing a non-zero
// id, as PX4 sends them). NAV_TAKEOFF param7: PX4 reads it as AMSL, so the home altitude
// (home_amsl_m, reported in GLOBAL_POSITION_INT.alt) is subtracted before the facade, which takes
// metres above home (NaN stays NaN: PX4 MIS_TAKEOFF_ALT 2.5 m); ArduPilot reads it as metres above
// home already and it goes to the facade as sent.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "uav/mavlink/codec.hpp"
#include "uav/sim/arducopter_facade.hpp"
#include "uav/sim/px4_facade.hpp"

namespace g2u::uav {

struct DroneSimParams {
  std::uint8_t sysid = 1;                            ///< our system id. Default 1 (PX4 MAV_SYS_ID)
  std::uint8_t compid = mavlink::kCompIdAutopilot1;  ///< MAV_COMP_ID_AUTOPILOT1
  double home_amsl_m = 34.0;                         ///< home altitude above mean sea level, m. Default 34
  double home_lat_deg = 52.5163;                     ///< home latitude, deg. Default 52.5163 (Berlin)
  double home_lon_deg = 13.3777;                     ///< home longitude, deg. Default 13.3777
  double telemetry_rate_hz = 50.0;         ///< ATTITUDE, LOCAL_POSITION_NED default rate, Hz. Default 50
  double status_rate_hz = 2.0;             ///< SYS_STATUS, BATTERY_STATUS, EXTENDED_SYS_STATE, Hz. Default 2
  double global_rate_hz = 5.0;             ///< GLOBAL_POSITION_INT default rate, Hz. Default 5
  double readiness_rate_hz = 1.0;          ///< GPS_RAW_INT, HOME_POSITION, EKF_STATUS_REPORT, Hz. Default 1
  TimeUs heartbeat_period_us = 1'000'000;  ///< HEARTBEAT, us. Default 1 s
  TimeUs physics_period_us = 10'000;       ///< facade update at least this often, us. Default 10 ms
};

/// A line for the operator/tests: a state change, an ack or a notice.
struct DroneSimNote {
  TimeUs now_us = 0;
  std::string text;  ///< e.g. "armed", "mode OFFBOARD", "landed in_air", "ack 400 accepted"
};

struct DroneSimOutput {
  std::vector<std::vector<std::uint8_t>> frames;  ///< to send to the GCS, in order
  std::vector<DroneSimNote> notes;
};

struct DroneSimCounters {
  std::uint64_t datagrams_in = 0, frames_in = 0;
  std::uint64_t gcs_heartbeats = 0, commands = 0, setpoints = 0, setpoints_rejected = 0;
  std::uint64_t ignored = 0;  ///< frames not for us or of no interest (other targets, our own ids)
  std::uint64_t frames_out = 0;
};

class DroneSim {
 public:
  DroneSim(const DroneSimParams& p, sim::Px4Facade facade);
  DroneSim(const DroneSimParams& p, sim::ArduCopterFacade facade);
  DroneSim(const DroneSimParams& p, std::unique_ptr<sim::AutopilotFacade> facade);

  /// One received datagram at now_us; acks and notices produced by it are appended to out.
  void on_datagram(std::span<const std::uint8_t> bytes, TimeUs now_us, DroneSimOutput& out);
  /// Advances the vehicle to now_us and appends every stream message that is due.
  void poll(TimeUs now_us, DroneSimOutput& out);
  /// When poll() next has work.
  TimeUs next_deadline_us() const;
  /// A pilot's RC mode switch (drone-sim: SIGUSR1): the facade's takeover, its notice and mode line.
  void pilot_takeover(TimeUs now_us, DroneSimOutput& out);

  const sim::AutopilotFacade& facade() const { return *facade_; }
  sim::AutopilotFacade& facade() { return *facade_; }
  bool px4() const { return px4_; }  ///< PX4 personality (AMSL takeoff, chunked STATUSTEXT)
  const DroneSimCounters& counters() const { return counters_; }
  const mavlink::Parser& parser() const { return parser_; }
  const DroneSimParams& params() const { return p_; }

  /// NAV_TAKEOFF param7 as PX4 reads it (AMSL) -> metres above home for the facade (NaN stays).
  static float takeoff_p7_to_relative(float p7_amsl_m, double home_amsl_m);
  /// STATUSTEXT for one notice: one message, or (chunked, text over 50 characters) chunks sharing
  /// id, chunk_seq 0, 1, ..., the last one shorter than 50 characters (NUL-terminated; an empty
  /// chunk when the text fills its chunks exactly).
  static std::vector<mavlink::Statustext> statustext_chunks(const sim::AutopilotNotice& n, bool chunked,
                                                            std::uint16_t id);

 private:
  /// A periodic stream: msgid and its next due time.
  struct Stream {
    std::uint32_t msgid;
    TimeUs default_period_us;
    TimeUs next_us = 0;
  };

  void on_frame(const mavlink::Frame& f, TimeUs now_us, DroneSimOutput& out);
  void on_command(const mavlink::Frame& f, const mavlink::CommandLong& c, TimeUs now_us, DroneSimOutput& out);
  TimeUs period_of(const Stream& s) const;  ///< -1: disabled
  bool can_emit(std::uint32_t msgid) const;
  void emit(std::uint32_t msgid, TimeUs now_us, DroneSimOutput& out);
  void emit_readiness(std::uint32_t msgid, TimeUs now_us, DroneSimOutput& out);
  void send_notices(TimeUs now_us, DroneSimOutput& out);
  void report_changes(TimeUs now_us, DroneSimOutput& out);
  std::uint32_t boot_ms(TimeUs now_us) const;
  template <class M>
  void send(const M& m, DroneSimOutput& out) {
    out.frames.push_back(encoder_.encode(m));
    ++counters_.frames_out;
  }

  DroneSimParams p_;
  std::unique_ptr<sim::AutopilotFacade> facade_;
  bool px4_ = true;
  mavlink::Encoder encoder_;
  mavlink::Parser parser_;
  DroneSimCounters counters_;
  std::vector<Stream> streams_;
  bool started_ = false;
  TimeUs start_us_ = 0;
  TimeUs last_update_us_ = 0;
  std::uint8_t gcs_sysid_ = 0, gcs_compid_ = 0;  ///< last GCS heard (ack targets)
  // Last reported state (for change notes).
  bool reported_ = false;
  std::uint16_t next_text_id_ = 1;  ///< STATUSTEXT.id of the next chunked text (never 0)
  sim::AutopilotStatus last_status_;
  bool last_gripper_closed_ = false;
};

}  // namespace g2u::uav
