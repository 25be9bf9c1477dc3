// MAVLink link: GcsProtocol driven by an Asio UDP socket or a SerialTransport and a deadline timer
// on the console loop.
#include "uav/mavlink_link.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <tuple>

#include <asio/ip/udp.hpp>
#include <asio/steady_timer.hpp>

#include "common/clock.hpp"
#include "common/secret_file.hpp"
#include "uav/mavlink/gcs_protocol.hpp"
#include "uav/serial_transport.hpp"

namespace g2u::uav {

namespace {

std::uint16_t parse_port(const std::string& s, const std::string& text) {
  unsigned v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty() || v == 0 || v > 65535) {
    throw std::invalid_argument("bad port in '" + text + "'");
  }
  return static_cast<std::uint16_t>(v);
}

ActionResult result_of(const mavlink::CommandResult& r, Action action) {
  ActionResult a;
  a.ok = r.outcome == mavlink::CommandOutcome::accepted;
  a.code = mavlink::to_string(r.outcome);
  a.message = mavlink::describe(r, to_string(action));
  const bool gripper = action == Action::gripper_close || action == Action::gripper_open;
  if (gripper &&
      (r.outcome == mavlink::CommandOutcome::unsupported || r.outcome == mavlink::CommandOutcome::denied ||
       r.outcome == mavlink::CommandOutcome::failed)) {
    a.message += ": the vehicle has no gripper, or none is configured (MAV_CMD_DO_GRIPPER)";
  } else if (gripper && r.outcome == mavlink::CommandOutcome::timeout) {
    // PX4 v1.15.4 SITL (SIH) never answers MAV_CMD_DO_GRIPPER: no gripper there either.
    a.message += ": the vehicle does not answer MAV_CMD_DO_GRIPPER (it probably has no gripper)";
  }
  return a;
}

LinkEvent::Kind kind_of(mavlink::FlowEventKind k) {
  switch (k) {
    case mavlink::FlowEventKind::takeoff_climbing:
      return LinkEvent::Kind::takeoff_climbing;
    case mavlink::FlowEventKind::takeoff_complete:
      return LinkEvent::Kind::takeoff_complete;
    case mavlink::FlowEventKind::takeoff_failed:
      return LinkEvent::Kind::takeoff_failed;
    case mavlink::FlowEventKind::landed:
      return LinkEvent::Kind::landed;
  }
  return LinkEvent::Kind::autopilot_text;
}

/// The readiness facts the vehicle reported, judged for the operator.
VehicleStatus status_of(const mavlink::GcsProtocol& gcs, bool link_ok) {
  using namespace mavlink;
  VehicleStatus v;
  const FlightFlow& flow = gcs.flight();
  v.flight_phase = to_string(flow.phase());
  v.takeoff_state = to_string(flow.takeoff_state());
  v.takeoff_target_m = flow.target_m();
  v.takeoff_detail = flow.detail();
  const VehicleReadiness& r = gcs.readiness();
  const bool known_stack = gcs.autopilot() == kAutopilotPx4 || gcs.autopilot() == kAutopilotArdupilot;
  std::string warning;  // the newest warning, usually the pre-arm failure
  for (const AutopilotText& t : gcs.recent_texts()) {
    if (t.severity <= kSeverityWarning) warning = t.text;
  }
  if (!link_ok) {
    v.prearm = v.estimator = v.home = v.gps = {Check::unknown, "no link"};
    return v;
  }
  if (r.global_deg) {
    VehicleStatus::GeoPosition g{r.global_deg->first, r.global_deg->second, std::nullopt, std::nullopt};
    if (r.home_deg) std::tie(g.north_m, g.east_m) = geo_offset_m(*r.home_deg, *r.global_deg);
    v.global = g;
  }
  if (gcs.telemetry().armed)
    v.prearm = {Check::ok, "armed"};
  else if (!r.prearm_ok && !r.last_arm_refusal.empty())
    v.prearm = {Check::fail, r.last_arm_refusal};
  else if (!r.prearm_ok)
    v.prearm = {Check::unknown, "not reported (SYS_STATUS): arming will tell"};
  else if (*r.prearm_ok)
    v.prearm = {Check::ok, "pre-arm checks pass"};
  else
    v.prearm = {Check::fail, warning.empty() ? "pre-arm checks fail" : warning};
  if (gcs.autopilot() != kAutopilotArdupilot) {
    v.estimator = {Check::na, "part of the autopilot's pre-arm checks"};
  } else if (!r.ekf_flags) {
    v.estimator = {Check::unknown, "no EKF_STATUS_REPORT yet"};
  } else {
    constexpr std::uint16_t kNeed =
        ekf_flags::kAttitude | ekf_flags::kVelocityHoriz | ekf_flags::kPosHorizAbs | ekf_flags::kPosVertAbs;
    const bool ok = (*r.ekf_flags & kNeed) == kNeed && (*r.ekf_flags & ekf_flags::kConstPosMode) == 0;
    v.estimator = {ok ? Check::ok : Check::fail,
                   ok ? "EKF has a position" : "EKF has no position estimate yet"};
  }
  char b[64];
  if (r.home_set) {
    std::snprintf(b, sizeof b, "set, %.1f m AMSL", r.home_amsl_m);
    v.home = {Check::ok, b};
  } else {
    v.home = {known_stack ? Check::fail : Check::unknown, "no home position yet"};
  }
  if (!r.gps_fix_type) {
    v.gps = {Check::unknown, "no GPS_RAW_INT"};
  } else if (*r.gps_fix_type == kGpsNoGps) {
    v.gps = {Check::na, "no GPS on the vehicle"};
  } else {
    const bool fix = *r.gps_fix_type >= kGpsFix3d;
    std::snprintf(b, sizeof b, "%s (fix type %d, %d satellites)", fix ? "3D fix" : "no 3D fix",
                  *r.gps_fix_type, r.gps_satellites);
    v.gps = {fix ? Check::ok : Check::fail, b};
  }
  return v;
}

class MavlinkLink final : public UavLink {
 public:
  MavlinkLink(asio::io_context& io, MavlinkEndpoint ep, const MavlinkSigningOptions& signing)
      : io_(io), ep_(std::move(ep)), udp_(io), timer_(io) {
    if (ep_.kind == MavlinkEndpoint::Kind::serial)
      serial_ = std::make_unique<SerialTransport>(io, ep_.device, ep_.baud);
    if (signing.key) {
      mavlink::SigningParams sp;
      sp.unsigned_policy =
          signing.accept_unsigned ? mavlink::UnsignedPolicy::accept : mavlink::UnsignedPolicy::reject;
      signing_.emplace(*signing.key, sp);
    }
  }

  std::string kind() const override { return "mavlink"; }

  void start(TelemetryHandler on_telemetry) override {
    on_telemetry_ = std::move(on_telemetry);
    open();
    running_ = true;
    pump(monotonic_now_us());
  }

  void stop() override {
    running_ = false;
    std::error_code ec;
    timer_.cancel();
    udp_.close(ec);
    if (serial_) serial_->stop();
  }

  void set_setpoint(const FlightCommand& cmd, TimeUs now_us) override {
    gcs_.set_velocity(cmd, now_us);
    pump(now_us);  // a changed setpoint goes out at once
  }

  void request(Action action, double param, ActionDone done) override {
    const TimeUs now = monotonic_now_us();
    std::uint32_t ticket = 0;
    switch (action) {
      case Action::arm:
        // OFFBOARD (once setpoints have streamed) / GUIDED first: ArduCopter takes off only in it.
        gcs_.engage_control(now);
        pump(now);
        ticket = gcs_.arm(now);
        break;
      case Action::disarm:
        ticket = gcs_.disarm(now);
        break;
      case Action::takeoff:
        ticket = gcs_.takeoff(param, now);
        break;
      case Action::land:
        ticket = gcs_.land(now);
        break;
      case Action::hold: {
        // Hold is zero velocity in the control mode: the pipeline latches it; re-engage the mode
        // in case the autopilot left it. A takeoff runs on (it ends in a hover); a landing ends.
        const bool taking_off = gcs_.flight().phase() == mavlink::FlightPhase::taking_off;
        gcs_.engage_control(now);
        if (done) {
          done({true, "accepted",
                taking_off ? "takeoff in progress: the vehicle hovers when it completes"
                           : "holding position (zero velocity setpoints)"});
        }
        pump(now);
        return;
      }
      case Action::gripper_close:
        ticket = gcs_.set_gripper(true, now);
        break;
      case Action::gripper_open:
        ticket = gcs_.set_gripper(false, now);
        break;
    }
    pending_[ticket] = {action, std::move(done)};
    pump(now);
  }

  Telemetry telemetry() const override { return telemetry_; }
  VehicleStatus vehicle_status() const override { return status_of(gcs_, link_ok()); }

  LinkHealth health() const override {
    LinkHealth h;
    h.connected = link_ok();
    const auto& c = gcs_.counters();
    h.messages_in = c.frames_in;
    h.messages_out = c.heartbeats_sent + c.setpoints_sent + c.commands_sent;
    h.errors_in = udp_parser_.counters().bad_crc + serial_parser_.counters().bad_crc;
    h.reconnects = c.link_losses;
    h.setpoint_rate_hz = setpoint_rate_hz_;
    h.detail = std::string(gcs_.autopilot() == mavlink::kAutopilotPx4         ? "PX4"
                           : gcs_.autopilot() == mavlink::kAutopilotArdupilot ? "ArduPilot"
                                                                              : "no autopilot yet") +
               (gcs_.vehicle_known() ? " sys " + std::to_string(gcs_.vehicle_sysid()) : "");
    if (signing_) {
      h.signing = signing_health();
      h.detail += signing_detail(*h.signing);
    }
    if (serial_) h.detail = serial_detail(h.detail);
    return h;
  }

 private:
  /// The vehicle is heard and, on serial, the port is open (a closed port is a lost link at once,
  /// without waiting for the heartbeat timeout).
  bool link_ok() const { return gcs_.link_ok() && (!serial_ || serial_->is_open()); }

  /// "PX4 sys 1, serial /dev/ttyUSB0 57600 baud"; while the port is closed its error first:
  /// "serial /dev/ttyUSB0: input/output error, reopening in 2 s; PX4 sys 1".
  std::string serial_detail(const std::string& vehicle) const {
    const SerialCounters& c = serial_->counters();
    std::string d =
        serial_->is_open() ? vehicle + ", " + serial_->status() : serial_->status() + "; " + vehicle;
    if (c.dropped_full > 0) d += ", " + std::to_string(c.dropped_full) + " frames dropped (write queue full)";
    if (c.losses > 0) d += ", device lost " + std::to_string(c.losses) + "x";
    return d;
  }

  void open() {
    std::error_code ec;
    if (serial_) {
      try {
        serial_->start([this](std::span<const std::uint8_t> bytes) { on_serial_bytes(bytes); },
                       [this](bool) { pump(monotonic_now_us()); });  // link_ok changes at once
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string("mavlink: ") + e.what());
      }
      return;
    }
    const auto addr = asio::ip::make_address(ep_.host.empty() ? "0.0.0.0" : ep_.host, ec);
    if (ec) throw std::runtime_error("mavlink: bad address '" + ep_.host + "'");
    if (ep_.kind == MavlinkEndpoint::Kind::udp_listen) {
      udp_.open(asio::ip::udp::v4(), ec);
      if (!ec) udp_.set_option(asio::socket_base::reuse_address(true), ec);
      if (!ec) udp_.bind({addr, ep_.port}, ec);
      if (ec)
        throw std::runtime_error("mavlink: cannot listen on udp://" + ep_.host + ":" +
                                 std::to_string(ep_.port) + ": " + ec.message());
    } else {
      udp_.open(asio::ip::udp::v4(), ec);
      if (!ec) udp_.bind({asio::ip::address_v4::any(), 0}, ec);
      if (ec) throw std::runtime_error("mavlink: cannot open a UDP socket: " + ec.message());
      peer_ = asio::ip::udp::endpoint(addr, ep_.port);
    }
    read_udp();
  }

  void read_udp() {
    udp_.async_receive_from(asio::buffer(rx_), from_, [this](std::error_code ec, std::size_t n) {
      if (ec == asio::error::operation_aborted || !running_) return;
      if (!ec) {
        const TimeUs now = monotonic_now_us();
        const std::uint64_t sign_ts = signing_ ? signing_now() : 0;
        mavlink::SenderEvidence evidence;
        for (const mavlink::Frame& f :
             udp_parser_.feed_datagram(std::span<const std::uint8_t>(rx_.data(), n)))
          evidence.add(deliver(f, now, sign_ts));
        // Replies go to the last sender; with signing, only to one whose frames verified (an
        // unsigned datagram must not redirect the console's frames to its sender), or, while the
        // link is down, that proved the key with a timestamp behind ours: our frames let its
        // signing clock catch up (mavlink::may_follow_sender).
        if (ep_.kind == MavlinkEndpoint::Kind::udp_listen &&
            (!signing_ || mavlink::may_follow_sender(evidence, link_ok())))
          peer_ = from_;
        pump(now);
      }
      read_udp();
    });
  }

  // Serial bytes (any chunking) from the transport; it closes and reopens the port on errors.
  void on_serial_bytes(std::span<const std::uint8_t> bytes) {
    if (!running_) return;
    const TimeUs now = monotonic_now_us();
    const std::uint64_t sign_ts = signing_ ? signing_now() : 0;
    for (const mavlink::Frame& f : serial_parser_.feed(bytes)) deliver(f, now, sign_ts);
    pump(now);
  }

  /// One received frame to the protocol, if its signature verifies (or the link does not sign);
  /// returns its verdict (signed_ok without signing).
  mavlink::SignatureVerdict deliver(const mavlink::Frame& f, TimeUs now, std::uint64_t sign_ts) {
    const mavlink::SignatureVerdict v =
        signing_ ? signing_->check(f, sign_ts) : mavlink::SignatureVerdict::signed_ok;
    if (mavlink::accepted(v)) gcs_.on_frame(f, now);
    return v;
  }

  LinkSigning signing_health() const {
    const mavlink::SigningCounters& c = signing_->counters();
    LinkSigning s;
    s.unsigned_accepted_policy = signing_->params().unsigned_policy == mavlink::UnsignedPolicy::accept;
    s.signed_ok = c.signed_ok;
    s.unsigned_accepted = c.unsigned_accepted;
    s.unsigned_rejected = c.unsigned_rejected;
    s.bad_signature = c.bad_signature;
    s.old_timestamp = c.old_timestamp;
    s.signed_out = c.signed_out;
    return s;
  }

  /// ", signed" then what was ignored: ", signed; ignored 12 unsigned, 3 badly signed frames".
  static std::string signing_detail(const LinkSigning& s) {
    std::string d = s.unsigned_accepted_policy ? ", signed (unsigned accepted)" : ", signed";
    std::string ignored;
    auto add = [&ignored](std::uint64_t n, const char* what) {
      if (n == 0) return;
      ignored += (ignored.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    };
    add(s.unsigned_rejected, "unsigned");
    add(s.bad_signature, "badly signed");
    add(s.old_timestamp, "old-timestamp");
    if (!ignored.empty()) d += "; ignored " + ignored + " frames";
    return d;
  }

  void send(const std::vector<std::uint8_t>& frame) {
    std::error_code ec;
    if (serial_) {
      serial_->send(frame);  // queued, never blocks; dropped and counted when the queue is full
    } else if (peer_) {
      udp_.send_to(asio::buffer(frame), *peer_, 0, ec);
    }
  }

  // Runs the protocol up to now: sends what is due, reports results, re-arms the deadline timer.
  void pump(TimeUs now_us) {
    if (!running_) return;
    const std::uint64_t sent_before = gcs_.counters().setpoints_sent;
    mavlink::GcsOutput out = gcs_.poll(now_us);
    const std::uint64_t sign_ts = signing_ && !out.frames.empty() ? signing_now() : 0;
    for (auto& f : out.frames) {
      if (signing_) signing_->sign(f, sign_ts);
      send(f);
    }
    note_setpoints(gcs_.counters().setpoints_sent - sent_before, now_us);
    for (const mavlink::AutopilotText& t : out.texts) {
      emit_event({LinkEvent::Kind::autopilot_text, t.severity, t.text});
    }
    for (const mavlink::FlowEvent& e : out.flow) {
      emit_event({kind_of(e.kind),
                  e.kind == mavlink::FlowEventKind::takeoff_failed ? mavlink::kSeverityWarning
                                                                   : mavlink::kSeverityInfo,
                  e.message});
    }
    for (const mavlink::CommandResult& r : out.results) {
      auto it = pending_.find(r.ticket);
      if (it == pending_.end()) continue;
      auto [action, done] = std::move(it->second);
      pending_.erase(it);
      if (done) done(result_of(r, action));
    }
    publish_telemetry(now_us);
    arm_timer();
  }

  void publish_telemetry(TimeUs now_us) {
    Telemetry t = gcs_.telemetry();
    t.now_us = now_us;
    t.link_ok = link_ok();
    const bool changed = t.link_ok != telemetry_.link_ok || gcs_.counters().frames_in != frames_seen_;
    frames_seen_ = gcs_.counters().frames_in;
    telemetry_ = t;
    if (changed && on_telemetry_) on_telemetry_(telemetry_);
  }

  void note_setpoints(std::uint64_t n, TimeUs now_us) {
    if (window_start_us_ == 0) window_start_us_ = now_us;
    window_count_ += n;
    if (now_us - window_start_us_ >= 1'000'000) {
      setpoint_rate_hz_ =
          static_cast<double>(window_count_) * 1e6 / static_cast<double>(now_us - window_start_us_);
      window_start_us_ = now_us;
      window_count_ = 0;
    }
  }

  void arm_timer() {
    const TimeUs now = monotonic_now_us();
    TimeUs wait = gcs_.next_deadline_us() - now;
    // Also wake at 10 Hz so link loss is noticed and telemetry age is reported.
    wait = std::clamp<TimeUs>(wait, 0, 100'000);
    timer_.expires_after(std::chrono::microseconds(wait));
    timer_.async_wait([this](std::error_code ec) {
      if (!ec) pump(monotonic_now_us());
    });
  }

  asio::io_context& io_;
  MavlinkEndpoint ep_;
  mavlink::GcsProtocol gcs_;
  mavlink::Parser udp_parser_;  ///< one datagram at a time (feed_datagram)
  mavlink::Parser serial_parser_;
  std::optional<mavlink::Signing> signing_;  ///< with a key only
  asio::ip::udp::socket udp_;
  std::unique_ptr<SerialTransport> serial_;  ///< serial endpoints only
  asio::steady_timer timer_;
  std::optional<asio::ip::udp::endpoint> peer_;
  asio::ip::udp::endpoint from_;
  std::array<std::uint8_t, 2048> rx_{};
  TelemetryHandler on_telemetry_;
  Telemetry telemetry_;
  std::uint64_t frames_seen_ = 0;
  std::map<std::uint32_t, std::pair<Action, ActionDone>> pending_;
  bool running_ = false;
  TimeUs window_start_us_ = 0;
  std::uint64_t window_count_ = 0;
  double setpoint_rate_hz_ = 0.0;
};

}  // namespace

MavlinkEndpoint parse_connection(const std::string& text) {
  std::string s = text;
  if (s.rfind("mavlink:", 0) == 0) s = s.substr(8);
  MavlinkEndpoint ep;
  auto host_port = [&text](const std::string& rest, MavlinkEndpoint& e) {
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) throw std::invalid_argument("expected HOST:PORT in '" + text + "'");
    e.host = rest.substr(0, colon);
    e.port = parse_port(rest.substr(colon + 1), text);
  };
  if (s.rfind("udp://", 0) == 0) {
    ep.kind = MavlinkEndpoint::Kind::udp_listen;
    host_port(s.substr(6), ep);
    if (ep.host.empty()) ep.host = "0.0.0.0";
  } else if (s.rfind("udpout://", 0) == 0) {
    ep.kind = MavlinkEndpoint::Kind::udp_out;
    host_port(s.substr(9), ep);
    if (ep.host.empty()) throw std::invalid_argument("udpout needs a host: '" + text + "'");
  } else if (s.rfind("serial://", 0) == 0) {
    ep.kind = MavlinkEndpoint::Kind::serial;
    const std::string rest = s.substr(9);
    const auto colon = rest.rfind(':');
    ep.device = colon == std::string::npos ? rest : rest.substr(0, colon);
    if (ep.device.empty()) throw std::invalid_argument("serial needs a device: '" + text + "'");
    if (colon != std::string::npos) {
      unsigned b = 0;
      const std::string bs = rest.substr(colon + 1);
      const auto [p, ec] = std::from_chars(bs.data(), bs.data() + bs.size(), b);
      if (ec != std::errc() || p != bs.data() + bs.size() || bs.empty()) {
        throw std::invalid_argument("bad baud rate '" + bs + "' for serial " + ep.device + " in '" + text +
                                    "'");
      }
      ep.baud = b;
    }
    if (const std::string problem = SerialTransport::baud_problem(ep.baud); !problem.empty()) {
      throw std::invalid_argument("serial " + ep.device + " at " + std::to_string(ep.baud) +
                                  " baud: " + problem);
    }
  } else {
    throw std::invalid_argument("unknown UAV link '" + text +
                                "' (expected sim, mavlink:udp://:PORT, mavlink:udpout://HOST:PORT or "
                                "mavlink:serial:///dev/ttyUSB0:57600)");
  }
  return ep;
}

mavlink::SigningKey load_signing_key_file(const std::string& path) {
  const std::string what = "mavlink key file " + path;
  auto text = read_secret_file(path, what, 256);
  if (!text) throw std::runtime_error(what + ": " + std::strerror(ENOENT));
  std::string error;
  const auto key = mavlink::parse_signing_key(*text, &error);
  mavlink::secure_zero(text->data(), text->size());  // the key text does not outlive this call
  if (!key) throw std::runtime_error(what + ": " + error);
  return *key;
}

std::uint64_t signing_now() {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return mavlink::signing_timestamp(us);
}

std::unique_ptr<UavLink> make_mavlink_link(asio::io_context& io, const std::string& connection,
                                           const MavlinkSigningOptions& signing) {
  return std::make_unique<MavlinkLink>(io, parse_connection(connection), signing);
}

}  // namespace g2u::uav
