// GET /api/openapi.json: docs/openapi.json as the binary was built with it (embedded at build time
// by server/api/embed_openapi.cmake; no file is read at run time).
#pragma once

#include <string_view>

namespace g2u::api {

class HttpServer;

/// The OpenAPI document the binary was built with, byte for byte as docs/openapi.json.
std::string_view openapi_document();

/// Registers GET /api/openapi.json on `http`; the access rules of every GET route apply (docs/api.md).
/// The handler runs on an HTTP worker thread and touches no console state.
void register_openapi_route(HttpServer& http);

}  // namespace g2u::api
