// Who may use the console: one policy for the REST API, the dashboard's files and the WebSocket
// handshake (docs/api.md, "Access rules"). Pure: strings in, a decision out; no library types.
//
// - Without a token (the console bound to loopback) only loopback Host names are served, and a
//   browser Origin must be the console's own loopback origin: a page of another site, or a DNS
//   name rebound to 127.0.0.1, can neither fly the drone nor read its state.
// - With a token (required off loopback) every /api request and every WebSocket handshake must
//   carry it; an Origin, where present, must still be the console's own.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace g2u::api {

/// Refused: the HTTP status (401, 403) with the API's error code and message; status 0 = allowed.
struct AccessDecision {
  int status = 0;
  std::string code;
  std::string message;
  bool allowed() const { return status == 0; }
};

/// What the policy reads of a request, the same for the HTTP server and the WebSocket handshake.
/// Empty views stand for absent headers.
struct AccessRequest {
  enum class Kind { api, file, websocket };
  Kind kind = Kind::api;            ///< /api/..., a dashboard file, or the /ws handshake
  std::string_view method = "GET";  ///< "GET", "POST", ... (a handshake is a GET)
  std::string_view host;            ///< Host header
  std::string_view origin;          ///< Origin header
  std::string_view authorization;   ///< Authorization header
  std::string_view query;           ///< the raw query string after '?', percent-encoded
};

class AccessPolicy {
 public:
  /// token: required on /api and the WebSocket when non-empty. http_port: the dashboard's port,
  /// the only port a browser Origin may name (set once the server has bound it).
  explicit AccessPolicy(std::string token = {}, std::uint16_t http_port = 0);

  void set_http_port(std::uint16_t port) { http_port_ = port; }
  bool token_required() const { return !token_.empty(); }

  /// The one decision, in this order: Host (loopback names only without a token), token (api and
  /// websocket: `Authorization: Bearer T` or a `token` query parameter, URL-decoded), Origin (a
  /// state-changing api request or any handshake that carries one must come from the console's own
  /// dashboard origin).
  AccessDecision check(const AccessRequest& r) const;

  /// Whether a Host header (or an origin's host:port) names this machine's loopback
  /// (127.0.0.0/8, localhost, [::1]).
  static bool loopback_host(std::string_view host_header);
  /// Whether a raw query string ("a=1&token=T%2B") carries key=value as one whole parameter, the
  /// value compared after URL-decoding (%XX, and '+' as a space) and in constant time.
  static bool query_has(std::string_view query, std::string_view key, std::string_view value);
  /// URL-decodes one query component: %XX (hex, either case) and '+' as a space; a '%' not followed
  /// by two hex digits stays as it is.
  static std::string url_decode(std::string_view s);

 private:
  /// An Origin header is the console's own: http://HOST:PORT with our port, and a loopback HOST
  /// unless a token guards the console. host_header, when given, must match it too.
  bool own_origin(std::string_view origin, std::string_view host_header) const;
  bool token_given(const AccessRequest& r) const;

  std::string token_;
  std::uint16_t http_port_;
};

}  // namespace g2u::api
