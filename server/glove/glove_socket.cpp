// UDP glove socket on the console's Asio loop.
#include "glove/glove_socket.hpp"

#include <stdexcept>

#include "common/clock.hpp"

namespace g2u::glove {

GloveSocket::GloveSocket(asio::io_context& io, Handler handler) : socket_(io), handler_(std::move(handler)) {}

void GloveSocket::open(const std::string& host, std::uint16_t port) {
  std::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("glove: bad address '" + host + "'");
  const asio::ip::udp::endpoint ep(addr, port);
  socket_.open(ep.protocol(), ec);
  if (!ec) socket_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) socket_.bind(ep, ec);
  if (ec) {
    throw std::runtime_error("glove: cannot bind udp://" + host + ":" + std::to_string(port) + ": " +
                             ec.message());
  }
  socket_.non_blocking(true, ec);
  // A burst of frames must not be lost while the loop does other work.
  socket_.set_option(asio::socket_base::receive_buffer_size(1 << 20), ec);
  receive();
}

void GloveSocket::close() {
  std::error_code ec;
  socket_.close(ec);
}

std::uint16_t GloveSocket::port() const {
  std::error_code ec;
  return socket_.local_endpoint(ec).port();
}

void GloveSocket::send_to(std::string_view datagram, const asio::ip::udp::endpoint& to) {
  std::error_code ec;
  socket_.send_to(asio::buffer(datagram.data(), datagram.size()), to, 0, ec);
  if (ec)
    ++stats_.send_errors;
  else
    ++stats_.sent;
}

void GloveSocket::receive() {
  socket_.async_receive_from(asio::buffer(buffer_), from_, [this](std::error_code ec, std::size_t n) {
    if (ec == asio::error::operation_aborted) return;
    if (ec) {
      // ICMP port-unreachable from an earlier haptic send shows up here on Linux: keep receiving.
      ++stats_.receive_errors;
    } else {
      ++stats_.datagrams;
      stats_.bytes += n;
      handler_(std::string_view(buffer_.data(), n), from_, monotonic_now_us());
    }
    if (socket_.is_open()) receive();
  });
}

}  // namespace g2u::glove
