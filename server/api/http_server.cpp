// HTTP server on cpp-httplib: access rules (token, same origin, loopback Host), limits, routing.
#include "api/http_server.hpp"

#include "api/access_policy.hpp"

#include <atomic>
#include <chrono>
#include <regex>
#include <stdexcept>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace g2u::api {

std::optional<std::string> HttpRequest::query_value(const std::string& key) const {
  auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

HttpResponse json_error(int status, std::string_view code, std::string_view message, std::string_view field) {
  nlohmann::json err = {{"code", code}, {"message", message}};
  if (!field.empty()) err["field"] = field;
  HttpResponse r;
  r.status = status;
  // The message may quote the request (its path, a query value): bytes that are not UTF-8 are
  // replaced, not thrown over (dump() throws type_error 316, which answered 500 instead of 4xx).
  r.body = nlohmann::json{{"error", err}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

namespace {

struct Route {
  std::string method;
  std::regex pattern;
  std::string pattern_text;
  HttpServer::Handler handler;
};

bool is_loopback_address(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

void write(httplib::Response& res, const HttpResponse& r) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  res.set_content(r.body, r.content_type);
}

}  // namespace

struct HttpServer::Impl {
  Options options;
  httplib::Server server;
  std::vector<Route> routes;
  FileLookup files;
  std::thread thread;
  std::uint16_t port = 0;
  AccessPolicy policy;
  std::atomic<std::uint64_t> requests{0};
  std::atomic<std::uint64_t> rejected{0};

  // Access rules shared by every request (api/access_policy.hpp); an error response when refused.
  std::optional<HttpResponse> check_access(const httplib::Request& req) const {
    const std::string host = req.get_header_value("Host");
    const std::string origin = req.get_header_value("Origin");
    const std::string authorization = req.get_header_value("Authorization");
    const auto q = req.target.find('?');
    AccessRequest r;
    r.kind = req.path.rfind("/api/", 0) == 0 ? AccessRequest::Kind::api : AccessRequest::Kind::file;
    r.method = req.method;
    r.host = host;
    r.origin = origin;
    r.authorization = authorization;
    if (q != std::string::npos) r.query = std::string_view(req.target).substr(q + 1);
    const AccessDecision d = policy.check(r);
    if (d.allowed()) return std::nullopt;
    return json_error(d.status, d.code, d.message);
  }

  void dispatch(const httplib::Request& req, httplib::Response& res) {
    ++requests;
    if (auto refused = check_access(req)) {
      ++rejected;
      write(res, *refused);
      return;
    }
    bool path_matched = false;
    for (const Route& r : routes) {
      std::smatch m;
      if (!std::regex_match(req.path, m, r.pattern)) continue;
      path_matched = true;
      if (r.method != req.method) continue;
      HttpRequest hr;
      hr.method = req.method;
      hr.path = req.path;
      for (std::size_t i = 1; i < m.size(); ++i) hr.params.push_back(m[i].str());
      for (const auto& [k, v] : req.params) hr.query.emplace(k, v);
      hr.body = req.body;
      write(res, r.handler(hr));
      return;
    }
    if (path_matched) {
      ++rejected;
      write(res, json_error(405, "method_not_allowed", req.method + " is not allowed on " + req.path));
      return;
    }
    if (req.method == "GET" && req.path.rfind("/api/", 0) != 0 && files) {
      if (auto f = files(req.path)) {
        res.status = 200;
        res.set_header("Cache-Control", "no-cache");
        res.set_content(f->data, f->content_type);
        return;
      }
    }
    ++rejected;
    write(res, json_error(404, "not_found", "no route for " + req.method + " " + req.path));
  }
};

HttpServer::HttpServer(Options options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  httplib::Server& s = impl_->server;
  s.set_payload_max_length(impl_->options.max_body_bytes);
  const int threads = impl_->options.worker_threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_keep_alive_max_count(1000);
  s.set_read_timeout(5, 0);
  s.set_write_timeout(5, 0);
  auto handler = [this](const httplib::Request& req, httplib::Response& res) { impl_->dispatch(req, res); };
  // One catch-all per method: our own router gives 405 vs 404 and the error shape.
  for (const char* m : {"GET", "POST", "PUT", "DELETE", "PATCH"}) {
    const std::string method = m;
    if (method == "GET")
      s.Get(".*", handler);
    else if (method == "POST")
      s.Post(".*", handler);
    else if (method == "PUT")
      s.Put(".*", handler);
    else if (method == "DELETE")
      s.Delete(".*", handler);
    else
      s.Patch(".*", handler);
  }
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413) {
      write(res, json_error(413, "body_too_large", "request body exceeds the limit"));
    } else if (res.status == 400 && (req.method == "POST" || req.method == "PUT") &&
               !req.has_header("Content-Length") && !req.has_header("Transfer-Encoding")) {
      // cpp-httplib 0.11 waits for a body it was not told the length of, then gives up.
      write(res, json_error(400, "length_required",
                            req.method + " needs a body or Content-Length: 0 (curl: -d '' or -d '{}')"));
    } else if (res.status >= 400) {
      write(res, json_error(res.status, "bad_request", "cannot serve " + req.method + " " + req.path));
    }
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, const std::exception_ptr& ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    write(res, json_error(500, "internal", what));
  });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::route(const std::string& method, const std::string& pattern, Handler handler) {
  impl_->routes.push_back({method, std::regex(pattern), pattern, std::move(handler)});
}

void HttpServer::set_files(FileLookup lookup) { impl_->files = std::move(lookup); }

HttpResponse HttpServer::handle(const std::string& method, const std::string& target, const std::string& body,
                                const std::vector<std::pair<std::string, std::string>>& headers) {
  // The request as cpp-httplib's request-line parser leaves it: the fragment dropped, the path
  // percent-decoded, the query split into decoded parameters.
  httplib::Request req;
  req.method = method;
  req.target = target.substr(0, target.find('#'));
  const std::size_t q = req.target.find('?');
  req.path = httplib::detail::decode_url(req.target.substr(0, q), false);
  if (q != std::string::npos) httplib::detail::parse_query_text(req.target.substr(q + 1), req.params);
  for (const auto& [k, v] : headers) req.headers.emplace(k, v);
  req.body = body;
  httplib::Response res;
  try {
    impl_->dispatch(req, res);
  } catch (const std::exception& e) {
    // What the server's exception handler answers (set in the constructor).
    write(res, json_error(500, "internal", e.what()));
  }
  HttpResponse out;
  out.status = res.status;
  out.body = res.body;
  out.content_type = res.get_header_value("Content-Type");
  for (const auto& [k, v] : res.headers) {
    if (k != "Content-Type" && k != "Content-Length") out.headers.emplace_back(k, v);
  }
  return out;
}

void HttpServer::start() {
  const Options& o = impl_->options;
  if (o.port == 0) {
    const int p = impl_->server.bind_to_any_port(o.host);
    if (p <= 0) throw std::runtime_error("HTTP: cannot listen on " + o.host + ":0");
    impl_->port = static_cast<std::uint16_t>(p);
    impl_->policy = AccessPolicy(o.token, impl_->port);
  } else {
    if (!impl_->server.bind_to_port(o.host, o.port)) {
      throw std::runtime_error("HTTP: cannot listen on " + o.host + ":" + std::to_string(o.port) +
                               " (in use, or not an address of this machine)");
    }
    impl_->port = o.port;
    impl_->policy = AccessPolicy(o.token, impl_->port);
  }
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  // Until its accept loop runs, cpp-httplib's stop() is lost and listen then never returns (a
  // console whose later start step failed hung at exit): return only once it is running.
  for (int i = 0; i < 2000 && !impl_->server.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void HttpServer::stop() {
  if (!impl_) return;
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t HttpServer::port() const { return impl_->port; }
bool HttpServer::bound_to_loopback() const { return is_loopback_address(impl_->options.host); }
std::uint64_t HttpServer::requests() const { return impl_->requests; }
std::uint64_t HttpServer::rejected() const { return impl_->rejected; }

}  // namespace g2u::api
