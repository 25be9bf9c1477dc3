// Fuzz target: the REST routes of `g2u serve` (app/routes.cpp, app/session_routes.cpp) with
// arbitrary request targets, query strings and JSON bodies, through the real router and access
// rules (api::HttpServer::handle, no socket) into one real Engine (simulator, recording to a
// temporary database) whose loop runs on its own thread, as in `g2u serve`.
//
// The input is "METHOD TARGET\nBODY": the first line is the request line without the version
// (TARGET percent-encoded, query included); everything after the first newline is the body.
//
// Checks, against docs/openapi.json (the contract): every answer's status is one the document
// lists for that operation (or, for a path no route has, one of its x-unrouted answers); a JSON
// answer parses; an error answer is the ErrorBody ({"error":{"code","message"}}); no handler lets
// an exception escape (the server would turn it into 500 "internal").
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/http_server.hpp"
#include "app/config.hpp"
#include "app/engine.hpp"
#include "app/routes.hpp"
#include "app/session_routes.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

using g2u::fuzz::check;
using nlohmann::json;
namespace fs = std::filesystem;
namespace app = g2u::app;

// One documented operation: its path template's segments, its method and the statuses it lists.
struct Operation {
  std::vector<std::string> segments;
  std::string method;
  std::set<int> statuses;
};

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t at = 1;
  while (at <= path.size()) {
    const std::size_t slash = path.find('/', at);
    out.push_back(path.substr(at, slash == std::string::npos ? std::string::npos : slash - at));
    if (slash == std::string::npos) break;
    at = slash + 1;
  }
  return out;
}

// A template segment against a path segment; the parameters as the router's patterns take them.
bool segment_matches(const std::string& t, const std::string& s) {
  if (t == "{id}") return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  if (t == "{step}")
    return !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos;
  if (t == "{file}") return !s.empty();
  return t == s;
}

bool path_matches(const Operation& op, const std::vector<std::string>& segments) {
  if (op.segments.size() != segments.size()) return false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (!segment_matches(op.segments[i], segments[i])) return false;
  }
  return true;
}

std::set<int> statuses_of(const json& responses) {
  std::set<int> out;
  for (const auto& [k, v] : responses.items()) out.insert(std::atoi(k.c_str()));
  return out;
}

struct Harness {
  fs::path dir;
  std::vector<Operation> operations;
  std::set<int> unrouted;
  std::unique_ptr<app::Engine> engine;
  std::unique_ptr<g2u::api::HttpServer> http;
  std::thread loop;

  Harness() {
    std::ifstream doc(G2U_SOURCE_DIR "/docs/openapi.json");
    const json openapi = json::parse(doc);
    for (const auto& [path, item] : openapi.at("paths").items()) {
      if (path == "/ws") continue;  // the WebSocket's own port, not this server
      for (const auto& [method, op] : item.items()) {
        if (!op.is_object() || !op.contains("responses")) continue;
        std::string m = method;
        for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        operations.push_back({split_path(path), m, statuses_of(op.at("responses"))});
      }
    }
    unrouted = statuses_of(openapi.at("x-unrouted").at("responses"));

    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/g2u-http-fuzz-XXXXXX";
    check(::mkdtemp(templ.data()) != nullptr, "cannot make a temporary directory");
    dir = templ;
    app::ServeOptions o;
    o.http_port = 0;
    o.ws_port = 0;
    o.glove_host = "127.0.0.1";
    o.glove_port = 0;
    o.db_path = (dir / "sessions.db").string();
    o.data_dir = dir.string();
    engine = std::make_unique<app::Engine>(o, app::default_config());
    engine->start();
    loop = std::thread([this] { engine->run(); });
    http = std::make_unique<g2u::api::HttpServer>(g2u::api::HttpServer::Options{});
    app::register_routes(*http, *engine);
    app::register_session_routes(*http, *engine);
  }

  void shutdown() {
    engine->stop();
    if (loop.joinable()) loop.join();
    http.reset();
    engine.reset();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

Harness* harness = nullptr;

void stop_harness() {
  if (harness != nullptr) harness->shutdown();
}

void check_answer(const Harness& h, const std::string& method, const std::string& path,
                  const g2u::api::HttpResponse& r) {
  const std::vector<std::string> segments = split_path(path);
  bool path_known = false;
  const Operation* op = nullptr;
  for (const Operation& o : h.operations) {
    if (!path_matches(o, segments)) continue;
    path_known = true;
    if (o.method == method) op = &o;
  }
  const bool api = path.rfind("/api/", 0) == 0;
  const std::set<int>& allowed = op != nullptr && (api || r.status == 200) ? op->statuses : h.unrouted;
  check(allowed.count(r.status) == 1, "%s %s: status %d is not documented (%s)", method.c_str(), path.c_str(),
        r.status, op != nullptr ? "operation" : (path_known ? "known path, other method" : "unrouted"));
  if (r.content_type != "application/json") return;
  const json body = json::parse(r.body, nullptr, false);
  check(!body.is_discarded(), "%s %s: the JSON answer does not parse", method.c_str(), path.c_str());
  if (r.status < 400) return;
  check(body.is_object() && body.contains("error") && body["error"].is_object() &&
            body["error"].contains("code") && body["error"]["code"].is_string() &&
            body["error"].contains("message") && body["error"]["message"].is_string(),
        "%s %s: error answer %d is not an ErrorBody", method.c_str(), path.c_str(), r.status);
  check(body["error"]["code"] != "internal", "%s %s: a handler threw: %s", method.c_str(), path.c_str(),
        body["error"]["message"].get<std::string>().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  harness = new Harness();  // lives until exit: the loop thread stops in stop_harness
  std::atexit(stop_harness);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = g2u::fuzz::as_text(data, size);
  const std::size_t eol = text.find('\n');
  const std::string_view line = text.substr(0, eol);
  const std::string body(eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1));
  const std::size_t space = line.find(' ');
  if (space == std::string_view::npos) return 0;
  const std::string method(line.substr(0, space));
  const std::string target(line.substr(space + 1));
  // What cpp-httplib's server would refuse before a handler sees it: an unknown method, a target
  // that is not a path, a body over the limit (413), a request line over 8 KiB (414).
  static const std::set<std::string> methods = {"GET", "POST", "PUT", "DELETE", "PATCH"};
  if (methods.count(method) == 0 || target.empty() || target[0] != '/') return 0;
  if (body.size() > g2u::api::HttpServer::Options{}.max_body_bytes || line.size() > 8192) return 0;
  const g2u::api::HttpResponse r = harness->http->handle(method, target, body, {{"Host", "127.0.0.1:8080"}});
  // The path the router saw is the target up to '?' or '#', percent-decoded: compare with the
  // document only where decoding changes nothing.
  const std::string path = target.substr(0, target.find_first_of("?#"));
  if (path.find('%') == std::string::npos) check_answer(*harness, method, path, r);
  return 0;
}
