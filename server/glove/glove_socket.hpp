// UDP socket the console receives glove frames on and sends haptic datagrams from (docs/protocol.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <asio/io_context.hpp>
#include <asio/ip/udp.hpp>

#include "g2u/types.hpp"

namespace g2u::glove {

class GloveSocket {
 public:
  /// Called on the loop thread for every datagram, with the console time read on arrival.
  using Handler =
      std::function<void(std::string_view datagram, const asio::ip::udp::endpoint& from, TimeUs now_us)>;
  struct Stats {
    std::uint64_t datagrams = 0;
    std::uint64_t bytes = 0;
    std::uint64_t receive_errors = 0;
    std::uint64_t sent = 0;
    std::uint64_t send_errors = 0;
  };

  GloveSocket(asio::io_context& io, Handler handler);
  /// Binds host:port (port 0 = any). Throws std::runtime_error naming the address on failure.
  void open(const std::string& host, std::uint16_t port);
  void close();
  std::uint16_t port() const;
  /// Sends one datagram without blocking (UDP send on a non-blocking socket; drops on EAGAIN).
  void send_to(std::string_view datagram, const asio::ip::udp::endpoint& to);
  const Stats& stats() const { return stats_; }

 private:
  void receive();

  asio::ip::udp::socket socket_;
  Handler handler_;
  asio::ip::udp::endpoint from_;
  // Larger than the protocol's 1400-byte limit so an oversized datagram is seen (and rejected by
  // the decoder as oversized) rather than silently truncated.
  std::array<char, 4096> buffer_{};
  Stats stats_;
};

}  // namespace g2u::glove
