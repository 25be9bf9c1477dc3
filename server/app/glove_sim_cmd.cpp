// g2u glove-sim: the virtual glove as its own process (firmware core + synthetic IMUs + UDP).
#include <asio.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/files.hpp"
#include "g2u_fw/frame_signer.hpp"
#include "glove/scenario.hpp"
#include "glove/virtual_glove.hpp"

namespace g2u::app {
namespace {

const char* kUsage =
    "usage: g2u glove-sim --to HOST:PORT [--scenario NAME|FILE] [options]\n"
    "       g2u glove-sim --list\n\n"
    "Streams glove protocol v1 frames (synthetic GY-91 IMUs through the glove firmware core) to the\n"
    "console over UDP and plays the haptic commands it receives (shown on stdout).\n\n"
    "  --to HOST:PORT       console address (required)\n"
    "  --scenario NAME|FILE scenario from the scenario directory, or a .json path (default still)\n"
    "  --script FILE        hand-pose timeline (scenario format) replacing the scenario's keyframes\n"
    "  --rate HZ            frame rate, (0, 2000] (default 200)\n"
    "  --seed N             sensor-error and tremor seed; same seed -> same bytes (default 1)\n"
    "  --duration S         stop after S seconds (default: the scenario's length, or forever when it\n"
    "                       loops; 0 = forever)\n"
    "  --loss P             drop each frame with probability P in [0, 1)\n"
    "  --duplicate P        send a frame twice with probability P\n"
    "  --reorder P          hold a frame back behind the next one with probability P\n"
    "  --jitter-ms J        delay each datagram by uniform [0, J] ms (may reorder)\n"
    "  --burst-ms MS        bursty loss (Gilbert-Elliott): mean burst length, ms (>= one frame)\n"
    "  --burst-every S      mean time from one burst's start to the next, s (with --burst-ms)\n"
    "  --jitter-profile P   none (default) or wifi: 1-4 ms latency, short holds (1/s, 10-45 ms) and\n"
    "                       delay spikes (0.2/s, 50-150 ms) after which the held frames arrive\n"
    "                       together, in order (docs/virtual-glove.md)\n"
    "  --fingers LIST       finger IMUs fitted, e.g. thumb,index,middle (default) or none\n"
    "  --glove-id ID        glove id (default G2U-SIM)\n"
    "  --key HEX            sign every frame with this glove key (64 hex digits, docs/protocol.md\n"
    "                       \"Authenticated frames\"); visible to other users in the process list:\n"
    "                       prefer --key-file\n"
    "  --key-file FILE      the key from a file of mode 0600 (g2u glove pair --key-out FILE)\n"
    "  --boot N             boot counter of signed frames, uint32 (default: Unix time in seconds,\n"
    "                       which grows from one run to the next like the glove's NVS counter)\n"
    "  --log FILE           also append haptic events to FILE (\"t_us event\" lines)\n"
    "  --scenario-dir DIR   where NAMEs are looked up (default the source tree's data/scenarios)\n"
    "  --list               list the scenarios with a one-line description\n";

struct Options {
  std::string host;
  std::uint16_t port = 0;
  std::string scenario = "still";
  std::string script;
  std::string dir = glove::default_scenario_dir();
  std::string log_path;
  std::string glove_id = "G2U-SIM";
  double rate_hz = 200.0;
  std::uint64_t seed = 1;
  double duration_s = -1.0;  // -1: scenario default
  glove::Impairments net;
  std::uint8_t layout = 0x0F;
  std::string key_hex;  // empty: unsigned frames
  std::optional<std::uint32_t> boot;
  bool list = false;
  bool help = false;
};

/// Thrown for a bad command line; the message is shown with the usage hint.
struct UsageError {
  std::string message;
};

double parse_number(const std::string& opt, const std::string& v, double lo, double hi,
                    bool hi_open = false) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || end == nullptr || *end != '\0' || errno != 0 || !(x >= lo) || x > hi ||
      (hi_open && x >= hi)) {
    throw UsageError{opt + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     (hi_open ? ")" : "]") + ", got '" + v + "'"};
  }
  return x;
}

std::uint8_t parse_fingers(const std::string& v) {
  std::uint8_t mask = 0x01;
  if (v == "none") return mask;
  std::size_t pos = 0;
  while (pos <= v.size()) {
    const std::size_t comma = v.find(',', pos);
    const std::string name = v.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    int slot = -1;
    for (int i = 1; i < kImuCount; ++i) {
      if (name == kImuNames[static_cast<std::size_t>(i)]) slot = i;
    }
    if (slot < 0) {
      throw UsageError{"--fingers: unknown finger '" + name +
                       "' (thumb, index, middle, ring, little, or none)"};
    }
    mask = static_cast<std::uint8_t>(mask | (1u << slot));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return mask;
}

glove::JitterProfile parse_profile(const std::string& v) {
  if (v == "none") return glove::JitterProfile::none;
  if (v == "wifi") return glove::JitterProfile::wifi;
  throw UsageError{"--jitter-profile: expected none or wifi, got '" + v + "'"};
}

void parse_target(const std::string& v, Options& o) {
  const std::size_t colon = v.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= v.size()) {
    throw UsageError{"--to: expected HOST:PORT, got '" + v + "'"};
  }
  o.host = v.substr(0, colon);
  o.port = static_cast<std::uint16_t>(parse_number("--to port", v.substr(colon + 1), 1, 65535));
  if (o.port != std::strtod(v.substr(colon + 1).c_str(), nullptr)) throw UsageError{"--to: bad port"};
}

Options parse(const Args& args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + ": missing value"};
      return args[++i];
    };
    if (a == "--help" || a == "-h")
      o.help = true;
    else if (a == "--list")
      o.list = true;
    else if (a == "--to")
      parse_target(value(), o);
    else if (a == "--scenario")
      o.scenario = value();
    else if (a == "--script")
      o.script = value();
    else if (a == "--scenario-dir")
      o.dir = value();
    else if (a == "--log")
      o.log_path = value();
    else if (a == "--glove-id")
      o.glove_id = value();
    else if (a == "--rate")
      o.rate_hz = parse_number(a, value(), 0.1, 2000.0);
    else if (a == "--seed")
      o.seed = static_cast<std::uint64_t>(parse_number(a, value(), 0, 9007199254740992.0));
    else if (a == "--duration")
      o.duration_s = parse_number(a, value(), 0.0, 1e7);
    else if (a == "--loss")
      o.net.loss = parse_number(a, value(), 0.0, 1.0, true);
    else if (a == "--duplicate")
      o.net.duplicate = parse_number(a, value(), 0.0, 1.0);
    else if (a == "--reorder")
      o.net.reorder = parse_number(a, value(), 0.0, 1.0);
    else if (a == "--jitter-ms")
      o.net.jitter_ms = parse_number(a, value(), 0.0, 10000.0);
    else if (a == "--burst-ms")
      o.net.burst_ms = parse_number(a, value(), 0.0, 60000.0);
    else if (a == "--burst-every")
      o.net.burst_every_s = parse_number(a, value(), 0.0, 86400.0);
    else if (a == "--jitter-profile")
      o.net.jitter_profile = parse_profile(value());
    else if (a == "--fingers")
      o.layout = parse_fingers(value());
    else if (a == "--key" || a == "--key-file") {
      if (!o.key_hex.empty()) throw UsageError{"give the key once (--key or --key-file)"};
      if (a == "--key") {
        o.key_hex = value();
      } else {
        const std::string& path = value();
        const auto text = read_secret_file(path);  // throws when others may read it
        if (!text) throw UsageError{"--key-file: " + path + " does not exist"};
        o.key_hex = text->substr(0, text->find_last_not_of(" \t\r\n") + 1);
      }
      fw::GloveKey k;
      if (!fw::parse_glove_key(o.key_hex.c_str(), &k)) throw UsageError{a + ": the key is not 64 hex digits"};
    } else if (a == "--boot")
      o.boot = static_cast<std::uint32_t>(parse_number(a, value(), 0, 4294967295.0));
    else
      throw UsageError{"unknown option '" + a + "'"};
  }
  if (!o.help && !o.list && o.host.empty()) throw UsageError{"--to HOST:PORT is required"};
  if (!o.help && !o.list) {
    const std::string why = glove::validate(o.net, o.rate_hz);
    if (!why.empty()) throw UsageError{why};
  }
  return o;
}

int list(const Options& o) {
  const auto all = glove::list_scenarios(o.dir);
  if (all.empty()) {
    std::fprintf(stderr, "g2u glove-sim: no scenarios in %s\n", o.dir.c_str());
    return kExitFailure;
  }
  for (const auto& s : all) std::printf("%-16s %s\n", s.name.c_str(), s.description.c_str());
  return kExitOk;
}

std::string layout_names(std::uint8_t mask) {
  std::string s;
  for (int i = 0; i < kImuCount; ++i) {
    if (((mask >> i) & 1u) == 0) continue;
    if (!s.empty()) s += ',';
    s += kImuNames[static_cast<std::size_t>(i)];
  }
  return s;
}

int run(const Options& o) {
  glove::ScenarioSpec spec = glove::load_scenario_file(glove::resolve_scenario(o.scenario, o.dir));
  auto scenario = std::make_shared<glove::Scenario>(spec, o.seed);
  if (!o.script.empty()) {
    const glove::ScenarioSpec script = glove::load_scenario_file(o.script);
    scenario->set_keyframes(script.keyframes, script.duration_s);
  }
  glove::VirtualGloveParams p;
  p.model.glove_id = o.glove_id;
  p.model.rate_hz = o.rate_hz;
  p.model.seed = o.seed;
  p.model.layout_mask = o.layout;
  if (!o.key_hex.empty()) {
    p.model.sign = fw::parse_glove_key(o.key_hex.c_str(), &p.model.key);
    p.model.boot = o.boot
                       ? *o.boot
                       : static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                                        std::chrono::system_clock::now().time_since_epoch())
                                                        .count());
  }
  p.host = o.host;
  p.port = o.port;
  p.net = o.net;
  p.duration_s = o.duration_s >= 0.0 ? o.duration_s : scenario->duration_s();
  std::FILE* log = nullptr;
  if (!o.log_path.empty()) {
    log = std::fopen(o.log_path.c_str(), "a");
    if (log == nullptr) {
      std::fprintf(stderr, "g2u glove-sim: cannot open log %s\n", o.log_path.c_str());
      return kExitFailure;
    }
    p.log = log;
  }
  asio::io_context io;
  glove::VirtualGlove glove(io, p, glove::imu_params_for(scenario->spec(), o.layout), scenario);
  glove.start();  // throws on an unresolvable address
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const asio::error_code& ec, int) {
    if (!ec) glove.stop();
  });
  glove.set_on_finished([&] { signals.cancel(); });
  char duration[32] = "forever";
  if (p.duration_s > 0.0) std::snprintf(duration, sizeof duration, "%g s", p.duration_s);
  char auth[40] = "off";
  if (p.model.sign) std::snprintf(auth, sizeof auth, "signed boot=%u", static_cast<unsigned>(p.model.boot));
  std::printf(
      "glove-sim: %s -> %s:%u scenario=%s imus=%s rate=%g Hz seed=%llu duration=%s jitter=%s auth=%s\n",
      o.glove_id.c_str(), o.host.c_str(), static_cast<unsigned>(o.port), spec.name.c_str(),
      layout_names(o.layout).c_str(), o.rate_hz, static_cast<unsigned long long>(o.seed), duration,
      glove::to_string(o.net.jitter_profile), auth);
  std::fflush(stdout);
  io.run();
  const glove::VirtualGloveStats& s = glove.stats();
  const auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
  std::printf(
      "glove-sim: done frames=%llu datagrams=%llu lost=%llu duplicated=%llu reordered=%llu "
      "skipped=%llu send_errors=%llu haptic_rx=%llu haptic_bad=%llu bursts=%llu burst_lost=%llu "
      "spikes=%llu short_holds=%llu held=%llu\n",
      u(s.frames), u(s.datagrams), u(s.lost), u(s.duplicated), u(s.reordered), u(s.skipped), u(s.send_errors),
      u(s.haptic_rx), u(s.haptic_bad), u(s.bursts), u(s.burst_lost), u(s.spikes), u(s.short_holds),
      u(s.held));
  std::fflush(stdout);
  if (log != nullptr) std::fclose(log);
  if (!glove.error().empty()) {
    std::fprintf(stderr, "g2u glove-sim: error: %s\n", glove.error().c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int run_glove_sim(const Args& args) {
  Options o;
  try {
    o = parse(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "g2u glove-sim: %s\n(g2u glove-sim --help for the options)\n", e.message.c_str());
    return kExitUsage;
  }
  if (o.help) {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  try {
    return o.list ? list(o) : run(o);
  } catch (const glove::ScenarioError& e) {
    std::fprintf(stderr, "g2u glove-sim: %s\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "g2u glove-sim: error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace g2u::app
