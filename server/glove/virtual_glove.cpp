// The virtual glove on asio: sample timer, impairments (NetworkModel), UDP send and haptic receive.
#include "glove/virtual_glove.hpp"

#include <array>
#include <asio.hpp>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string_view>

namespace g2u::glove {

using Clock = std::chrono::steady_clock;
using asio::ip::udp;

struct VirtualGlove::Impl {
  Impl(asio::io_context& io_, const VirtualGloveParams& p_, const SyntheticImuParams& imu,
       std::shared_ptr<const HandMotion> motion)
      : io(io_),
        p(p_),
        model(p_.model, imu, std::move(motion)),
        socket(io_),
        timer(io_),
        send_timer(io_),
        net(p_.net, p_.model.rate_hz, p_.model.seed) {}

  asio::io_context& io;
  VirtualGloveParams p;
  GloveModel model;
  udp::socket socket;
  asio::steady_timer timer;
  asio::steady_timer send_timer;  ///< the earliest delayed datagram
  udp::endpoint target;
  udp::endpoint sender;
  std::array<char, 2048> rx{};
  NetworkModel net;
  std::vector<Datagram> leaving;  ///< the network model's output for one frame
  /// Delayed datagrams by delivery time (glove clock); equal times keep their order.
  std::multimap<std::uint64_t, std::string> pending;
  bool send_armed = false;
  std::uint64_t send_armed_us = 0;
  Clock::time_point start_tp;
  std::uint64_t next_k = 0;
  bool running = false;
  bool finished = false;
  std::string error;
  VirtualGloveStats stats;
  std::vector<HapticLogEntry> log;
  std::function<void()> on_finished;
  /// Cleared when the glove is destroyed: handlers still queued in the io_context check it first.
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);

  /// Glove clock now: the frame clock (t0 at sample 0) advanced by real elapsed time.
  std::uint64_t glove_now_us() const {
    const auto el = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start_tp).count();
    return p.model.t0_us + static_cast<std::uint64_t>(el > 0 ? el : 0);
  }

  Clock::time_point deadline(std::uint64_t k) const { return at_glove_time(model.t_us_of(k)); }
  Clock::time_point at_glove_time(std::uint64_t t_us) const {
    return start_tp + std::chrono::microseconds(t_us - p.model.t0_us);
  }

  void record(const fw::HapticEvent& e, std::uint64_t t_us) {
    char line[160];
    if (fw::format_haptic_event(e, line, sizeof line) == 0) return;
    log.push_back({t_us, e, line});
    if (p.out != nullptr) {
      std::fprintf(p.out, "%s\n", line);
      std::fflush(p.out);
    }
    if (p.log != nullptr) {
      std::fprintf(p.log, "%llu %s\n", static_cast<unsigned long long>(t_us), line);
      std::fflush(p.log);
    }
  }

  void finish(const std::string& why) {
    if (finished) return;
    finished = true;
    running = false;
    if (!why.empty()) error = why;
    asio::error_code ec;
    timer.cancel();
    send_timer.cancel();
    pending.clear();  // datagrams still delayed when the run ends are not sent
    socket.close(ec);
    if (on_finished) {
      asio::post(io, [cb = on_finished, a = alive] {
        if (*a) cb();
      });
    }
  }

  void send_now(const std::string& bytes) {
    if (!running) return;
    asio::error_code ec;
    socket.send_to(asio::buffer(bytes), target, 0, ec);
    if (!ec) {
      ++stats.datagrams;
      return;
    }
    ++stats.send_errors;
    // Nobody listening yet (ICMP port unreachable) or a full buffer is normal for a glove; no route
    // to the console is not: the user gave a wrong address.
    if (ec == asio::error::network_unreachable || ec == asio::error::host_unreachable ||
        ec == asio::error::access_denied || ec == std::errc::address_not_available) {
      finish("cannot send to " + p.host + ":" + std::to_string(p.port) + ": " + ec.message());
    }
  }

  /// Sends every delayed datagram that is due, then waits for the next one.
  void flush_pending() {
    const auto now = Clock::now();
    while (running && !pending.empty() && at_glove_time(pending.begin()->first) <= now) {
      const std::string bytes = std::move(pending.begin()->second);
      pending.erase(pending.begin());
      send_now(bytes);
    }
    arm_send_timer();
  }

  void arm_send_timer() {
    if (!running || pending.empty()) return;
    const std::uint64_t due = pending.begin()->first;
    if (send_armed && send_armed_us <= due) return;  // already waiting for an earlier one
    send_armed = true;
    send_armed_us = due;
    send_timer.expires_at(at_glove_time(due));  // cancels a later wait (its handler sees aborted)
    send_timer.async_wait([this, a = alive](const asio::error_code& ec) {
      if (!*a || ec) return;
      send_armed = false;
      flush_pending();
    });
  }

  /// Frame k through the network model: lost, or out now, or queued until its delivery time.
  void emit(std::uint64_t k, std::string_view bytes) {
    const std::uint64_t t_us = model.t_us_of(k);
    leaving.clear();
    net.send(k, t_us, bytes, leaving);
    const NetStats& n = net.stats();
    stats.lost = n.lost;
    stats.burst_lost = n.burst_lost;
    stats.bursts = n.bursts;
    stats.duplicated = n.duplicated;
    stats.reordered = n.reordered;
    stats.spikes = n.spikes;
    stats.short_holds = n.short_holds;
    stats.held = n.held;
    for (Datagram& d : leaving) {
      if (d.at_us <= t_us && pending.empty())
        send_now(d.bytes);
      else
        pending.emplace(d.at_us, std::move(d.bytes));
    }
    if (!pending.empty()) flush_pending();
  }

  void on_tick(const asio::error_code& ec) {
    if (ec || !running) return;
    const auto now = Clock::now();
    // Catch up on every due sample (frames stay deterministic); beyond 1 s of backlog skip ahead
    // like the firmware scheduler does.
    const double rate = p.model.rate_hz;
    while (now - deadline(next_k) > std::chrono::seconds(1)) {
      next_k += static_cast<std::uint64_t>(rate > 1.0 ? rate : 1.0);
      stats.skipped += static_cast<std::uint64_t>(rate > 1.0 ? rate : 1.0);
    }
    while (running && deadline(next_k) <= now) {
      const double t_s = model.t_s_of(next_k);
      if (p.duration_s > 0.0 && t_s >= p.duration_s - 1e-9) {
        finish("");
        return;
      }
      const ModelFrame f = model.frame(next_k);
      ++next_k;
      ++stats.frames;
      if (!f.bytes.empty()) emit(f.k, f.bytes);
      record(model.core().update_haptics(glove_now_us()), glove_now_us());
    }
    if (!running) return;
    timer.expires_at(deadline(next_k));
    timer.async_wait([this, a = alive](const asio::error_code& e) {
      if (*a) on_tick(e);
    });
  }

  void receive() {
    socket.async_receive_from(
        asio::buffer(rx), sender, [this, a = alive](const asio::error_code& ec, std::size_t n) {
          if (!*a || !running || ec == asio::error::operation_aborted) return;
          if (!ec) {
            ++stats.haptic_rx;
            const std::uint64_t now_us = glove_now_us();
            const fw::HapticEvent e = model.core().on_datagram(rx.data(), n, now_us);
            if (e.kind == fw::HapticEvent::Kind::rejected ||
                (e.kind == fw::HapticEvent::Kind::stopped && e.reason == fw::HapticOffReason::malformed)) {
              ++stats.haptic_bad;
            }
            record(e, now_us);
          }
          receive();
        });
  }
};

VirtualGlove::VirtualGlove(asio::io_context& io, const VirtualGloveParams& p, const SyntheticImuParams& imu,
                           std::shared_ptr<const HandMotion> motion)
    : impl_(std::make_unique<Impl>(io, p, imu, std::move(motion))) {}

VirtualGlove::~VirtualGlove() {
  if (impl_) {
    impl_->on_finished = nullptr;
    impl_->finish("");
    *impl_->alive = false;
  }
}

void VirtualGlove::start() {
  Impl& m = *impl_;
  if (m.running || m.finished) return;
  asio::error_code ec;
  udp::resolver resolver(m.io);
  const auto results = resolver.resolve(udp::v4(), m.p.host, std::to_string(m.p.port), ec);
  if (ec || results.empty()) {
    throw std::runtime_error("cannot resolve console address '" + m.p.host +
                             "': " + (ec ? ec.message() : std::string("no IPv4 address")));
  }
  m.target = *results.begin();
  m.socket.open(udp::v4(), ec);
  if (!ec) m.socket.bind(udp::endpoint(udp::v4(), m.p.local_port), ec);
  if (ec) throw std::runtime_error("cannot open the glove's UDP socket: " + ec.message());
  m.running = true;
  m.start_tp = Clock::now();
  m.next_k = 0;
  m.receive();
  m.timer.expires_at(m.deadline(0));
  m.timer.async_wait([&m, a = m.alive](const asio::error_code& e) {
    if (*a) m.on_tick(e);
  });
}

void VirtualGlove::stop() { impl_->finish(""); }
bool VirtualGlove::running() const { return impl_->running; }
void VirtualGlove::set_on_finished(std::function<void()> f) { impl_->on_finished = std::move(f); }
const std::string& VirtualGlove::error() const { return impl_->error; }
std::uint16_t VirtualGlove::local_port() const {
  asio::error_code ec;
  const auto ep = impl_->socket.local_endpoint(ec);
  return ec ? 0 : ep.port();
}
const VirtualGloveStats& VirtualGlove::stats() const { return impl_->stats; }
const std::vector<HapticLogEntry>& VirtualGlove::haptic_log() const { return impl_->log; }
fw::MotorOutput VirtualGlove::motor() const {
  return impl_->model.core().motor_output(impl_->glove_now_us());
}
const GloveModel& VirtualGlove::model() const { return impl_->model; }

}  // namespace g2u::glove
