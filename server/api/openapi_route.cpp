// GET /api/openapi.json from the document embedded at build time (openapi_data.cpp, generated).
#include "api/openapi_route.hpp"

#include <cstddef>
#include <string>

#include "api/http_server.hpp"

namespace g2u::api {

namespace detail {
extern const char kOpenApiJson[];
extern const std::size_t kOpenApiJsonSize;
}  // namespace detail

std::string_view openapi_document() { return {detail::kOpenApiJson, detail::kOpenApiJsonSize}; }

void register_openapi_route(HttpServer& http) {
  http.route("GET", "/api/openapi\\.json", [](const HttpRequest&) {
    HttpResponse r;  // application/json
    r.body = std::string(openapi_document());
    return r;
  });
}

}  // namespace g2u::api
