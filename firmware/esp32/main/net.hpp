// Wi-Fi station (credentials from NVS, seeded from menuconfig) and the UDP socket to the console.
#pragma once

#include <cstddef>
#include <cstdint>

namespace g2u::esp32 {

/// Initialises NVS, joins the configured network (retries forever in the background).
void wifi_start();
/// True while associated with an IP address.
bool wifi_connected();

class ConsoleLink {
 public:
  /// Resolves CONFIG_G2U_CONSOLE_HOST and opens a non-blocking UDP socket. False on failure.
  bool open(const char* host, std::uint16_t port);
  /// Sends one datagram to the console (drops silently when the network is down).
  void send(const char* data, std::size_t len);
  /// Non-blocking receive of one datagram from anyone; returns its length or 0.
  std::size_t poll(char* buf, std::size_t cap);

 private:
  int fd_ = -1;
  std::uint8_t addr_[16] = {};  ///< struct sockaddr_in, kept opaque here
};

}  // namespace g2u::esp32
