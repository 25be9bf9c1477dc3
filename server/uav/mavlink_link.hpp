// MAVLink v2 to PX4/ArduPilot as a UAV link: the pure GcsProtocol on Asio UDP or serial transports.
//
// Connection strings follow MAVSDK: mavlink:udp://[HOST]:PORT (listen; replies go to the last
// sender), mavlink:udpout://HOST:PORT (send to), mavlink:serial:///dev/ttyUSB0:57600 (raw 8N1,
// no flow control; a lost device is reopened with back-off: uav/serial_transport.hpp).
#pragma once

#include <memory>
#include <string>

#include <asio/io_context.hpp>

#include "uav/uav_link.hpp"

namespace g2u::uav {

/// What a connection string asks for; parse_connection throws std::invalid_argument with a clear
/// message on a malformed string, or a baud rate the system does not support (naming device and rate).
struct MavlinkEndpoint {
  enum class Kind { udp_listen, udp_out, serial } kind = Kind::udp_listen;
  std::string host;        ///< udp: address ("0.0.0.0" when empty for listen)
  std::uint16_t port = 0;  ///< udp port
  std::string device;      ///< serial device path
  unsigned baud = 57600;   ///< serial baud rate (57600 when the string has none)
};
MavlinkEndpoint parse_connection(const std::string& text);

std::unique_ptr<UavLink> make_mavlink_link(asio::io_context& io, const std::string& connection);

}  // namespace g2u::uav
