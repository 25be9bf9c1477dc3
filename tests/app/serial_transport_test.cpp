// SerialTransport on a real pseudo-terminal (posix_openpt): raw 8N1 without flow control, bytes
// both ways, a write flood bounded by the queue, loss and reopen with exponential back-off.
#include "uav/serial_transport.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace g2u::uav {
namespace {

/// A pty pair: the master is the "other end of the cable", the slave the device under test.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) throw std::runtime_error("no pty");
    slave = ::ptsname(master);
  }
  ~Pty() { close_master(); }
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  std::vector<std::uint8_t> read_all() const {
    std::vector<std::uint8_t> out;
    std::uint8_t b[4096];
    ssize_t n;
    while ((n = ::read(master, b, sizeof b)) > 0) out.insert(out.end(), b, b + n);
    return out;
  }
};

/// Runs the loop until pred() or timeout.
bool run_until(asio::io_context& io, const std::function<bool()>& pred, int timeout_ms = 3000) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    io.restart();
    io.run_for(std::chrono::milliseconds(2));
  }
  return true;
}

std::string start_error(asio::io_context& io, const std::string& device, unsigned baud) {
  SerialTransport t(io, device, baud);
  try {
    t.start(nullptr, nullptr);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SerialTransport, BaudRates) {
  EXPECT_EQ(SerialTransport::baud_problem(57600), "");
  EXPECT_EQ(SerialTransport::baud_problem(115200), "");
  EXPECT_EQ(SerialTransport::baud_problem(921600), "");
  EXPECT_NE(SerialTransport::baud_problem(0), "");
  EXPECT_NE(SerialTransport::baud_problem(12345), "");
}

TEST(SerialTransport, StartErrorsNameTheDeviceAndTheRate) {
  asio::io_context io;
  EXPECT_EQ(start_error(io, "/nonexistent/ttyUSB9", 57600),
            "cannot open serial /nonexistent/ttyUSB9 at 57600 baud: no such file or directory");
  EXPECT_NE(start_error(io, "/dev/null", 57600)
                .find("serial /dev/null at 57600 baud: inappropriate ioctl for device (not a serial device)"),
            std::string::npos);
  Pty pty;
  const std::string bad = start_error(io, pty.slave, 12345);
  EXPECT_EQ(bad.rfind("serial " + pty.slave + " at 12345 baud: not a baud rate", 0), 0u) << bad;
}

TEST(SerialTransport, RawEightNOneWithoutFlowControl) {
  Pty pty;
  // Leave the tty cooked, odd parity, two stop bits, flow control on, as a previous user might.
  const int fd = ::open(pty.slave.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  termios t{};
  ASSERT_EQ(::tcgetattr(fd, &t), 0);
  t.c_lflag |= ICANON | ECHO | ISIG | IEXTEN;
  t.c_iflag |= IXON | IXOFF | IXANY | ICRNL;
  t.c_oflag |= OPOST;
  t.c_cflag = (t.c_cflag & ~CSIZE) | CS7 | PARENB | PARODD | CSTOPB | CRTSCTS;
  ASSERT_EQ(::tcsetattr(fd, TCSANOW, &t), 0);

  asio::io_context io;
  SerialTransport serial(io, pty.slave, 57600);
  serial.start(nullptr, nullptr);
  ASSERT_EQ(::tcgetattr(fd, &t), 0);  // termios belongs to the tty, not to one descriptor
  ::close(fd);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(t.c_cflag & (CREAD | CLOCAL), static_cast<tcflag_t>(CREAD | CLOCAL));
  EXPECT_EQ(t.c_iflag & (IXON | IXOFF | IXANY | ICRNL | INLCR | IGNCR | ISTRIP), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0u);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B57600));
  EXPECT_EQ(::cfgetispeed(&t), static_cast<speed_t>(B57600));
  EXPECT_EQ(serial.status(), "serial " + pty.slave + " 57600 baud");
}

TEST(SerialTransport, BytesBothWaysUnchanged) {
  Pty pty;
  asio::io_context io;
  SerialTransport serial(io, pty.slave, 115200);
  std::vector<std::uint8_t> got;
  serial.start([&](std::span<const std::uint8_t> b) { got.insert(got.end(), b.begin(), b.end()); }, nullptr);
  // Every byte value, including CR, LF, XON/XOFF and 0xFD: raw mode must not touch any.
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(::write(pty.master, all.data(), all.size()), 256);
  ASSERT_TRUE(run_until(io, [&] { return got.size() >= 256; }));
  EXPECT_EQ(got, all);
  EXPECT_TRUE(serial.send(all));
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(run_until(io, [&] {
    const auto r = pty.read_all();
    out.insert(out.end(), r.begin(), r.end());
    return out.size() >= 256 && serial.counters().frames_out == 1;
  }));
  EXPECT_EQ(out, all);
  EXPECT_EQ(serial.counters().bytes_in, 256u);
}

TEST(SerialTransport, AFloodIsDroppedNotQueuedAndNeverBlocks) {
  Pty pty;  // nobody reads the master: the line is stuck
  asio::io_context io;
  SerialTransport serial(io, pty.slave, 115200);
  serial.start(nullptr, nullptr);
  EXPECT_EQ(serial.queue_max_bytes(), 2880u);  // a quarter second at 115200 baud
  const std::vector<std::uint8_t> frame(100, 0x55);
  constexpr int kFrames = 20000;  // 2 MB: far beyond the pty's buffer
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t max_queued = 0;
  for (int i = 0; i < kFrames; ++i) {
    serial.send(frame);
    max_queued = std::max(max_queued, serial.queued_bytes());
    if (i % 50 == 0) io.poll();
  }
  io.poll();
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const SerialCounters& c = serial.counters();
  EXPECT_LE(max_queued, serial.queue_max_bytes());
  EXPECT_GT(c.dropped_full, static_cast<std::uint64_t>(kFrames) / 2);
  EXPECT_EQ(c.frames_out + c.dropped_full + serial.queued_bytes() / frame.size(),
            static_cast<std::uint64_t>(kFrames));
  EXPECT_LT(elapsed_s, 2.0) << "sending must not block on a stuck line";
  EXPECT_TRUE(serial.is_open());
  // The line clears: the queue drains and frames are accepted again.
  ASSERT_TRUE(run_until(io, [&] {
    pty.read_all();
    return serial.queued_bytes() == 0;
  }));
  EXPECT_TRUE(serial.send(frame));
}

TEST(SerialTransport, LostDeviceReopensWithBackoffIndefinitely) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("g2u-serial-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path link = dir / "tty";
  auto point_link_at = [&](const std::string& target) {
    std::filesystem::remove(dir / "tty.new");
    std::filesystem::create_symlink(target, dir / "tty.new");
    std::filesystem::rename(dir / "tty.new", link);
  };
  auto first = std::make_unique<Pty>();
  point_link_at(first->slave);

  asio::io_context io;
  SerialParams p;
  p.reopen_first_us = 20'000;
  p.reopen_max_us = 80'000;
  SerialTransport serial(io, link.string(), 57600, p);
  std::vector<bool> states;
  std::vector<std::uint8_t> got;
  serial.start([&](std::span<const std::uint8_t> b) { got.insert(got.end(), b.begin(), b.end()); },
               [&](bool open) { states.push_back(open); });
  ASSERT_EQ(::write(first->master, "x", 1), 1);
  ASSERT_TRUE(run_until(io, [&] { return !got.empty(); }));

  first.reset();  // unplugged: the slave reads end of file
  ASSERT_TRUE(run_until(io, [&] { return !states.empty(); }));
  EXPECT_EQ(states, std::vector<bool>{false});
  EXPECT_FALSE(serial.is_open());
  EXPECT_FALSE(serial.send(std::vector<std::uint8_t>(10, 1)));
  EXPECT_EQ(serial.counters().dropped_closed, 1u);
  const std::string lost = serial.status();
  EXPECT_EQ(lost.rfind("serial " + link.string() + ": end of file", 0), 0u) << lost;
  EXPECT_NE(lost.find(", reopening in "), std::string::npos) << lost;
  // The link dangles: each attempt fails and the delay doubles 20, 40, 80 ms, then stays at 80.
  ASSERT_TRUE(run_until(io, [&] { return serial.counters().open_failures >= 4; }));
  EXPECT_EQ(serial.next_reopen_delay_us(), 80'000);
  EXPECT_NE(serial.status().find("no such file or directory, reopening in "), std::string::npos)
      << serial.status();

  Pty second;  // plugged back in
  point_link_at(second.slave);
  ASSERT_TRUE(run_until(io, [&] { return states.size() == 2; }));
  EXPECT_EQ(states.back(), true);
  EXPECT_TRUE(serial.is_open());
  EXPECT_EQ(serial.counters().losses, 1u);
  EXPECT_EQ(serial.counters().reopens, 1u);
  EXPECT_EQ(serial.status(), "serial " + link.string() + " 57600 baud");
  EXPECT_EQ(serial.next_reopen_delay_us(), 80'000);  // until the device is heard from
  got.clear();
  ASSERT_EQ(::write(second.master, "y", 1), 1);
  ASSERT_TRUE(run_until(io, [&] { return !got.empty(); }));
  EXPECT_EQ(serial.next_reopen_delay_us(), 20'000);  // it works again: the next loss starts afresh
  EXPECT_TRUE(serial.send(std::vector<std::uint8_t>{1, 2, 3}));
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(run_until(io, [&] {
    const auto r = second.read_all();
    out.insert(out.end(), r.begin(), r.end());
    return out.size() >= 3;
  }));
  EXPECT_EQ(out, (std::vector<std::uint8_t>{1, 2, 3}));
  serial.stop();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace g2u::uav
