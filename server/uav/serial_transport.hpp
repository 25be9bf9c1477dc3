// A serial port for MAVLink on an Asio event loop, shared by the console's link (mavlink_link) and
// `g2u drone-sim`: raw 8N1 without flow control; received bytes handed to a callback; writes from
// a bounded queue, one in flight, so the loop never blocks on a slow or stuck line; a read or write
// error or end of file (USB adapter unplugged, the other end of a pty closed) closes the port,
// which is then reopened with exponential back-off, indefinitely.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/serial_port.hpp>
#include <asio/steady_timer.hpp>

#include "g2u/types.hpp"

namespace g2u::uav {

struct SerialParams {
  TimeUs reopen_first_us = 500'000;  ///< first reopen attempt after a loss, us. Default 0.5 s
  TimeUs reopen_max_us = 5'000'000;  ///< the delay doubles up to this, us. Default 5 s
  /// Write queue limit in bytes; a frame that does not fit is dropped. 0: a quarter second of line
  /// time at the baud rate (10 bits a byte), at least 1024 bytes. Default 0
  std::size_t queue_max_bytes = 0;
};

struct SerialCounters {
  std::uint64_t bytes_in = 0, bytes_out = 0;
  std::uint64_t frames_out = 0;      ///< frames written completely
  std::uint64_t dropped_full = 0;    ///< frames dropped: the write queue was full
  std::uint64_t dropped_closed = 0;  ///< frames dropped: the port was closed (reopening)
  std::uint64_t losses = 0;          ///< times the open port failed (error or end of file)
  std::uint64_t reopens = 0;         ///< successful reopens after a loss
  std::uint64_t open_failures = 0;   ///< reopen attempts that failed
};

class SerialTransport {
 public:
  using DataHandler = std::function<void(std::span<const std::uint8_t>)>;
  /// The port opened (true) or was lost (false); status() says why.
  using StateHandler = std::function<void(bool open)>;

  SerialTransport(asio::io_context& io, std::string device, unsigned baud, SerialParams p = {});
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  /// Empty when the OS (through Asio's termios mapping) supports the rate, else why not.
  static std::string baud_problem(unsigned baud);

  /// Opens the port now and starts reading. Throws std::runtime_error naming the device and the
  /// rate when it cannot be opened or configured (start-up errors are the operator's to fix).
  void start(DataHandler on_data, StateHandler on_state);
  void stop();

  /// Queues one frame for writing; false when it was dropped (queue full or port closed).
  bool send(std::span<const std::uint8_t> frame);

  bool is_open() const { return open_; }
  const std::string& device() const { return device_; }
  unsigned baud() const { return baud_; }
  /// "serial /dev/ttyUSB0 57600 baud" while open; "serial /dev/ttyUSB0: input/output error,
  /// reopening in 2 s" while it is not.
  std::string status() const;
  const SerialCounters& counters() const { return counters_; }
  std::size_t queued_bytes() const { return queued_bytes_; }
  std::size_t queue_max_bytes() const { return queue_max_; }
  TimeUs next_reopen_delay_us() const { return delay_us_; }

 private:
  std::error_code open_port();  ///< open + configure; the port stays closed on error
  void read();
  void write_next();
  void fail(const std::error_code& ec);
  void schedule_reopen();
  void try_reopen();

  std::string device_;
  unsigned baud_;
  SerialParams p_;
  std::size_t queue_max_;
  asio::serial_port port_;
  asio::steady_timer reopen_timer_;
  DataHandler on_data_;
  StateHandler on_state_;
  std::vector<std::uint8_t> rx_ = std::vector<std::uint8_t>(1024);
  std::deque<std::vector<std::uint8_t>> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool open_ = false;
  bool running_ = false;
  bool heard_since_open_ = false;  ///< bytes arrived since the last open: the back-off resets
  std::uint64_t generation_ = 0;   ///< bumped on every close: stale completions are ignored
  TimeUs delay_us_;                ///< the next reopen delay
  std::string error_;              ///< why the port is closed
  SerialCounters counters_;
};

}  // namespace g2u::uav
