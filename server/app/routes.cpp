// REST routes: parse and validate the request, run the work on the engine's loop, render JSON.
#include "app/routes.hpp"

#include <charconv>
#include <chrono>
#include <future>
#include <memory>

#include "api/http_server.hpp"
#include "api/openapi_route.hpp"
#include "api/snapshot_json.hpp"
#include "app/engine.hpp"
#include "app/route_util.hpp"

namespace g2u::app {

namespace {

using api::HttpRequest;
using api::HttpResponse;
using api::json_error;
using nlohmann::json;

/// How long an action route waits for the vehicle's answer: a command's retries (2 s) and an
/// IN_PROGRESS wait (10 s) fit.
constexpr auto kActionAnswerWait = std::chrono::seconds(15);

// The answer is the vehicle's: 200 accepted, 409 refused (the autopilot's reason in the message),
// 504 when none came in time (the command may still finish: a "uav" event reports it).
HttpResponse action_route(Engine& engine, uav::Action action, double param) {
  auto promise = std::make_shared<std::promise<uav::ActionResult>>();
  std::future<uav::ActionResult> answer = promise->get_future();
  std::optional<uav::ActionResult> refused;
  try {
    refused = engine.call([&engine, action, param, promise] {
      return engine.uav_action(action, param,
                               [promise](const uav::ActionResult& r) { promise->set_value(r); });
    });
  } catch (const LoopTimeout& e) {
    return json_error(503, "busy", e.what());
  }
  const std::string name = uav::to_string(action);
  if (refused) return json_error(409, refused->code, refused->message);
  if (answer.wait_for(kActionAnswerWait) != std::future_status::ready) {
    return json_error(504, name + "_no_answer", name + ": no answer from the vehicle within 15 s");
  }
  const uav::ActionResult r = answer.get();
  if (!r.ok) {
    const bool failed = r.code == "timeout" || r.code == "link_lost";
    return json_error(failed ? 504 : 409, name + (failed ? "_failed" : "_refused"), r.message);
  }
  return json_ok({{"action", name}, {"status", "accepted"}, {"result", r.code}, {"message", r.message}});
}

void register_uav_routes(api::HttpServer& http, Engine& engine) {
  const std::pair<const char*, uav::Action> simple[] = {{"arm", uav::Action::arm},
                                                        {"disarm", uav::Action::disarm},
                                                        {"land", uav::Action::land},
                                                        {"hold", uav::Action::hold},
                                                        {"gripper/close", uav::Action::gripper_close},
                                                        {"gripper/open", uav::Action::gripper_open}};
  for (const auto& [name, action] : simple) {
    const uav::Action a = action;
    http.route("POST", std::string("/api/uav/") + name,
               [&engine, a](const HttpRequest&) { return action_route(engine, a, 0.0); });
  }
  http.route("POST", "/api/uav/takeoff", [&engine](const HttpRequest& req) {
    HttpResponse err;
    auto body = json_object_body(req, err);
    if (!body) return err;
    double alt_m = 0.0;
    try {
      alt_m = engine.call([&engine] { return engine.config().takeoff_alt_m; });
    } catch (const LoopTimeout& e) {
      return json_error(503, "busy", e.what());
    }
    if (body->contains("alt_m")) {
      const json& v = (*body)["alt_m"];
      if (!v.is_number()) return json_error(400, "wrong_type", "alt_m must be a number (metres)", "alt_m");
      alt_m = v.get<double>();
    }
    if (!(alt_m >= 0.5 && alt_m <= 50.0)) {
      return json_error(400, "out_of_range", "alt_m must be between 0.5 and 50 m", "alt_m");
    }
    return action_route(engine, uav::Action::takeoff, alt_m);
  });
}

void register_config_routes(api::HttpServer& http, Engine& engine) {
  http.route("GET", "/api/config", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] { return json_ok(to_json(engine.config())); });
  });
  http.route("PUT", "/api/config", [&engine](const HttpRequest& req) {
    HttpResponse err;
    auto body = json_object_body(req, err);
    if (!body) return err;
    return on_loop(engine, [&engine, &body] {
      const ConfigErrors errors = engine.set_config(*body);
      if (!errors.empty()) {
        HttpResponse r = json_error(422, "invalid_field", errors.front().message, errors.front().field);
        json j = json::parse(r.body);
        j["error"]["errors"] = json::array();
        for (const ConfigError& e : errors)
          j["error"]["errors"].push_back({{"field", e.field}, {"message", e.message}});
        r.body = j.dump();
        return r;
      }
      return json_ok(to_json(engine.config()));
    });
  });
}

void register_calibration_routes(api::HttpServer& http, Engine& engine) {
  http.route("GET", "/api/calibration", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] { return json_ok(engine.wizard().to_json()); });
  });
  http.route("POST", "/api/calibration/([a-z_]+)/start", [&engine](const HttpRequest& req) {
    const std::string step = req.params.at(0);
    return on_loop(engine, [&engine, &step] {
      if (const auto refused = engine.start_calibration(step)) {
        return json_error(refused->status, refused->code, refused->message, "step");
      }
      return json_ok(engine.wizard().to_json(), 202);
    });
  });
  http.route("POST", "/api/calibration/save", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] {
      if (!engine.wizard().complete()) {
        return json_error(409, "calibration_incomplete",
                          "finish every required step before saving: " + engine.wizard().missing_steps());
      }
      return json_ok(engine.save_calibration());
    });
  });
}

}  // namespace

void register_routes(api::HttpServer& http, Engine& engine) {
  http.route("GET", "/api/info", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] { return json_ok(engine.info()); });
  });
  http.route("GET", "/api/state", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] { return json_ok(api::to_json(engine.snapshot())); });
  });
  http.route("GET", "/api/world", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] {
      if (engine.world().is_null())
        return api::json_error(404, "no_world",
                               "the UAV is not simulated (g2u serve --uav sim): no world to show");
      return json_ok(engine.world());
    });
  });
  http.route("POST", "/api/pose/reset", [&engine](const HttpRequest&) {
    return on_loop(engine, [&engine] {
      engine.reset_pose();
      return json_ok({{"status", "requested"}, {"message", "the next glove frame becomes the neutral pose"}},
                     202);
    });
  });
  register_uav_routes(http, engine);
  register_config_routes(http, engine);
  register_calibration_routes(http, engine);
  api::register_openapi_route(http);
}

}  // namespace g2u::app
