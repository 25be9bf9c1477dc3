// The access policy for REST, the dashboard's files and the WebSocket handshake.
#include "api/access_policy.hpp"

#include <gtest/gtest.h>

namespace g2u::api {
namespace {

HttpAccessRequest get(std::string_view path, std::string_view host) {
  return {"GET", path, host, {}, {}, {}};
}

TEST(AccessPolicy, LoopbackNames) {
  for (const char* h : {"localhost", "localhost:8080", "127.0.0.1:8080", "127.9.9.9", "[::1]:8080", "[::1]"})
    EXPECT_TRUE(AccessPolicy::loopback_host(h)) << h;
  for (const char* h : {"evil.example:8080", "10.0.0.2:8080", "127.0.0.1.evil.example:80", "127.0.0.256",
                        "127.1", "127.0.0.1.", "128.0.0.1", "[::2]:8080", ""})
    EXPECT_FALSE(AccessPolicy::loopback_host(h)) << h;
}

TEST(AccessPolicy, QueryParameterMatchesWhole) {
  EXPECT_TRUE(AccessPolicy::query_has("token=abc", "token", "abc"));
  EXPECT_TRUE(AccessPolicy::query_has("x=1&token=abc&y=2", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("token=abcd", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("mytoken=abc", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("token=ab", "token", "abc"));
  EXPECT_FALSE(AccessPolicy::query_has("", "token", "abc"));
}

TEST(AccessPolicy, WithoutATokenOnlyLoopbackHostsAreServed) {
  const AccessPolicy p("", 8080);
  EXPECT_TRUE(p.http(get("/api/state", "127.0.0.1:8080")).allowed());
  EXPECT_TRUE(p.http(get("/", "localhost:8080")).allowed());
  EXPECT_TRUE(p.http(get("/api/state", "")).allowed()) << "HTTP/1.0 without Host";
  const AccessDecision d = p.http(get("/", "rebound.example:8080"));
  EXPECT_EQ(d.status, 403);
  EXPECT_EQ(d.code, "bad_host");
}

TEST(AccessPolicy, TokenGuardsApiButNotTheDashboardFiles) {
  const AccessPolicy p("s3cret", 8080);
  EXPECT_EQ(p.http(get("/api/state", "10.0.0.5:8080")).status, 401);
  EXPECT_EQ(p.http(get("/api/state", "10.0.0.5:8080")).code, "unauthorized");
  EXPECT_TRUE(p.http(get("/index.html", "10.0.0.5:8080")).allowed());
  HttpAccessRequest bearer = get("/api/state", "10.0.0.5:8080");
  bearer.authorization = "Bearer s3cret";
  EXPECT_TRUE(p.http(bearer).allowed());
  bearer.authorization = "Bearer s3cre";
  EXPECT_EQ(p.http(bearer).status, 401);
  HttpAccessRequest query = get("/api/state", "10.0.0.5:8080");
  query.query_token = "s3cret";
  EXPECT_TRUE(p.http(query).allowed());
}

TEST(AccessPolicy, StateChangesNeedTheConsolesOwnOrigin) {
  const AccessPolicy p("", 8080);
  HttpAccessRequest post{"POST", "/api/pose/reset", "127.0.0.1:8080", "http://127.0.0.1:8080", {}, {}};
  EXPECT_TRUE(p.http(post).allowed());
  post.origin = "http://evil.example";
  EXPECT_EQ(p.http(post).code, "bad_origin");
  post.origin = "http://127.0.0.1:9999";
  post.host = "127.0.0.1:9999";
  EXPECT_EQ(p.http(post).code, "bad_origin") << "another port on loopback is another origin";
  post.origin = {};
  EXPECT_TRUE(p.http(post).allowed()) << "no Origin: not a browser's cross-site request";
  HttpAccessRequest get_with_origin = get("/api/state", "127.0.0.1:8080");
  get_with_origin.origin = "http://evil.example";
  EXPECT_TRUE(p.http(get_with_origin).allowed()) << "reads are guarded by Host, not Origin";

  const AccessPolicy guarded("t", 8080);
  HttpAccessRequest remote{"PUT", "/api/config", "console.lan:8080", "http://console.lan:8080", "Bearer t",
                           {}};
  EXPECT_TRUE(guarded.http(remote).allowed()) << "with a token any host name of ours is our origin";
  remote.origin = "http://other.lan:8080";
  EXPECT_EQ(guarded.http(remote).code, "bad_origin");
}

TEST(AccessPolicy, WebSocketHandshake) {
  AccessPolicy p("", 0);
  p.set_http_port(8080);
  EXPECT_TRUE(p.websocket("/ws", "").allowed()) << "a non-browser client sends no Origin";
  EXPECT_TRUE(p.websocket("/ws", "http://127.0.0.1:8080").allowed());
  EXPECT_TRUE(p.websocket("/ws", "http://localhost:8080").allowed());
  EXPECT_EQ(p.websocket("/ws", "http://localhost:8081").status, 403) << "the dashboard's port only";
  EXPECT_EQ(p.websocket("/ws", "http://evil.example:8080").status, 403);
  EXPECT_EQ(p.websocket("/ws", "https://127.0.0.1:8080").status, 403);

  const AccessPolicy guarded("t0k", 8080);
  EXPECT_EQ(guarded.websocket("/ws", "").status, 401);
  EXPECT_EQ(guarded.websocket("/ws?token=t0", "").status, 401);
  EXPECT_TRUE(guarded.websocket("/ws?x=1&token=t0k", "").allowed());
  EXPECT_TRUE(guarded.websocket("/ws?token=t0k", "http://console.lan:8080").allowed());
  EXPECT_EQ(guarded.websocket("/ws?token=t0k", "http://console.lan:9000").status, 403);
}

}  // namespace
}  // namespace g2u::api
