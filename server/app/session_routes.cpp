// Review routes over the session store.
#include "app/session_routes.hpp"

#include <charconv>
#include <sstream>
#include <thread>

#include "api/http_server.hpp"
#include "app/engine.hpp"
#include "app/route_util.hpp"
#include "app/worlds.hpp"
#include "storage/session_store.hpp"
#include "uav/sim/world.hpp"

namespace g2u::app {

namespace {

using api::HttpRequest;
using api::HttpResponse;
using api::json_error;
using nlohmann::json;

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

// The session detail plus its world (null when the snapshot names none).
json detail_with_world(json detail) {
  const json& cfg = detail.contains("config") ? detail["config"] : json();
  if (cfg.is_object() && cfg.contains("world") && cfg["world"].is_string() &&
      !cfg["world"].get<std::string>().empty()) {
    detail["world"] = world_json(cfg["world"].get<std::string>());
  } else {
    detail["world"] = nullptr;
  }
  return detail;
}

HttpResponse no_session(std::int64_t id) {
  return json_error(404, "not_found", "no session " + std::to_string(id), "id");
}

// What the session routes share; every route holds it, so it lives as long as the server.
struct Context {
  Engine& engine;
  std::unique_ptr<storage::SessionStore> owned_store;
  storage::SessionStore* store = nullptr;  ///< null when the console does not record
};
using ContextPtr = std::shared_ptr<Context>;

// Wraps a handler that needs a session id and the store.
template <class F>
api::HttpServer::Handler with_session(const ContextPtr& ctx, F f) {
  return [ctx, f](const HttpRequest& req) -> HttpResponse {
    if (ctx->store == nullptr)
      return json_error(404, "not_recording", "this console does not record sessions (--no-record)");
    const auto id = parse_id(req.params.at(0));
    if (!id) return json_error(400, "bad_id", "session id must be a positive integer", "id");
    try {
      return f(req, *id);
    } catch (const std::invalid_argument& e) {
      return json_error(400, "invalid_argument", e.what());
    } catch (const LoopTimeout& e) {
      return json_error(503, "busy", e.what());
    }
  };
}

HttpResponse series(const ContextPtr& ctx, const HttpRequest& req, std::int64_t id) {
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
  if (names.empty())
    return json_error(400, "missing_field", "names= lists the series (comma separated)", "names");
  std::optional<nlohmann::json> r;
  try {
    r = ctx->store->series(id, names, from, to, max_points ? static_cast<std::size_t>(*max_points) : 2000);
  } catch (const std::invalid_argument& e) {
    // The store names the unknown series; the error points the client at the names parameter.
    return json_error(400, "unknown_series", e.what(), "names");
  }
  if (!r) return no_session(id);
  return json_ok(*r);
}

HttpResponse export_csv(const ContextPtr& ctx, const HttpRequest& req, std::int64_t id) {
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
  auto ctx = std::make_shared<Context>(Context{engine, nullptr, nullptr});
  if (!engine.options().db_path.empty()) {
    ctx->owned_store = std::make_unique<storage::SessionStore>(engine.options().db_path);
    ctx->store = ctx->owned_store.get();
  }

  http.route("GET", "/api/sessions", [ctx](const HttpRequest&) {
    if (ctx->store == nullptr) return json_ok(json::array());
    return json_ok(ctx->store->list());
  });
  http.route("GET", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest&, std::int64_t id) {
               auto s = ctx->store->get(id);
               return s ? json_ok(detail_with_world(std::move(*s))) : no_session(id);
             }));
  http.route("PUT", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) {
               const json body = json::parse(req.body, nullptr, false);
               if (body.is_discarded() || !body.is_object())
                 return json_error(400, "malformed_json", "expected a JSON object");
               if (!body.contains("notes") || !body["notes"].is_string()) {
                 return json_error(400, "wrong_type", "notes must be a string", "notes");
               }
               if (body["notes"].get<std::string>().size() > 10000) {
                 return json_error(400, "out_of_range", "notes are limited to 10000 characters", "notes");
               }
               if (!ctx->store->set_notes(id, body["notes"].get<std::string>())) return no_session(id);
               return json_ok(*ctx->store->get(id));
             }));
  http.route("DELETE", "/api/sessions/(\\d+)", with_session(ctx, [ctx](const HttpRequest&, std::int64_t id) {
               const auto running = ctx->engine.call([ctx] { return ctx->engine.session_id(); });
               if (running && *running == id) {
                 return json_error(409, "session_running",
                                   "session " + std::to_string(id) + " is being recorded: stop it first");
               }
               // A session the console has just stopped is closed by the writer thread within its flush
               // interval: wait for that here (on this HTTP thread, never on the loop).
               for (int attempt = 0; attempt < 40; ++attempt) {
                 if (ctx->store->remove(id)) return json_ok({{"deleted", id}});
                 const auto s = ctx->store->get(id);
                 if (!s) return no_session(id);
                 if (!s->value("live", false))
                   return json_error(500, "delete_failed",
                                     "session " + std::to_string(id) + " could not be deleted");
                 std::this_thread::sleep_for(std::chrono::milliseconds(50));
               }
               return json_error(409, "session_closing",
                                 "session " + std::to_string(id) + " is still being closed: try again");
             }));
  http.route(
      "GET", "/api/sessions/(\\d+)/series",
      with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) { return series(ctx, req, id); }));
  http.route(
      "GET", "/api/sessions/(\\d+)/export\\.csv",
      with_session(ctx, [ctx](const HttpRequest& req, std::int64_t id) { return export_csv(ctx, req, id); }));
  http.route("POST", "/api/sessions/start", [ctx](const HttpRequest&) {
    return on_loop(ctx->engine, [ctx] {
      const auto r = ctx->engine.start_session();
      if (!r.ok) return json_error(409, r.code, r.message);
      return json_ok({{"session_id", *ctx->engine.session_id()}}, 201);
    });
  });
  http.route("POST", "/api/sessions/(\\d+)/stop", [ctx](const HttpRequest& req) {
    const auto id = parse_id(req.params.at(0));
    if (!id) return json_error(400, "bad_id", "session id must be a positive integer", "id");
    return on_loop(ctx->engine, [ctx, id] {
      const auto running = ctx->engine.session_id();
      if (!running || *running != *id)
        return json_error(409, "not_running", "session " + std::to_string(*id) + " is not being recorded");
      ctx->engine.stop_session("stop");
      return json_ok({{"stopped", *id}});
    });
  });
}

}  // namespace g2u::app
