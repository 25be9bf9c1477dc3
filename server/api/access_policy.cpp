// The console's access policy (access_policy.hpp): token, loopback Host, same origin.
#include "api/access_policy.hpp"

namespace g2u::api {

namespace {

/// "host:port" or "[v6]:port" -> the host part.
std::string_view host_part(std::string_view host_header) {
  if (!host_header.empty() && host_header.front() == '[') {
    const auto end = host_header.find(']');
    return end == std::string_view::npos ? host_header : host_header.substr(0, end + 1);
  }
  const auto colon = host_header.rfind(':');
  return colon == std::string_view::npos ? host_header : host_header.substr(0, colon);
}

/// A dotted IPv4 address in 127.0.0.0/8: four decimal octets. Not a name that starts with "127."
/// ("127.0.0.1.attacker.example" resolves wherever its owner likes).
bool loopback_ipv4(std::string_view h) {
  int octets = 0;
  std::size_t i = 0;
  while (i <= h.size()) {
    std::size_t j = i;
    int value = 0;
    while (j < h.size() && h[j] >= '0' && h[j] <= '9' && j - i < 3) value = value * 10 + (h[j++] - '0');
    if (j == i || value > 255 || (octets == 0 && value != 127)) return false;
    ++octets;
    if (j == h.size()) return octets == 4;
    if (h[j] != '.' || octets == 4) return false;
    i = j + 1;
  }
  return false;
}

AccessDecision refuse(int status, std::string code, std::string message) {
  return {status, std::move(code), std::move(message)};
}

}  // namespace

AccessPolicy::AccessPolicy(std::string token, std::uint16_t http_port)
    : token_(std::move(token)), http_port_(http_port) {}

bool AccessPolicy::loopback_host(std::string_view host_header) {
  const std::string_view h = host_part(host_header);
  return h == "localhost" || h == "[::1]" || loopback_ipv4(h);
}

bool AccessPolicy::query_has(std::string_view query, std::string_view key, std::string_view value) {
  std::size_t start = 0;
  while (start <= query.size()) {
    const auto end = query.find('&', start);
    const std::string_view part = query.substr(start, end == std::string_view::npos ? end : end - start);
    if (part.size() == key.size() + 1 + value.size() && part.substr(0, key.size()) == key &&
        part[key.size()] == '=' && part.substr(key.size() + 1) == value) {
      return true;
    }
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return false;
}

bool AccessPolicy::own_origin(std::string_view origin, std::string_view host_header) const {
  constexpr std::string_view kScheme = "http://";
  if (origin.substr(0, kScheme.size()) != kScheme) return false;
  const std::string_view host_port = origin.substr(kScheme.size());
  if (!host_header.empty() && host_port != host_header) return false;
  // Without a token only loopback names count: an attacker's DNS name rebound to 127.0.0.1 must
  // not pass as our origin.
  if (!token_required() && !loopback_host(host_port)) return false;
  const std::string_view port = host_port.substr(host_part(host_port).size());
  return port == ":" + std::to_string(http_port_) || (port.empty() && http_port_ == 80);
}

AccessDecision AccessPolicy::http(const HttpAccessRequest& r) const {
  if (!token_required() && !r.host.empty() && !loopback_host(r.host)) {
    return refuse(403, "bad_host",
                  "this console serves loopback names only (Host: " + std::string(r.host) + ")");
  }
  const bool api = r.path.substr(0, 5) == "/api/";
  if (api && token_required() && r.authorization != "Bearer " + token_ && r.query_token != token_) {
    return refuse(401, "unauthorized", "a token is required: Authorization: Bearer TOKEN or ?token=TOKEN");
  }
  const bool changes_state = r.method == "POST" || r.method == "PUT" || r.method == "DELETE";
  if (changes_state && !r.origin.empty() && (r.host.empty() || !own_origin(r.origin, r.host))) {
    return refuse(403, "bad_origin", "a state-changing request must come from the console's own origin");
  }
  return {};
}

AccessDecision AccessPolicy::websocket(std::string_view resource, std::string_view origin) const {
  if (token_required()) {
    const auto q = resource.find('?');
    if (q == std::string_view::npos || !query_has(resource.substr(q + 1), "token", token_)) {
      return refuse(401, "unauthorized", "a token is required: /ws?token=TOKEN");
    }
  }
  // A browser page of another site must not read the live state (cross-site WebSocket): a
  // handshake that carries an Origin must come from the dashboard's own origin.
  if (!origin.empty() && !own_origin(origin, {})) {
    return refuse(403, "bad_origin", "the WebSocket must be opened from the console's own origin");
  }
  return {};
}

}  // namespace g2u::api
