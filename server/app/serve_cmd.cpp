// g2u serve: the console (event loop, glove and UAV links, recording, HTTP API and dashboard).
#include <cstdio>
#include <filesystem>
#include <random>

#include "api/access_policy.hpp"
#include "api/http_server.hpp"
#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/dashboard_url.hpp"
#include "app/engine.hpp"
#include "app/files.hpp"
#include "app/routes.hpp"
#include "app/session_routes.hpp"
#include "app/web_files.hpp"

namespace g2u::app {

namespace {

constexpr const char* kUsage = R"(usage: g2u serve [OPTIONS]

Runs the operator console: receives the glove, flies the UAV, records every session, serves the
dashboard and the API (docs/api.md).

options:
  --http HOST:PORT      dashboard and REST API (default 127.0.0.1:8080; PORT 0 = any free port)
  --ws PORT             WebSocket port (default: the HTTP port + 1; any free port when HTTP is :0)
  --glove udp://HOST:PORT
                        where glove frames arrive (default udp://0.0.0.0:9750)
  --uav LINK            sim (default, the built-in simulator), mavlink:udp://[HOST]:PORT (listen),
                        mavlink:udpout://HOST:PORT, mavlink:serial:///dev/ttyUSB0:57600,
                        ros:driver (a ROS drone driver: cmd_vel, takeoff, land, odom; docs/ros.md),
                        ros:mavros (MAVROS: setpoint_velocity, state, cmd/arming, set_mode, ...)
  --ros-mavros-mode MODE
                        with ros:mavros: the mode set before arming (default OFFBOARD; GUIDED for
                        ArduPilot)
  --ros-publish         publish the glove, hand attitude, gestures, haptic level and the command
                        sent to the UAV as ROS topics (any --uav; docs/ros.md "--ros-publish")
  --ros-master URI      with ros:... or --ros-publish: the ROS master (default $ROS_MASTER_URI, else
                        http://localhost:11311); a missing master is a lost link, retried
  --ros-ns NS           with ros:... or --ros-publish: the node's namespace, e.g. /uav1 (topics resolve in it)
  --ros-remap FROM:=TO,...
                        with ros:... or --ros-publish: ROS name remappings, e.g. cmd_vel:=/tello/cmd_vel
  --mavlink-key FILE    sign every MAVLink frame sent and verify every frame received with the
                        key in FILE (64 hex digits, mode 600; docs/mavlink.md "Signing"); unsigned
                        or badly signed frames are then ignored and counted
  --mavlink-accept-unsigned
                        with --mavlink-key: pass unsigned frames on (counted) instead of ignoring
                        them, while a vehicle is being moved to signing
  --world NAME|FILE     simulator world (data/worlds/NAME.json; default empty)
  --sim-glove SCENARIO  also run the virtual glove with this scenario (g2u glove-sim --list)
  --sim-glove-seed N    its random seed (default 1)
  --config FILE         settings (docs/config.md); PUT /api/config saves back to it
  --db PATH             session database (default DATA_DIR/sessions.db)
  --no-record           do not record sessions
  --data-dir DIR        profiles and the default database (default $G2U_DATA_DIR, else
                        $XDG_DATA_HOME/g2u, else ~/.local/share/g2u)
  --operator NAME       whose profile to use: calibration and paired glove (default "default";
                        with a paired glove only its signed frames are obeyed: g2u glove pair)
  --token TOKEN         API token; required off loopback (generated and printed when absent)
  --web-root DIR        serve the dashboard from DIR instead of the built-in copy (development)
  --open                open the dashboard in the default browser (xdg-open) once listening

Stops cleanly on SIGINT or SIGTERM. Prints one line "g2u serve: listening http=... ws=... glove=..."
once every socket is open, then "g2u serve: dashboard URL" (with ?token= when there is a token)
and, when bound off loopback, "g2u serve: on this network: URL" for each address a phone or
tablet on the same network can use.
)";

std::string random_token() {
  std::random_device rd;
  const char* hex = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 32; ++i) t += hex[rd() % 16];
  return t;
}

void parse_ros_options(const Cli& cli, ServeOptions& o) {
  o.ros_publish = cli.flag("--ros-publish");
  const bool ros = o.uav.rfind("ros:", 0) == 0 || o.ros_publish;
  for (const char* name : {"--ros-master", "--ros-ns", "--ros-remap"}) {
    if (cli.get(name) && !ros)
      throw UsageError(std::string(name) + " needs --uav ros:PROFILE or --ros-publish");
  }
  o.ros.master_uri = cli.get_or("--ros-master", "");
  o.ros.ns = cli.get_or("--ros-ns", "");
  if (cli.get("--ros-mavros-mode") && o.uav != "ros:mavros")
    throw UsageError("--ros-mavros-mode needs --uav ros:mavros");
  o.ros.mavros_mode = cli.get_or("--ros-mavros-mode", "OFFBOARD");
  try {
    if (cli.get("--ros-remap")) o.ros.remap = uav::roslink::parse_remap(*cli.get("--ros-remap"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

ServeOptions parse_options(const Cli& cli, Config& config) {
  ServeOptions o;
  const HostPort http = parse_host_port(cli.get_or("--http", "127.0.0.1:8080"), "--http");
  o.http_host = http.host;
  o.http_port = http.port;
  if (cli.get("--ws")) o.ws_port = static_cast<std::uint16_t>(*cli.number("--ws", 0, 65535));
  std::string glove = cli.get_or("--glove", "udp://0.0.0.0:9750");
  if (glove.rfind("udp://", 0) != 0)
    throw UsageError("--glove: expected udp://HOST:PORT, got '" + glove + "'");
  const HostPort g = parse_host_port(glove.substr(6), "--glove");
  o.glove_host = g.host;
  o.glove_port = g.port;
  o.uav = cli.get_or("--uav", "sim");
  if (o.uav != "sim" && o.uav.rfind("mavlink:", 0) != 0 && o.uav.rfind("ros:", 0) != 0) {
    throw UsageError("--uav: expected sim, mavlink:... or ros:PROFILE, got '" + o.uav + "'");
  }
  parse_ros_options(cli, o);
  if (cli.get("--mavlink-key")) {
    if (o.uav.rfind("mavlink:", 0) != 0) throw UsageError("--mavlink-key needs --uav mavlink:...");
    o.mavlink_signing.key =
        uav::load_signing_key_file(*cli.get("--mavlink-key"));  // std::runtime_error: exit 1
    o.mavlink_signing.accept_unsigned = cli.flag("--mavlink-accept-unsigned");
  } else if (cli.flag("--mavlink-accept-unsigned")) {
    throw UsageError("--mavlink-accept-unsigned needs --mavlink-key FILE");
  }
  o.world = cli.get_or("--world", "empty");
  o.sim_glove = cli.get_or("--sim-glove", "");
  if (cli.get("--sim-glove-seed"))
    o.sim_glove_seed = static_cast<std::uint64_t>(*cli.number("--sim-glove-seed", 0, 1e15));
  o.data_dir = cli.get_or("--data-dir", default_data_dir());
  o.config_path = cli.get_or("--config", "");
  if (!o.config_path.empty() && std::filesystem::exists(o.config_path))
    config = load_config_file(o.config_path);
  if (cli.get("--operator")) config.operator_name = *cli.get("--operator");
  if (!cli.flag("--no-record")) o.db_path = cli.get_or("--db", o.data_dir + "/sessions.db");
  o.web_root = cli.get_or("--web-root", "");
  o.token = cli.get_or("--token", "");
  // The access policy's own rule (a dotted 127.x.y.z, localhost, ::1): "127.0.0.1.example" is not.
  const bool loopback = api::AccessPolicy::loopback_host(
      o.http_host.find(':') != std::string::npos ? "[" + o.http_host + "]" : o.http_host);
  if (!loopback && o.token.empty()) {
    o.token = random_token();
    std::printf(
        "g2u serve: bound off loopback: API token %s (send Authorization: Bearer TOKEN, or open "
        "http://HOST:%u/?token=TOKEN)\n",
        o.token.c_str(), o.http_port);
  }
  return o;
}

}  // namespace

int run_serve(const Args& args) {
  const Cli cli(args,
                {"--http", "--ws", "--glove", "--uav", "--world", "--sim-glove", "--sim-glove-seed",
                 "--config", "--db", "--data-dir", "--operator", "--token", "--web-root", "--mavlink-key",
                 "--ros-master", "--ros-ns", "--ros-remap", "--ros-mavros-mode"},
                {"--no-record", "--mavlink-accept-unsigned", "--ros-publish", "--open"});
  if (cli.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (!cli.positional().empty()) throw UsageError("unexpected argument '" + cli.positional().front() + "'");
  Config config = default_config();
  ServeOptions options = parse_options(cli, config);

  Engine engine(options, config);
  api::HttpServer::Options ho;
  ho.host = options.http_host;
  ho.port = options.http_port;
  ho.token = options.token;
  api::HttpServer http(ho);
  register_routes(http, engine);
  register_session_routes(http, engine);
  http.set_files(make_web_files(options.web_root));
  try {
    http.start();
    engine.attach_http(http);
    engine.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "g2u serve: %s\n", e.what());
    return kExitFailure;
  }
  std::printf("g2u serve: listening http=http://%s:%u ws=%u glove=udp://%s:%u uav=%s db=%s\n",
              options.http_host.c_str(), http.port(), engine.ws_port(), options.glove_host.c_str(),
              engine.glove_port(), options.uav.c_str(),
              options.db_path.empty() ? "(not recording)" : options.db_path.c_str());
  const std::string url = dashboard_url(options.http_host, http.port(), options.token);
  std::printf("g2u serve: dashboard %s\n", url.c_str());
  for (const std::string& u : network_urls(options.http_host, http.port(), options.token, lan_addresses()))
    std::printf("g2u serve: on this network: %s\n", u.c_str());
  if (cli.flag("--open")) {
    const std::string why = open_in_browser(url);
    if (!why.empty()) std::printf("g2u serve: --open: %s: open %s yourself\n", why.c_str(), url.c_str());
  }
  std::fflush(stdout);
  const int code = engine.run();
  http.stop();
  std::printf("g2u serve: stopped\n");
  return code;
}

}  // namespace g2u::app
