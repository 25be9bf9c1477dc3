// g2u drone-sim: the simulated multicopter behind a PX4-like or ArduCopter-like autopilot facade,
// speaking MAVLink v2 over UDP or a serial port (uav/serial_transport.hpp, shared with the console).
#include <asio.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/worlds.hpp"
#include "common/clock.hpp"
#include "uav/drone_sim.hpp"
#include "uav/mavlink_link.hpp"
#include "uav/serial_transport.hpp"
#include "uav/sim/world.hpp"

namespace g2u::app {
namespace {

const char* kUsage =
    "usage: g2u drone-sim --mavlink udp://[HOST]:PORT|udpout://HOST:PORT|serial://DEVICE[:BAUD] [options]\n\n"
    "A simulated quadrotor behind a PX4-like or ArduCopter-like autopilot (sysid 1, compid 1) speaking\n"
    "MAVLink v2, for testing `g2u serve --uav mavlink:...` like PX4 or ArduCopter SITL. State changes\n"
    "(armed, mode, landed, gripper, acks, STATUSTEXT) are printed on stdout.\n\n"
    "  --mavlink URL    udp://[HOST]:PORT listens (port 0: any free port) and replies to the last sender;\n"
    "                   udpout://HOST:PORT sends to the ground station (e.g. g2u serve --uav\n"
    "                   mavlink:udp://:14540 with --mavlink udpout://127.0.0.1:14540);\n"
    "                   serial://DEVICE[:BAUD] a serial port, raw 8N1 (default 57600 baud), reopened\n"
    "                   with back-off when lost (e.g. one end of a socat pty pair, the console on the "
    "other)\n"
    "  --world NAME|FILE simulator world from data/worlds, or a .json path (default empty)\n"
    "  --sysid N        MAVLink system id, 1..254 (default 1)\n"
    "  --rate HZ        ATTITUDE and LOCAL_POSITION_NED rate until SET_MESSAGE_INTERVAL, (0, 1000]\n"
    "                   (default 50)\n"
    "  --home-amsl M    home altitude above mean sea level, m (default 34)\n"
    "  --autopilot px4|ardupilot\n"
    "                   the autopilot to behave like: PX4 (MAV_AUTOPILOT_PX4, OFFBOARD, takeoff\n"
    "                   altitude AMSL) or ArduCopter (MAV_AUTOPILOT_ARDUPILOTMEGA, GUIDED, takeoff\n"
    "                   altitude above home, EKF_STATUS_REPORT) (default px4)\n"
    "  --ready-after S  seconds after start before arming is possible (PX4: preflight checks\n"
    "                   failing; ArduCopter: no EKF position, no home, no GPS fix), [0, 600]\n"
    "                   (default 0 for px4, 8 for ardupilot)\n"
    "  --gripper yes|no whether a gripper is configured (DO_GRIPPER) (default yes for px4, no for\n"
    "                   ardupilot, as SITL)\n"
    "  --loss P         drop each datagram (serial: each frame), in and out, with probability P in\n"
    "                   [0, 1) (default 0)\n"
    "  --seed N         seed of the loss draws (default 1)\n"
    "  --mavlink-key FILE\n"
    "                   sign every frame sent and verify every frame received with the key in FILE\n"
    "                   (64 hex digits, mode 600; docs/mavlink.md \"Signing\"); unsigned or badly\n"
    "                   signed frames are ignored and counted (summary line)\n"
    "  --mavlink-accept-unsigned\n"
    "                   with --mavlink-key: obey unsigned frames too (counted)\n";

/// SplitMix64: a seeded, platform-independent loss draw.
class LossDraw {
 public:
  LossDraw(double p, std::uint64_t seed) : p_(p), s_(seed) {}
  bool drop() {
    if (p_ <= 0.0) return false;
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53 < p_;
  }

 private:
  double p_;
  std::uint64_t s_;
};

class DroneSimShell {
 public:
  DroneSimShell(asio::io_context& io, uav::DroneSim sim, uav::MavlinkEndpoint ep, LossDraw loss,
                const uav::MavlinkSigningOptions& signing)
      : io_(io),
        sim_(std::move(sim)),
        ep_(std::move(ep)),
        loss_(loss),
        socket_(io),
        timer_(io),
        signals_(io, SIGINT, SIGTERM) {
    if (signing.key) {
      mavlink::SigningParams sp;
      sp.unsigned_policy =
          signing.accept_unsigned ? mavlink::UnsignedPolicy::accept : mavlink::UnsignedPolicy::reject;
      signing_.emplace(*signing.key, sp);
    }
  }

  void start() {
    signals_.async_wait([this](std::error_code e, int) {
      if (!e) stop();
    });
    wait_pilot();
    if (ep_.kind == uav::MavlinkEndpoint::Kind::serial) {
      start_serial();
    } else {
      start_udp();
      read();
    }
    tick();
  }

  void stop() {
    std::error_code ec;
    stopped_ = true;
    timer_.cancel();
    socket_.close(ec);
    if (serial_) serial_->stop();
    signals_.cancel();
    pilot_signal_.cancel();
  }

  void print_summary() const {
    const auto& c = sim_.counters();
    const auto& pc = serial_    ? stream_parser_.counters()
                     : signing_ ? udp_parser_.counters()
                                : sim_.parser().counters();
    std::printf(
        "drone-sim: done datagrams_in=%llu frames_in=%llu gcs_heartbeats=%llu commands=%llu setpoints=%llu "
        "setpoints_rejected=%llu frames_out=%llu bad_crc=%llu dropped_in=%llu dropped_out=%llu",
        static_cast<unsigned long long>(c.datagrams_in), static_cast<unsigned long long>(c.frames_in),
        static_cast<unsigned long long>(c.gcs_heartbeats), static_cast<unsigned long long>(c.commands),
        static_cast<unsigned long long>(c.setpoints), static_cast<unsigned long long>(c.setpoints_rejected),
        static_cast<unsigned long long>(c.frames_out), static_cast<unsigned long long>(pc.bad_crc),
        static_cast<unsigned long long>(dropped_in_), static_cast<unsigned long long>(dropped_out_));
    if (signing_) {
      const mavlink::SigningCounters& g = signing_->counters();
      std::printf(
          " signed_ok=%llu unsigned_accepted=%llu unsigned_rejected=%llu bad_signature=%llu "
          "old_timestamp=%llu",
          static_cast<unsigned long long>(g.signed_ok), static_cast<unsigned long long>(g.unsigned_accepted),
          static_cast<unsigned long long>(g.unsigned_rejected),
          static_cast<unsigned long long>(g.bad_signature), static_cast<unsigned long long>(g.old_timestamp));
    }
    if (serial_) {
      const uav::SerialCounters& sc = serial_->counters();
      std::printf(
          " serial_bytes_in=%llu serial_bytes_out=%llu queue_dropped=%llu closed_dropped=%llu losses=%llu",
          static_cast<unsigned long long>(sc.bytes_in), static_cast<unsigned long long>(sc.bytes_out),
          static_cast<unsigned long long>(sc.dropped_full),
          static_cast<unsigned long long>(sc.dropped_closed), static_cast<unsigned long long>(sc.losses));
    }
    std::printf("\n");
    std::fflush(stdout);
  }

 private:
  const char* autopilot_name() const { return sim_.px4() ? "PX4" : "ArduPilot"; }
  /// The ready line's end: " signing=required" / " signing=accept-unsigned", nothing without a key.
  const char* signing_word() const {
    if (!signing_) return "";
    return signing_->params().unsigned_policy == mavlink::UnsignedPolicy::accept ? " signing=accept-unsigned"
                                                                                 : " signing=required";
  }

  /// A received frame through the signature check; true when it may go to DroneSim. The first frame
  /// ignored for each reason is printed (then only counted, in the summary).
  bool verified(const mavlink::Frame& f) {
    if (!signing_) return true;
    const mavlink::SignatureVerdict v = signing_->check(f, uav::signing_now());
    if (mavlink::accepted(v)) return true;
    const auto reason = static_cast<std::size_t>(v);
    if (!reported_[reason]) {
      reported_[reason] = true;
      std::printf("drone-sim: ignoring %s frame from sysid %u compid %u msgid %u (further ones counted)\n",
                  mavlink::to_string(v), static_cast<unsigned>(f.sysid), static_cast<unsigned>(f.compid),
                  static_cast<unsigned>(f.msgid));
      std::fflush(stdout);
    }
    return false;
  }

  void start_serial() {
    serial_ = std::make_unique<uav::SerialTransport>(io_, ep_.device, ep_.baud);
    serial_->start([this](std::span<const std::uint8_t> bytes) { on_serial_bytes(bytes); },
                   [this](bool open) {
                     std::printf("drone-sim: %s %s\n", open ? "reopened" : "lost", serial_->status().c_str());
                     std::fflush(stdout);
                   });
    std::printf("drone-sim: serial %s at %u baud sysid=%u autopilot=%s%s\n", ep_.device.c_str(), ep_.baud,
                static_cast<unsigned>(sim_.params().sysid), autopilot_name(), signing_word());
    std::fflush(stdout);
  }

  // A byte stream (any chunking): each whole frame goes to DroneSim as its own datagram.
  void on_serial_bytes(std::span<const std::uint8_t> bytes) {
    if (stopped_) return;
    uav::DroneSimOutput out;
    for (const mavlink::Frame& f : stream_parser_.feed(bytes)) {
      if (loss_.drop()) {
        ++dropped_in_;
        continue;
      }
      if (!verified(f)) continue;
      sim_.on_datagram(mavlink::wire_bytes(f), monotonic_now_us(), out);  // as it was on the wire
    }
    flush(out);
  }

  void start_udp() {
    std::error_code ec;
    socket_.open(asio::ip::udp::v4(), ec);
    if (ep_.kind == uav::MavlinkEndpoint::Kind::udp_listen) {
      const auto addr = asio::ip::make_address(ep_.host, ec);
      if (ec) throw std::runtime_error("bad listen address '" + ep_.host + "'");
      socket_.bind({addr, ep_.port}, ec);
      if (ec)
        throw std::runtime_error("cannot listen on udp://" + ep_.host + ":" + std::to_string(ep_.port) +
                                 ": " + ec.message());
      std::printf("drone-sim: listening udp://%s:%u sysid=%u autopilot=%s%s\n", ep_.host.c_str(),
                  static_cast<unsigned>(socket_.local_endpoint().port()),
                  static_cast<unsigned>(sim_.params().sysid), autopilot_name(), signing_word());
    } else {
      asio::ip::udp::resolver resolver(io_);
      const auto results = resolver.resolve(asio::ip::udp::v4(), ep_.host, std::to_string(ep_.port), ec);
      if (ec || results.empty())
        throw std::runtime_error("cannot resolve '" + ep_.host + "': " + ec.message());
      peer_ = *results.begin();
      socket_.bind({asio::ip::address_v4::any(), 0}, ec);
      if (ec) throw std::runtime_error("cannot open a UDP socket: " + ec.message());
      std::printf("drone-sim: sending udpout://%s:%u from port %u sysid=%u autopilot=%s%s\n",
                  ep_.host.c_str(), static_cast<unsigned>(ep_.port),
                  static_cast<unsigned>(socket_.local_endpoint().port()),
                  static_cast<unsigned>(sim_.params().sysid), autopilot_name(), signing_word());
    }
    std::fflush(stdout);
  }

  void read() {
    socket_.async_receive_from(asio::buffer(rx_), from_, [this](std::error_code ec, std::size_t n) {
      if (stopped_ || ec == asio::error::operation_aborted) return;
      if (!ec) {
        if (loss_.drop()) {
          ++dropped_in_;
        } else if (signing_) {
          // Each frame verified on its own; replies go only to a sender whose frames verified.
          uav::DroneSimOutput out;
          bool any = false;
          for (const mavlink::Frame& f :
               udp_parser_.feed_datagram(std::span<const std::uint8_t>(rx_.data(), n))) {
            if (!verified(f)) continue;
            any = true;
            sim_.on_datagram(mavlink::wire_bytes(f), monotonic_now_us(), out);
          }
          if (any && ep_.kind == uav::MavlinkEndpoint::Kind::udp_listen) peer_ = from_;
          flush(out);
        } else {
          if (ep_.kind == uav::MavlinkEndpoint::Kind::udp_listen) peer_ = from_;
          uav::DroneSimOutput out;
          sim_.on_datagram(std::span<const std::uint8_t>(rx_.data(), n), monotonic_now_us(), out);
          flush(out);
        }
      }
      read();
    });
  }

  // SIGUSR1: a pilot's RC mode switch (PX4 POSCTL, ArduCopter LOITER), as on a real vehicle.
  void wait_pilot() {
    pilot_signal_.async_wait([this](std::error_code e, int) {
      if (e || stopped_) return;
      uav::DroneSimOutput out;
      sim_.pilot_takeover(monotonic_now_us(), out);
      flush(out);
      wait_pilot();
    });
  }

  void tick() {
    if (stopped_) return;
    uav::DroneSimOutput out;
    sim_.poll(monotonic_now_us(), out);
    flush(out);
    const TimeUs wait = std::clamp<TimeUs>(sim_.next_deadline_us() - monotonic_now_us(), 0, 20'000);
    timer_.expires_after(std::chrono::microseconds(wait));
    timer_.async_wait([this](std::error_code ec) {
      if (!ec) tick();
    });
  }

  void flush(uav::DroneSimOutput& out) {
    const std::uint64_t sign_ts = signing_ && !out.frames.empty() ? uav::signing_now() : 0;
    for (auto& f : out.frames) {
      if (!serial_ && !peer_) continue;  // listening and nobody has spoken yet
      if (signing_) signing_->sign(f, sign_ts);
      if (loss_.drop()) {
        ++dropped_out_;
        continue;
      }
      if (serial_) {
        serial_->send(f);  // queued, never blocks; dropped and counted when full or closed
        continue;
      }
      std::error_code ec;
      socket_.send_to(asio::buffer(f), *peer_, 0, ec);  // loopback/LAN: never blocks for long
    }
    for (const auto& n : out.notes) std::printf("drone-sim: %s\n", n.text.c_str());
    if (!out.notes.empty()) std::fflush(stdout);
  }

  asio::io_context& io_;
  uav::DroneSim sim_;
  uav::MavlinkEndpoint ep_;
  LossDraw loss_;
  asio::ip::udp::socket socket_;
  std::unique_ptr<uav::SerialTransport> serial_;  ///< serial:// only
  mavlink::Parser stream_parser_;                 ///< serial bytes -> frames
  mavlink::Parser udp_parser_;                    ///< datagrams -> frames, with signing only
  std::optional<mavlink::Signing> signing_;       ///< --mavlink-key only
  std::array<bool, 5> reported_{};                ///< a SignatureVerdict's first rejection printed
  asio::steady_timer timer_;
  asio::signal_set signals_;
  asio::signal_set pilot_signal_{io_, SIGUSR1};
  std::optional<asio::ip::udp::endpoint> peer_;
  asio::ip::udp::endpoint from_;
  std::array<std::uint8_t, 2048> rx_{};
  std::uint64_t dropped_in_ = 0, dropped_out_ = 0;
  bool stopped_ = false;
};

uav::MavlinkEndpoint parse_endpoint(const std::string& url) {
  uav::MavlinkEndpoint ep;
  try {
    ep = uav::parse_connection(url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--mavlink: ") + e.what());
  }
  return ep;
}

/// --NAME yes|no, or fallback when absent.
bool yes_no(const Cli& cli, const std::string& name, bool fallback) {
  const auto v = cli.get(name);
  if (!v) return fallback;
  if (*v == "yes") return true;
  if (*v == "no") return false;
  throw UsageError(name + ": expected yes or no, got '" + *v + "'");
}

}  // namespace

int run_drone_sim(const Args& args) {
  const Cli cli(args,
                {"--mavlink", "--world", "--sysid", "--rate", "--loss", "--seed", "--home-amsl",
                 "--autopilot", "--ready-after", "--gripper", "--mavlink-key"},
                {"--mavlink-accept-unsigned"});
  if (cli.help()) {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  if (!cli.positional().empty()) throw UsageError("unexpected argument '" + cli.positional().front() + "'");
  const auto url = cli.get("--mavlink");
  if (!url)
    throw UsageError("--mavlink udp://[HOST]:PORT, udpout://HOST:PORT or serial://DEVICE[:BAUD] is required");
  uav::MavlinkEndpoint ep;
  const std::string& text = *url;
  // Port 0 (any free port) is allowed for listening; parse_connection refuses it, so map it here.
  const bool any_port =
      text.size() > 2 && text.compare(text.size() - 2, 2, ":0") == 0 && text.rfind("udp://", 0) == 0;
  ep = parse_endpoint(any_port ? text.substr(0, text.size() - 1) + "1" : text);
  if (any_port) ep.port = 0;

  uav::DroneSimParams p;
  const double sysid = cli.number("--sysid", 1, 254).value_or(1);
  if (std::floor(sysid) != sysid) throw UsageError("--sysid: expected an integer 1..254");
  p.sysid = static_cast<std::uint8_t>(sysid);
  const double rate = cli.number("--rate", 0.0, 1000.0).value_or(50.0);
  if (!(rate > 0.0)) throw UsageError("--rate: expected a rate in (0, 1000] Hz");
  p.telemetry_rate_hz = rate;
  p.home_amsl_m = cli.number("--home-amsl", -500.0, 9000.0).value_or(34.0);
  const double loss = cli.number("--loss", 0.0, 1.0).value_or(0.0);
  if (loss >= 1.0) throw UsageError("--loss: expected a probability in [0, 1)");
  const auto seed = static_cast<std::uint64_t>(cli.number("--seed", 0, 9007199254740992.0).value_or(1));
  const std::string autopilot = cli.get_or("--autopilot", "px4");
  if (autopilot != "px4" && autopilot != "ardupilot") {
    throw UsageError("--autopilot: expected px4 or ardupilot, got '" + autopilot + "'");
  }
  const bool px4 = autopilot == "px4";
  const double ready_after = cli.number("--ready-after", 0.0, 600.0).value_or(px4 ? 0.0 : 8.0);
  const bool gripper = yes_no(cli, "--gripper", px4);
  uav::MavlinkSigningOptions signing;
  if (cli.get("--mavlink-key")) {
    signing.key = uav::load_signing_key_file(*cli.get("--mavlink-key"));  // std::runtime_error: exit 1
    signing.accept_unsigned = cli.flag("--mavlink-accept-unsigned");
  } else if (cli.flag("--mavlink-accept-unsigned")) {
    throw UsageError("--mavlink-accept-unsigned needs --mavlink-key FILE");
  }

  sim::Multicopter vehicle(sim::MulticopterParams{}, load_world(cli.get_or("--world", "empty")));
  std::unique_ptr<sim::AutopilotFacade> facade;
  if (px4) {
    sim::Px4FacadeParams fp;
    fp.ready_after_s = ready_after;
    fp.gripper_count = gripper ? 1 : 0;
    facade = std::make_unique<sim::Px4Facade>(fp, std::move(vehicle));
  } else {
    sim::ArduCopterParams ap;
    ap.ekf_ready_s = ready_after;
    ap.gripper = gripper;
    facade = std::make_unique<sim::ArduCopterFacade>(ap, std::move(vehicle));
  }
  asio::io_context io;
  DroneSimShell shell(io, uav::DroneSim(p, std::move(facade)), ep, LossDraw(loss, seed), signing);
  shell.start();
  io.run();
  shell.print_summary();
  return kExitOk;
}

}  // namespace g2u::app
