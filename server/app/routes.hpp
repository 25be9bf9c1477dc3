// REST routes of `g2u serve` (docs/api.md): JSON in and out, work handed to the loop.
#pragma once

namespace g2u::api {
class HttpServer;
}

namespace g2u::app {

class Engine;

/// Registers every /api route on `http`, each calling into `engine` on its loop.
void register_routes(api::HttpServer& http, Engine& engine);

}  // namespace g2u::app
