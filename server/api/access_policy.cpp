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

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Equal length and bytes, in time that depends on the length only (the token's bytes do not leak
/// through how soon a wrong guess is refused).
bool equal_constant_time(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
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

std::string AccessPolicy::url_decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && hex_digit(s[i + 1]) >= 0 && hex_digit(s[i + 2]) >= 0) {
      out += static_cast<char>(hex_digit(s[i + 1]) * 16 + hex_digit(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool AccessPolicy::query_has(std::string_view query, std::string_view key, std::string_view value) {
  bool found = false;
  std::size_t start = 0;
  while (start <= query.size()) {
    const auto end = query.find('&', start);
    const std::string_view part = query.substr(start, end == std::string_view::npos ? end : end - start);
    const auto eq = part.find('=');
    if (eq != std::string_view::npos && url_decode(part.substr(0, eq)) == key)
      found = equal_constant_time(url_decode(part.substr(eq + 1)), value) || found;
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return found;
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

bool AccessPolicy::token_given(const AccessRequest& r) const {
  constexpr std::string_view kBearer = "Bearer ";
  if (r.authorization.substr(0, kBearer.size()) == kBearer &&
      equal_constant_time(r.authorization.substr(kBearer.size()), token_))
    return true;
  return query_has(r.query, "token", token_);
}

AccessDecision AccessPolicy::check(const AccessRequest& r) const {
  using Kind = AccessRequest::Kind;
  const bool ws = r.kind == Kind::websocket;
  if (!token_required() && !r.host.empty() && !loopback_host(r.host)) {
    return refuse(403, "bad_host",
                  "this console serves loopback names only (Host: " + std::string(r.host) + ")");
  }
  if (r.kind != Kind::file && token_required() && !token_given(r)) {
    return refuse(401, "unauthorized",
                  ws ? "a token is required: /ws?token=TOKEN"
                     : "a token is required: Authorization: Bearer TOKEN or ?token=TOKEN");
  }
  // A browser page of another site must not change the console's state, nor read the live state
  // over a WebSocket (browsers do not apply CORS to it): a request that carries an Origin must
  // come from the dashboard's own. Plain reads are guarded by Host (and the browser's CORS).
  if (ws) {
    // The page and the WebSocket are on one host name, the WebSocket on its own port.
    constexpr std::string_view kScheme = "http://";
    const bool same_host =
        r.host.empty() || (r.origin.substr(0, kScheme.size()) == kScheme &&
                           host_part(r.origin.substr(kScheme.size())) == host_part(r.host));
    if (!r.origin.empty() && (!own_origin(r.origin, {}) || !same_host))
      return refuse(403, "bad_origin", "the WebSocket must be opened from the console's own origin");
    return {};
  }
  const bool changes_state = r.method == "POST" || r.method == "PUT" || r.method == "DELETE";
  if (r.kind == Kind::api && changes_state && !r.origin.empty() &&
      (r.host.empty() || !own_origin(r.origin, r.host))) {
    return refuse(403, "bad_origin", "a state-changing request must come from the console's own origin");
  }
  return {};
}

}  // namespace g2u::api
