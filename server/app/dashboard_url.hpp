// Where an operator opens the dashboard (g2u serve's startup lines, --open): the address on this
// machine, and when bound off loopback the addresses a phone or tablet on the same network uses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace g2u::app {

/// The dashboard's URL at `host`:`port`, with ?token= when the console has one. An IPv6 host is
/// bracketed; a wildcard host (0.0.0.0, ::, empty) becomes 127.0.0.1.
std::string dashboard_url(const std::string& host, std::uint16_t port, const std::string& token);

/// The machine's non-loopback IPv4 addresses, up interfaces only, in interface order (getifaddrs).
std::vector<std::string> lan_addresses();

/// The dashboard URLs other devices on the network can use: every LAN address when bound to a
/// wildcard, the bound host itself when it is not loopback; none on loopback.
std::vector<std::string> network_urls(const std::string& host, std::uint16_t port, const std::string& token,
                                      const std::vector<std::string>& lan);

/// Starts `opener URL` (xdg-open) detached, its output to /dev/null. Returns "" when started, else
/// why not (the opener is not installed, or could not be started).
std::string open_in_browser(const std::string& url, const std::string& opener = "xdg-open");

}  // namespace g2u::app
