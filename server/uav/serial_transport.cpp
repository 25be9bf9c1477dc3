// Serial transport: open/configure, async reads, a bounded write queue, reopen with back-off.
#include "uav/serial_transport.hpp"

#include <termios.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include <asio/write.hpp>

namespace g2u::uav {

namespace {

/// An error for the operator: "input/output error", "no such file or directory".
std::string describe(const std::error_code& ec) {
  if (ec == asio::error::eof) return "end of file (the device was closed or unplugged)";
  std::string m = ec.message();
  if (m.size() > 1 && std::isupper(static_cast<unsigned char>(m[0])) &&
      std::islower(static_cast<unsigned char>(m[1]))) {
    m[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(m[0])));
  }
  if (ec.value() == ENOTTY && ec.category() == asio::error::get_system_category())
    m += " (not a serial device)";
  return m;
}

/// "0.5 s", "2 s": tenths of a second, rounded up.
std::string seconds(TimeUs us) {
  char b[32];
  const TimeUs tenths = (us + 99'999) / 100'000;  // rounded up
  std::snprintf(b, sizeof b, "%g s", static_cast<double>(tenths) / 10.0);
  return b;
}

}  // namespace

SerialTransport::SerialTransport(asio::io_context& io, std::string device, unsigned baud, SerialParams p)
    : device_(std::move(device)),
      baud_(baud),
      p_(p),
      queue_max_(p.queue_max_bytes != 0 ? p.queue_max_bytes : std::max<std::size_t>(1024, baud / 10 / 4)),
      port_(io),
      reopen_timer_(io),
      delay_us_(p.reopen_first_us) {}

std::string SerialTransport::baud_problem(unsigned baud) {
  if (baud == 0) return "not a baud rate (B0 would hang the line up)";
  termios t{};
  std::error_code ec;
  asio::serial_port_base::baud_rate(baud).store(t, ec);
  if (ec) {
    return "not a baud rate this system supports (standard rates: 9600, 19200, 38400, 57600, 115200, 230400, "
           "460800, 921600)";
  }
  return "";
}

void SerialTransport::start(DataHandler on_data, StateHandler on_state) {
  const std::string where = "serial " + device_ + " at " + std::to_string(baud_) + " baud";
  if (const std::string problem = baud_problem(baud_); !problem.empty()) {
    throw std::runtime_error(where + ": " + problem);
  }
  const std::error_code ec = open_port();
  if (ec) throw std::runtime_error("cannot open " + where + ": " + describe(ec));
  on_data_ = std::move(on_data);
  on_state_ = std::move(on_state);
  running_ = true;
  open_ = true;
  error_.clear();
  read();
}

void SerialTransport::stop() {
  running_ = false;
  open_ = false;
  ++generation_;
  std::error_code ignored;
  reopen_timer_.cancel();
  port_.close(ignored);
  queue_.clear();
  queued_bytes_ = 0;
  writing_ = false;
}

std::error_code SerialTransport::open_port() {
  using B = asio::serial_port_base;
  std::error_code ec;
  port_.open(device_, ec);  // O_RDWR | O_NONBLOCK | O_NOCTTY, then cfmakeraw, CREAD | CLOCAL
  if (ec) return ec;
  // Raw 8N1 without flow control, stated explicitly rather than relying on the defaults.
  port_.set_option(B::baud_rate(baud_), ec);
  if (!ec) port_.set_option(B::character_size(8), ec);
  if (!ec) port_.set_option(B::parity(B::parity::none), ec);
  if (!ec) port_.set_option(B::stop_bits(B::stop_bits::one), ec);
  if (!ec) port_.set_option(B::flow_control(B::flow_control::none), ec);
  if (!ec) {
    termios t{};
    if (::tcgetattr(port_.native_handle(), &t) == 0) {
      t.c_iflag &= ~static_cast<tcflag_t>(IXANY);
      t.c_cc[VMIN] = 1;  // reads are non-blocking and event driven; no inter-byte timer
      t.c_cc[VTIME] = 0;
      ::tcsetattr(port_.native_handle(), TCSANOW, &t);
    }
    ::tcflush(port_.native_handle(), TCIOFLUSH);  // bytes from before we opened are stale
  }
  if (ec) {
    std::error_code ignored;
    port_.close(ignored);
  }
  return ec;
}

void SerialTransport::read() {
  const std::uint64_t gen = generation_;
  port_.async_read_some(asio::buffer(rx_), [this, gen](std::error_code ec, std::size_t n) {
    if (gen != generation_ || !running_) return;  // closed meanwhile (stop, or a failure)
    if (ec) {
      fail(ec);  // end of file included: the device is gone
      return;
    }
    counters_.bytes_in += n;
    if (n > 0 && !heard_since_open_) {
      heard_since_open_ = true;
      delay_us_ = p_.reopen_first_us;  // the device works again: the next loss starts afresh
    }
    if (on_data_) on_data_(std::span<const std::uint8_t>(rx_.data(), n));
    if (gen == generation_ && running_) read();
  });
}

bool SerialTransport::send(std::span<const std::uint8_t> frame) {
  if (!open_) {
    ++counters_.dropped_closed;
    return false;
  }
  if (queued_bytes_ + frame.size() > queue_max_) {
    ++counters_.dropped_full;
    return false;
  }
  queue_.emplace_back(frame.begin(), frame.end());
  queued_bytes_ += frame.size();
  if (!writing_) write_next();
  return true;
}

void SerialTransport::write_next() {
  if (queue_.empty()) {
    writing_ = false;
    return;
  }
  writing_ = true;
  const std::uint64_t gen = generation_;
  // queue_.front() stays put while in flight: a deque keeps its elements across push_back.
  asio::async_write(port_, asio::buffer(queue_.front()), [this, gen](std::error_code ec, std::size_t n) {
    if (gen != generation_ || !running_) return;
    if (ec) {
      fail(ec);
      return;
    }
    counters_.bytes_out += n;
    ++counters_.frames_out;
    queued_bytes_ -= queue_.front().size();
    queue_.pop_front();
    write_next();
  });
}

void SerialTransport::fail(const std::error_code& ec) {
  ++generation_;
  open_ = false;
  writing_ = false;
  queue_.clear();
  queued_bytes_ = 0;
  std::error_code ignored;
  port_.close(ignored);
  ++counters_.losses;
  error_ = describe(ec);
  schedule_reopen();
  if (on_state_) on_state_(false);
}

void SerialTransport::schedule_reopen() {
  reopen_timer_.expires_after(std::chrono::microseconds(delay_us_));
  delay_us_ = std::min(delay_us_ * 2, p_.reopen_max_us);
  reopen_timer_.async_wait([this](std::error_code ec) {
    if (!ec && running_) try_reopen();
  });
}

void SerialTransport::try_reopen() {
  const std::error_code ec = open_port();
  if (ec) {
    ++counters_.open_failures;
    error_ = describe(ec);
    schedule_reopen();
    return;
  }
  open_ = true;
  heard_since_open_ = false;
  ++counters_.reopens;
  error_.clear();
  read();
  if (on_state_) on_state_(true);
}

std::string SerialTransport::status() const {
  if (open_) return "serial " + device_ + " " + std::to_string(baud_) + " baud";
  if (!running_) return "serial " + device_ + " closed";
  const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
      reopen_timer_.expiry() - asio::steady_timer::clock_type::now());
  return "serial " + device_ + ": " + error_ + ", reopening in " + seconds(std::max<TimeUs>(0, left.count()));
}

}  // namespace g2u::uav
