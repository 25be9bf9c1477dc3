// HTTP server for the REST API and the dashboard's files: access rules, limits and JSON errors.
//
// cpp-httplib stays behind this header. Handlers run on the server's worker threads; a handler
// that touches console state must hand the work to the event loop (app::Engine::call does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace g2u::api {

struct HttpRequest {
  std::string method;               ///< "GET", "POST", ...
  std::string path;                 ///< without the query
  std::vector<std::string> params;  ///< regex captures of the route pattern
  std::multimap<std::string, std::string> query;
  std::string body;

  /// The first value of query parameter `key`, if present.
  std::optional<std::string> query_value(const std::string& key) const;
};

struct HttpResponse {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
};

/// The API's error shape: {"error":{"code":...,"message":...,"field":...}} with a 4xx/5xx status.
HttpResponse json_error(int status, std::string_view code, std::string_view message,
                        std::string_view field = {});

/// A file the server can serve at a path (the embedded dashboard, or --web-root).
struct StaticFile {
  std::string content_type;
  std::string data;
};

class HttpServer {
 public:
  struct Options {
    std::string host = "127.0.0.1";
    std::uint16_t port = 8080;  ///< 0 = any free port (see port())
    /// Required on every /api request when non-empty (bound off loopback):
    /// `Authorization: Bearer TOKEN` or `?token=TOKEN`.
    std::string token;
    std::size_t max_body_bytes = 256 * 1024;
    int worker_threads = 4;
  };
  using Handler = std::function<HttpResponse(const HttpRequest&)>;
  /// Looks up a static file by request path ("/" -> index.html is the lookup's business).
  using FileLookup = std::function<std::optional<StaticFile>(std::string_view path)>;

  explicit HttpServer(Options options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Adds a route. pattern is an ECMAScript regex over the whole path; captures become params.
  void route(const std::string& method, const std::string& pattern, Handler handler);
  void set_files(FileLookup lookup);
  /// Serves one request in-process through the same access rules, router and error shapes as a
  /// request on the socket, without start() (the access policy then knows no port). target is the
  /// request line's target, percent-encoded ("/api/x?a=1"), split and decoded as cpp-httplib does;
  /// headers as a client sends them (Host, Origin, Authorization). Any thread; blocks like a worker
  /// thread. Used by the fuzz target of the routes (tests/fuzz/http_routes_fuzz.cpp).
  HttpResponse handle(const std::string& method, const std::string& target, const std::string& body,
                      const std::vector<std::pair<std::string, std::string>>& headers = {});
  /// Binds (throws std::runtime_error naming the address on failure) and serves on a thread.
  void start();
  void stop();
  std::uint16_t port() const;
  bool bound_to_loopback() const;
  /// Counters for /api/state health.
  std::uint64_t requests() const;
  std::uint64_t rejected() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace g2u::api
