// The console engine: one Asio event loop owning the glove socket, the UAV link, the timers, the
// pipeline and the WebSocket hub (docs/architecture.md, "Threads"). HTTP handlers run elsewhere
// and hand their work to the loop with call().
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/udp.hpp>
#include <asio/post.hpp>
#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>
#include <nlohmann/json.hpp>

#include "api/access_policy.hpp"
#include "api/snapshot.hpp"
#include "app/alarm_registry.hpp"
#include "app/calibration_wizard.hpp"
#include "app/config.hpp"
#include "app/glove_gate.hpp"
#include "app/glove_roster.hpp"
#include "app/latency_stats.hpp"
#include "app/preflight.hpp"
#include "app/profile_io.hpp"
#include "app/session_core.hpp"
#include "app/session_lifecycle.hpp"
#include "app/snapshot_builder.hpp"
#include "g2u/frame_decoder.hpp"
#include "g2u/pipeline.hpp"
#include "uav/mavlink_link.hpp"
#include "uav/ros/ros_link.hpp"
#include "uav/uav_link.hpp"

namespace g2u::api {
class HttpServer;
class WsHub;
}  // namespace g2u::api
namespace g2u::glove {
class GloveSocket;
class VirtualGlove;
}  // namespace g2u::glove
namespace g2u::storage {
class Recorder;
}  // namespace g2u::storage
namespace g2u::rospub {
class GlovePublisher;
}  // namespace g2u::rospub
namespace g2u::sim {
struct SimEvent;
}  // namespace g2u::sim

namespace g2u::app {

/// What `g2u serve` was asked to do (flags over the config file).
struct ServeOptions {
  std::string http_host = "127.0.0.1";
  std::uint16_t http_port = 8080;
  std::optional<std::uint16_t> ws_port;  ///< default: http_port + 1 (0 when http_port is 0)
  std::string glove_host = "0.0.0.0";
  std::uint16_t glove_port = 9750;
  std::string uav = "sim";  ///< "sim", a mavlink: connection string or ros:PROFILE
  std::string db_path;      ///< empty: recording off (set by serve from the data dir)
  std::string sim_glove;    ///< scenario name or file; empty: none
  std::uint64_t sim_glove_seed = 1;
  std::string token;                           ///< required off loopback
  std::string web_root;                        ///< serve the dashboard from this folder instead
  std::string world = "empty";                 ///< simulator world name or file
  std::string data_dir;                        ///< profiles and the default database live here
  std::string config_path;                     ///< where PUT /api/config persists (empty: not persisted)
  uav::MavlinkSigningOptions mavlink_signing;  ///< MAVLink signing key and policy (--mavlink-key)
  uav::roslink::RosOptions ros;                ///< --ros-master, --ros-ns, --ros-remap (docs/ros.md)
  bool ros_publish = false;                    ///< --ros-publish: the glove as ROS topics (docs/ros.md)
};

/// Thrown by Engine::call when the loop did not answer in time.
struct LoopTimeout : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Engine {
 public:
  Engine(ServeOptions options, const Config& config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Opens every socket and starts every service. Throws std::runtime_error with a clear message.
  void start();
  /// Runs the loop until SIGINT/SIGTERM or stop(); returns the exit code.
  int run();
  /// Asks the loop to stop (any thread).
  void stop();

  /// Runs f on the loop thread and returns its result (any thread but the loop's).
  template <class F>
  auto call(F&& f, std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) -> decltype(f()) {
    using R = decltype(f());
    auto task = std::make_shared<std::packaged_task<R()>>(std::forward<F>(f));
    std::future<R> result = task->get_future();
    asio::post(io_, [task] { (*task)(); });
    if (result.wait_for(timeout) != std::future_status::ready) {
      throw LoopTimeout("the console loop did not answer within " + std::to_string(timeout.count()) + " ms");
    }
    return result.get();
  }

  // --- Loop-thread API used by the routes (app/routes.cpp) through call(). ---
  nlohmann::json info() const;
  api::Snapshot snapshot() const;
  void reset_pose();
  /// The HTTP server, once it has bound its port: the WebSocket's allowed Origin names that port, and
  /// the snapshot counts its requests. It must outlive the engine's loop.
  void attach_http(const api::HttpServer& http);
  /// Starts an action. Returns a refusal right away when the console itself refuses (takeoff
  /// without a reference pose, or not ready: the first failing preflight item); otherwise
  /// `answer` is called on the loop with the vehicle's answer (also broadcast as a "uav" event).
  std::optional<uav::ActionResult> uav_action(uav::Action action, double param,
                                              uav::UavLink::ActionDone answer = {});
  const Config& config() const { return core_.config(); }
  /// Validated and applied; returns the field errors when refused (nothing applied then).
  ConfigErrors set_config(const nlohmann::json& j);
  const CalibrationWizard& wizard() const { return wizard_; }
  std::optional<CalibrationWizard::Refusal> start_calibration(const std::string& step);
  /// Saves the wizard's results to the operator profile and applies them.
  nlohmann::json save_calibration();
  std::optional<std::int64_t> session_id() const { return sessions_.id(); }
  /// POST /api/sessions/start: a session now, before the glove streams.
  uav::ActionResult start_session();
  void stop_session(const std::string& reason);
  const ServeOptions& options() const { return options_; }
  /// The simulator's world as the dashboard draws it (GET /api/world); null when not simulated.
  const nlohmann::json& world() const { return world_; }
  std::uint16_t http_port() const;
  std::uint16_t ws_port() const;
  std::uint16_t glove_port() const;

 private:
  void on_glove_datagram(std::string_view datagram, const asio::ip::udp::endpoint& from, TimeUs now_us);
  void on_frame(const GloveFrame& frame, TimeUs receive_us);
  void on_telemetry(const Telemetry& t);
  void on_link_event(const uav::LinkEvent& e);
  /// The go/no-go checklist now (app/preflight.hpp).
  Preflight preflight(TimeUs now_us) const;
  bool glove_fresh(TimeUs now_us) const { return roster_.fresh(now_us, config().pipeline.arbiter); }
  void control_tick();
  void state_tick();
  void apply_command(const Pipeline::Decision& d, TimeUs now_us);
  void send_haptic(const HapticCue& cue, TimeUs now_us);
  /// The bounds alarm from the haptic policy's geofence check, raised or cleared on each change.
  void follow_bounds(const BoundsCheck& bounds, TimeUs now_us);
  /// A simulator event: broadcast and recorded; a collision also raises the collision alarm.
  void on_sim_event(const sim::SimEvent& e);
  void raise_alarm(const std::string& code, const std::string& message, TimeUs now_us);
  void clear_alarm(const std::string& code, TimeUs now_us);
  /// The uav_signing alarm from the link's signing counters (app/engine_signing.cpp).
  void signing_tick(TimeUs now_us);
  void broadcast_event(const std::string& kind, nlohmann::json fields, TimeUs now_us);
  void schedule(asio::steady_timer& timer, std::chrono::microseconds period, void (Engine::*fn)());
  std::int64_t t_ms(TimeUs now_us) const { return (now_us - start_us_) / 1000; }
  std::unique_ptr<uav::UavLink> make_uav_link();
  void start_sim_glove();
  void load_profile();
  /// The operator's paired glove (app/glove_pairing.hpp), if any: the gate, the obeyed id.
  void load_pairing();
  /// Saves where the authenticated stream may resume (a new boot, shutdown).
  void save_pairing_mark();
  /// A datagram the gate refused: counted, the glove_auth alarm.
  void refuse_glove(RejectReason reason, TimeUs now_us);
  /// The boot counter the in-process virtual glove signs with: Unix seconds, past the resume mark.
  static std::uint32_t sim_glove_boot(const std::optional<ReplayMark>& resume);
  /// The session row for a session starting now (SessionLifecycle::Describe).
  storage::SessionInfo session_info(TimeUs now_us) const;
  /// Records an operator request as a session input and applies it (the one path replay takes).
  void operator_input(const nlohmann::json& request, TimeUs now_us);

  // Faults (app/engine_safety.cpp).
  /// On the control tick: glove_intruder expiry, control_mode_lost (the vehicle left OFFBOARD/GUIDED).
  void safety_tick(TimeUs now_us);
  bool vehicle_flying() const;  ///< armed, or not on the ground
  /// SIGTERM/SIGINT: announce, hold (zero velocity) for a moment, then stop(); a second signal stops at once.
  void shutdown(int signal);
  /// The command as sent: a hold once shutting down.
  FlightCommand outgoing(const FlightCommand& c) const;

  ServeOptions options_;
  asio::io_context io_;
  asio::signal_set signals_;
  asio::steady_timer control_timer_;
  asio::steady_timer state_timer_;
  FrameDecoder decoder_;
  RejectCounters rejects_;
  SessionCore core_;
  CalibrationWizard wizard_;
  std::unique_ptr<glove::GloveSocket> glove_socket_;
  std::unique_ptr<glove::VirtualGlove> sim_glove_;
  std::unique_ptr<uav::UavLink> uav_;
  std::unique_ptr<api::WsHub> ws_;
  std::unique_ptr<storage::Recorder> recorder_;
  std::unique_ptr<ProfileIo> profiles_;
  SessionLifecycle sessions_;
  api::AccessPolicy access_;
  std::uint16_t http_port_ = 0;
  const api::HttpServer* http_ = nullptr;
  TimeUs start_us_ = 0;

  // The obeyed glove (and the others heard), and what its stream gave.
  GloveGate gate_;                       ///< glove frame authentication (none without a pairing)
  std::optional<GlovePairing> pairing_;  ///< the operator's paired glove
  std::string pairing_path_;             ///< where it is kept
  GloveRoster roster_;
  std::optional<asio::ip::udp::endpoint> glove_endpoint_;  ///< where haptic datagrams go
  asio::ip::udp::endpoint last_from_;                      ///< the latest datagram's sender
  GloveAddress last_from_text_;                            ///< ... as the roster's text
  GloveStreamStats stream_;
  TimeUs last_estimate_us_ = 0;

  // Latest outputs.
  FlightCommand last_command_;
  HapticCue haptic_;
  TimeUs haptic_sent_us_ = 0;
  BoundsCheck bounds_;                           ///< the UAV against the geofence, as last checked
  BoundsState bounds_alarm_ = BoundsState::off;  ///< what the bounds alarm says now
  nlohmann::json world_;                         ///< world_json of the simulator's world, read once at start
  TimeUs collision_us_ = 0;                      ///< the collision alarm's raise (0: not up)
  std::uint32_t haptic_seq_ = 0;
  AlarmRegistry alarms_;
  std::deque<api::AutopilotMessage> autopilot_messages_;  ///< the last kAutopilotMessages
  LatencyStats pipeline_latency_;
  LatencyStats glove_to_setpoint_;
  bool stale_action_taken_ = false;

  // MAVLink signing (app/engine_signing.cpp): rejected frames seen, when last, when last checked.
  std::uint64_t signing_rejected_seen_ = 0;
  TimeUs signing_rejected_us_ = 0;
  TimeUs signing_checked_us_ = 0;

  // Faults (app/engine_safety.cpp).
  std::string control_mode_;  ///< OFFBOARD / GUIDED once seen in this flight
  bool shutting_down_ = false;
  asio::steady_timer shutdown_timer_{io_};

  std::unique_ptr<rospub::GlovePublisher> ros_publish_;  ///< --ros-publish, else null
};

}  // namespace g2u::app
