// The one access policy of the REST API, the dashboard's files and the WebSocket handshake
// (api/access_policy.hpp): a table over loopback and off-loopback consoles, with and without the
// token, good and bad Host and Origin, for HTTP and the WebSocket alike.
#include "api/access_policy.hpp"

#include <gtest/gtest.h>

namespace g2u::api {
namespace {

using Kind = AccessRequest::Kind;

TEST(AccessPolicy, LoopbackNames) {
  for (const char* h : {"localhost", "localhost:8080", "127.0.0.1:8080", "127.9.9.9", "[::1]:8080", "[::1]"})
    EXPECT_TRUE(AccessPolicy::loopback_host(h)) << h;
  for (const char* h : {"evil.example:8080", "10.0.0.2:8080", "127.0.0.1.evil.example:80", "127.0.0.256",
                        "127.1", "127.0.0.1.", "128.0.0.1", "[::2]:8080", ""})
    EXPECT_FALSE(AccessPolicy::loopback_host(h)) << h;
}

TEST(AccessPolicy, QueryParametersAreMatchedWholeAndUrlDecoded) {
  EXPECT_TRUE(AccessPolicy::query_has("token=abc", "token", "abc"));
  EXPECT_TRUE(AccessPolicy::query_has("x=1&token=abc&y=2", "token", "abc"));
  EXPECT_TRUE(AccessPolicy::query_has("token=a%2Bb%2fc", "token", "a+b/c"));
  EXPECT_TRUE(AccessPolicy::query_has("tok%65n=a+b", "token", "a b"));
  EXPECT_TRUE(AccessPolicy::query_has("token=bad&token=abc", "token", "abc")) << "any of them";
  EXPECT_FALSE(AccessPolicy::query_has("token=abcd", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("mytoken=abc", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("token=ab", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("token", "token", ""));
  EXPECT_FALSE(AccessPolicy::query_has("", "token", "abc"));
  EXPECT_EQ(AccessPolicy::url_decode("%zz%4"), "%zz%4") << "a broken escape stays as it is";
  EXPECT_EQ(AccessPolicy::url_decode("%41%62+%"), "Ab %");
}

// One row: a console (token or none), a request, the expected status (0 = allowed) and code.
struct Row {
  const char* what;
  const char* token;  ///< "" = the console is on loopback, no token
  Kind kind;
  const char* method;
  const char* host;
  const char* origin;
  const char* authorization;
  const char* query;
  int status;
  const char* code;
};

// The dashboard is on port 8080 (the WebSocket on 8081: its Host names 8081, its Origin 8080).
const Row kRows[] = {
    // Loopback console, no token: Host must be a loopback name; Origin, when sent, our own.
    {"loopback GET state", "", Kind::api, "GET", "127.0.0.1:8080", "", "", "", 0, ""},
    {"loopback GET, HTTP/1.0 without Host", "", Kind::api, "GET", "", "", "", "", 0, ""},
    {"loopback file via localhost", "", Kind::file, "GET", "localhost:8080", "", "", "", 0, ""},
    {"loopback GET from a rebound name", "", Kind::api, "GET", "rebound.example:8080", "", "", "", 403,
     "bad_host"},
    {"loopback file from a rebound name", "", Kind::file, "GET", "rebound.example:8080", "", "", "", 403,
     "bad_host"},
    {"loopback GET from a 127. prefixed name", "", Kind::api, "GET", "127.0.0.1.evil.example:8080", "", "",
     "", 403, "bad_host"},
    {"loopback POST from our page", "", Kind::api, "POST", "127.0.0.1:8080", "http://127.0.0.1:8080", "", "",
     0, ""},
    {"loopback POST from another site", "", Kind::api, "POST", "127.0.0.1:8080", "http://evil.example", "",
     "", 403, "bad_origin"},
    {"loopback POST from another loopback port", "", Kind::api, "POST", "127.0.0.1:9999",
     "http://127.0.0.1:9999", "", "", 403, "bad_origin"},
    {"loopback POST whose Origin is not its Host", "", Kind::api, "POST", "127.0.0.1:8080",
     "http://localhost:8080", "", "", 403, "bad_origin"},
    {"loopback POST without Origin (not a browser)", "", Kind::api, "POST", "127.0.0.1:8080", "", "", "", 0,
     ""},
    {"loopback GET with a foreign Origin (reads: Host and CORS)", "", Kind::api, "GET", "127.0.0.1:8080",
     "http://evil.example", "", "", 0, ""},
    {"loopback ws, no Origin", "", Kind::websocket, "GET", "127.0.0.1:8081", "", "", "", 0, ""},
    {"loopback ws from our page", "", Kind::websocket, "GET", "127.0.0.1:8081", "http://127.0.0.1:8080", "",
     "", 0, ""},
    {"loopback ws from localhost page", "", Kind::websocket, "GET", "localhost:8081", "http://localhost:8080",
     "", "", 0, ""},
    {"loopback ws from another site", "", Kind::websocket, "GET", "127.0.0.1:8081",
     "http://evil.example:8080", "", "", 403, "bad_origin"},
    {"loopback ws from another port", "", Kind::websocket, "GET", "127.0.0.1:8081", "http://localhost:8081",
     "", "", 403, "bad_origin"},
    {"loopback ws over https origin", "", Kind::websocket, "GET", "127.0.0.1:8081", "https://127.0.0.1:8080",
     "", "", 403, "bad_origin"},
    {"loopback ws from a rebound name", "", Kind::websocket, "GET", "rebound.example:8081", "", "", "", 403,
     "bad_host"},
    {"loopback ws from a rebound page", "", Kind::websocket, "GET", "rebound.example:8081",
     "http://rebound.example:8080", "", "", 403, "bad_host"},

    // Off loopback, with a token: every /api request and handshake carries it; Origin still ours.
    {"remote GET without token", "t0k+/=", Kind::api, "GET", "10.0.0.5:8080", "", "", "", 401,
     "unauthorized"},
    {"remote file without token", "t0k+/=", Kind::file, "GET", "10.0.0.5:8080", "", "", "", 0, ""},
    {"remote GET with bearer", "t0k+/=", Kind::api, "GET", "10.0.0.5:8080", "", "Bearer t0k+/=", "", 0, ""},
    {"remote GET with a wrong bearer", "t0k+/=", Kind::api, "GET", "10.0.0.5:8080", "", "Bearer t0k+/", "",
     401, "unauthorized"},
    {"remote GET with a basic header", "t0k+/=", Kind::api, "GET", "10.0.0.5:8080", "", "Basic t0k+/=", "",
     401, "unauthorized"},
    {"remote GET with the token encoded", "t0k+/=", Kind::api, "GET", "console.lan:8080", "", "",
     "token=t0k%2B%2F%3D", 0, ""},
    {"remote GET with the token unencoded (+ is a space)", "t0k+/=", Kind::api, "GET", "console.lan:8080", "",
     "", "token=t0k+/=", 401, "unauthorized"},
    {"remote GET with a wrong token", "t0k+/=", Kind::api, "GET", "console.lan:8080", "", "", "token=t0k",
     401, "unauthorized"},
    {"remote PUT from our page", "t0k+/=", Kind::api, "PUT", "console.lan:8080", "http://console.lan:8080",
     "Bearer t0k+/=", "", 0, ""},
    {"remote PUT from another site", "t0k+/=", Kind::api, "PUT", "console.lan:8080", "http://other.lan:8080",
     "Bearer t0k+/=", "", 403, "bad_origin"},
    {"remote PUT from our name on another port", "t0k+/=", Kind::api, "PUT", "console.lan:9000",
     "http://console.lan:9000", "Bearer t0k+/=", "", 403, "bad_origin"},
    {"remote ws without token", "t0k+/=", Kind::websocket, "GET", "console.lan:8081", "", "", "", 401,
     "unauthorized"},
    {"remote ws with the token encoded", "t0k+/=", Kind::websocket, "GET", "console.lan:8081", "", "",
     "x=1&token=t0k%2B%2F%3D", 0, ""},
    {"remote ws with a wrong token", "t0k+/=", Kind::websocket, "GET", "console.lan:8081", "", "",
     "token=t0k%2B", 401, "unauthorized"},
    {"remote ws with bearer (non-browser)", "t0k+/=", Kind::websocket, "GET", "console.lan:8081", "",
     "Bearer t0k+/=", "", 0, ""},
    {"remote ws from our page", "t0k+/=", Kind::websocket, "GET", "console.lan:8081",
     "http://console.lan:8080", "", "token=t0k%2B%2F%3D", 0, ""},
    {"remote ws from another site", "t0k+/=", Kind::websocket, "GET", "console.lan:8081",
     "http://evil.example:8080", "", "token=t0k%2B%2F%3D", 403, "bad_origin"},
    {"remote ws from our name, wrong port", "t0k+/=", Kind::websocket, "GET", "console.lan:8081",
     "http://console.lan:9000", "", "token=t0k%2B%2F%3D", 403, "bad_origin"},
    {"remote ws, token checked before Origin", "t0k+/=", Kind::websocket, "GET", "console.lan:8081",
     "http://evil.example:8080", "", "", 401, "unauthorized"},
};

TEST(AccessPolicy, OneTableForHttpAndWebSocket) {
  for (const Row& row : kRows) {
    const AccessPolicy policy(row.token, 8080);
    AccessRequest r;
    r.kind = row.kind;
    r.method = row.method;
    r.host = row.host;
    r.origin = row.origin;
    r.authorization = row.authorization;
    r.query = row.query;
    const AccessDecision d = policy.check(r);
    EXPECT_EQ(d.status, row.status) << row.what << ": " << d.code << " " << d.message;
    EXPECT_EQ(d.code, row.code) << row.what;
    if (!d.allowed()) {
      EXPECT_FALSE(d.message.empty()) << row.what;
    }
    if (row.token[0] != '\0') {
      EXPECT_EQ(d.message.find(row.token), std::string::npos) << row.what << ": the token is never echoed";
    }
  }
}

TEST(AccessPolicy, TheDashboardPortIsSetOnceBound) {
  AccessPolicy p("", 0);
  AccessRequest ws;
  ws.kind = Kind::websocket;
  ws.host = "127.0.0.1:8081";
  ws.origin = "http://127.0.0.1:8080";
  EXPECT_EQ(p.check(ws).code, "bad_origin") << "before the port is known no origin is ours";
  p.set_http_port(8080);
  EXPECT_TRUE(p.check(ws).allowed());
}

}  // namespace
}  // namespace g2u::api
