// Small helpers shared by the REST route files: JSON responses, request bodies, work on the loop.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "api/http_server.hpp"
#include "app/engine.hpp"

namespace g2u::app {

/// A JSON response.
inline api::HttpResponse json_ok(const nlohmann::json& body, int status = 200) {
  api::HttpResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false,
                     nlohmann::json::error_handler_t::replace);  // outside texts: see event_message
  return r;
}

/// The request body as a JSON object (an empty body is an empty object); on failure `error`
/// holds the 400 to return.
inline std::optional<nlohmann::json> json_object_body(const api::HttpRequest& req, api::HttpResponse& error) {
  if (req.body.empty()) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(req.body, nullptr, false);
  if (j.is_discarded()) {
    error = api::json_error(400, "malformed_json", "the request body is not valid JSON");
    return std::nullopt;
  }
  if (!j.is_object()) {
    error = api::json_error(400, "wrong_type", "the request body must be a JSON object");
    return std::nullopt;
  }
  return j;
}

/// Runs f on the loop; a loop that does not answer is a 503 "busy", not a hung request.
template <class F>
api::HttpResponse on_loop(Engine& engine, F&& f) {
  try {
    return engine.call(std::forward<F>(f));
  } catch (const LoopTimeout& e) {
    return api::json_error(503, "busy", e.what());
  }
}

}  // namespace g2u::app
