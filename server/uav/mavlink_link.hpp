// MAVLink v2 to PX4/ArduPilot as a UAV link: the pure GcsProtocol on Asio UDP or serial transports.
//
// Connection strings follow MAVSDK: mavlink:udp://[HOST]:PORT (listen; replies go to the last
// sender), mavlink:udpout://HOST:PORT (send to), mavlink:serial:///dev/ttyUSB0:57600 (raw 8N1,
// no flow control; a lost device is reopened with back-off: uav/serial_transport.hpp). With a key,
// every frame sent is signed and every frame received is verified (mavlink/signing.hpp) before the
// protocol sees it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <asio/io_context.hpp>

#include "uav/mavlink/signing.hpp"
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

/// MAVLink message signing on a link (docs/mavlink.md "Signing"): off without a key.
struct MavlinkSigningOptions {
  std::optional<mavlink::SigningKey> key;  ///< the shared secret; never logged or served
  bool accept_unsigned = false;            ///< pass unsigned frames on (counted) instead of ignoring them
};

/// Reads a signing key file: 64 hex digits (the 32-byte secret), whitespace around them allowed.
/// Throws std::runtime_error naming the file, never quoting its contents, when it cannot be read, is
/// not a regular file, gives group or others any access (chmod 600), or is malformed.
mavlink::SigningKey load_signing_key_file(const std::string& path);

/// The signing timestamp of the system clock now (10 us since 2015-01-01 00:00:00 UTC).
std::uint64_t signing_now();

std::unique_ptr<UavLink> make_mavlink_link(asio::io_context& io, const std::string& connection,
                                           const MavlinkSigningOptions& signing = {});

}  // namespace g2u::uav
