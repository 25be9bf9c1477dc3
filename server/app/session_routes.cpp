// Review routes over the session store.
#include "app/session_routes.hpp"

#include <charconv>
#include <sstream>

#include "api/http_server.hpp"
#include "app/engine.hpp"
#include "storage/session_store.hpp"

namespace g2u::app {

namespace {

using api::HttpRequest;
using api::HttpResponse;
using api::json_error;
using nlohmann::json;

HttpResponse ok(const json& body, int status = 200) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump();
  return r;
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::optional<double> parse_number(const HttpRequest& req, const std::string& key, std::string& error) {
  const auto text = req.query_value(key);
  if (!text || text->empty()) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || p != text->data() + text->size() || !std::isfinite(v)) {
    error = key + " must be a number, got '" + *text + "'";
  }
  return v;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

HttpResponse no_session(std::int64_t id) {
  return json_error(404, "not_found", "no session " + std::to_string(id), "id");
}

struct Context {
  Engine& engine;
  storage::SessionStore* store;
};

// Wraps a handler that needs a session id and the store.
template <class F>
api::HttpServer::Handler with_session(Context* ctx, F f) {
  return [ctx, f](const HttpRequest& req) -> HttpResponse {
    if (ctx->store == nullptr) return json_error(404, "not_recording", "this console does not record sessions (--no-record)");
    const auto id = parse_id(req.params.at(0));
    if (!id) return json_error(400, "bad_id", "session id must be a positive integer", "id");
    try {
      return f(req, *id);
    } catch (const std::invalid_argument& e) {
      return json_error(400, "invalid_argument", e.what());
    }
  };
}

HttpResponse series(Context* ctx, const HttpRequest& req, std::int64_t id) {
  std::string error;
  const auto from = parse_number(req, "from", error);
  const auto to = parse_number(req, "to", error);
  const auto max_points = parse_number(req, "max_points", error);
  if (!error.empty()) return json_error(400, "bad_query", error);
  if (max_points && (*max_points < 2 || *max_points > 100000)) {
    return json_error(400, "out_of_range", "max_points must be within [2, 100000]", "max_points");
  }
  const std::string names_text = req.query_value("names").value_or("");
  const auto names = split(names_text);
  if (names.empty()) return json_error(400, "missing_field", "names= lists the series (comma separated)", "names");
  std::optional<nlohmann::json> r;
  try {
    r = ctx->store->series(id, names, from, to, max_points ? static_cast<std::size_t>(*max_points) : 2000);
  } catch (const std::invalid_argument& e) {
    // The store names the unknown series; the error points the client at the names parameter.
    return json_error(400, "unknown_series", e.what(), "names");
  }
  if (!r) return no_session(id);
  return ok(*r);
}

HttpResponse export_csv(Context* ctx, const HttpRequest& req, std::int64_t id) {
  const std::string stream = req.query_value("stream").value_or("telemetry");
  std::ostringstream out;
  if (!ctx->store->export_csv(id, stream, out)) return no_session(id);
  HttpResponse r;
  r.content_type = "text/csv";
  r.body = out.str();
  r.headers.emplace_back("Content-Disposition",
                         "attachment; filename=\"session-" + std::to_string(id) + "-" + stream + ".csv\"");
  return r;
}

}  // namespace

void register_session_routes(api::HttpServer& http, Engine& engine) {
  static std::unique_ptr<storage::SessionStore> store;
  if (!engine.options().db_path.empty()) store = std::make_unique<storage::SessionStore>(engine.options().db_path);
  auto* ctx = new Context{engine, store.get()};  // lives as long as the process (routes keep it)

  http.route("GET", "/api/sessions", [ctx](const HttpRequest&) {
    if (ctx->store == nullptr) return ok(json::array());
    return ok(ctx->store->list());
  });
  http.route("GET", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest&, std::int64_t id) {
    auto s = ctx->store->get(id);
    return s ? ok(*s) : no_session(id);
  }));
  http.route("PUT", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) {
    const json body = json::parse(req.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) return json_error(400, "malformed_json", "expected a JSON object");
    if (!body.contains("notes") || !body["notes"].is_string()) {
      return json_error(400, "wrong_type", "notes must be a string", "notes");
    }
    if (body["notes"].get<std::string>().size() > 10000) {
      return json_error(400, "out_of_range", "notes are limited to 10000 characters", "notes");
    }
    if (!ctx->store->set_notes(id, body["notes"].get<std::string>())) return no_session(id);
    return ok(*ctx->store->get(id));
  }));
  http.route("DELETE", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest&, std::int64_t id) {
    const auto running = ctx->engine.call([ctx] { return ctx->engine.session_id(); });
    if (running && *running == id) {
      return json_error(409, "session_running", "session " + std::to_string(id) + " is being recorded: stop it first");
    }
    if (!ctx->store->remove(id)) return no_session(id);
    return ok({{"deleted", id}});
  }));
  http.route("GET", "/api/sessions/(\\d+)/series", with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) {
    return series(ctx, req, id);
  }));
  http.route("GET", "/api/sessions/(\\d+)/export\\.csv", with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) {
    return export_csv(ctx, req, id);
  }));
  http.route("POST", "/api/sessions/start", [ctx](const HttpRequest&) {
    return ctx->engine.call([ctx] {
      const auto r = ctx->engine.start_session();
      if (!r.ok) return json_error(409, r.code, r.message);
      return ok({{"session_id", *ctx->engine.session_id()}}, 201);
    });
  });
  http.route("POST", "/api/sessions/(\\d+)/stop", [ctx](const HttpRequest& req) {
    const auto id = parse_id(req.params.at(0));
    if (!id) return json_error(400, "bad_id", "session id must be a positive integer", "id");
    return ctx->engine.call([ctx, id] {
      const auto running = ctx->engine.session_id();
      if (!running || *running != *id) return json_error(409, "not_running", "session " + std::to_string(*id) + " is not being recorded");
      ctx->engine.stop_session("stop");
      return ok({{"stopped", *id}});
    });
  });
}

}  // namespace g2u::app
