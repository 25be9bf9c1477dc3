// Review routes: /api/sessions (list, detail, series, CSV export, notes, delete, start/stop).
#pragma once

namespace g2u::api {
class HttpServer;
}

namespace g2u::app {

class Engine;

/// Registers the session routes. Reads go straight to the database (WAL: safe beside the
/// writer); start, stop and "is it running" go through the engine's loop.
void register_session_routes(api::HttpServer& http, Engine& engine);

}  // namespace g2u::app
