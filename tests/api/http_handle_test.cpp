// HttpServer::handle (a request served in-process, as the routes' fuzz target does) and the JSON the
// console writes from outside text that is not UTF-8 (a request path, an autopilot's STATUSTEXT).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "api/http_server.hpp"
#include "api/snapshot_json.hpp"

namespace g2u::api {
namespace {

const std::vector<std::pair<std::string, std::string>> kLoopback = {{"Host", "127.0.0.1:8080"}};

TEST(HttpServerHandle, RoutesThroughTheRouterWithTheQueryDecoded) {
  HttpServer http(HttpServer::Options{});
  http.route("GET", "/api/echo/(\\d+)", [](const HttpRequest& req) {
    HttpResponse r;
    r.body = nlohmann::json{{"id", req.params.at(0)}, {"q", req.query_value("q").value_or("")}}.dump();
    return r;
  });
  const HttpResponse r = http.handle("GET", "/api/echo/42?q=a%20b+c#frag", "", kLoopback);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["id"], "42");
  EXPECT_EQ(j["q"], "a b c");
  EXPECT_EQ(http.handle("POST", "/api/echo/42", "", kLoopback).status, 405);
  EXPECT_EQ(http.handle("GET", "/api/echo/x", "", kLoopback).status, 404);
  EXPECT_EQ(http.requests(), 3u);
}

TEST(HttpServerHandle, AppliesTheAccessRules) {
  HttpServer http(HttpServer::Options{});
  http.route("GET", "/api/info", [](const HttpRequest&) { return HttpResponse{}; });
  // A DNS name rebound to 127.0.0.1 is not a loopback Host.
  EXPECT_EQ(http.handle("GET", "/api/info", "", {{"Host", "evil.example:8080"}}).status, 403);
  EXPECT_EQ(http.rejected(), 1u);
}

TEST(HttpServerHandle, AHandlerThatThrowsAnswers500Internal) {
  HttpServer http(HttpServer::Options{});
  http.route("GET", "/api/boom",
             [](const HttpRequest&) -> HttpResponse { throw std::runtime_error("boom"); });
  const HttpResponse r = http.handle("GET", "/api/boom", "", kLoopback);
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(nlohmann::json::parse(r.body)["error"]["code"], "internal");
}

TEST(JsonText, APathThatIsNotUtf8GetsItsErrorAnswer) {
  HttpServer http(HttpServer::Options{});
  const HttpResponse r = http.handle("POST", "/,api/p\x95se/reset", "", kLoopback);  // the fuzzer's input
  EXPECT_EQ(r.status, 404);
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["error"]["code"], "not_found");
}

TEST(JsonText, AnEventQuotingATextThatIsNotUtf8IsValidJson) {
  std::string msg;
  ASSERT_NO_THROW(msg = event_message("autopilot", 5, {{"text", std::string("PreArm: \xff\xfe gyro")}}));
  const auto j = nlohmann::json::parse(msg);
  EXPECT_EQ(j["kind"], "autopilot");
  const std::string text = j["text"];
  EXPECT_EQ(text.rfind("PreArm: ", 0), 0u);
  EXPECT_NE(text.find(" gyro"), std::string::npos);
}

}  // namespace
}  // namespace g2u::api
