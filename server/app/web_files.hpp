// Where the dashboard's files come from: the copy embedded in the binary, or --web-root DIR.
#pragma once

#include <string>

#include "api/http_server.hpp"

namespace g2u::app {

/// web_root empty: the embedded bundle. Otherwise files under web_root (no path escapes it).
/// Unknown paths without an extension fall back to index.html (the dashboard's own routes).
api::HttpServer::FileLookup make_web_files(const std::string& web_root);

}  // namespace g2u::app
