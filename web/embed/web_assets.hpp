// The dashboard bundle (web/, built by Vite) embedded in the binary: path -> content type, bytes.
#pragma once

#include <cstddef>
#include <string_view>

namespace g2u::web {

/// One file of the built dashboard.
struct Asset {
  std::string_view path;          ///< URL path, e.g. "/index.html", "/assets/index-abc.js"
  std::string_view content_type;  ///< e.g. "text/javascript; charset=utf-8"
  std::string_view data;          ///< the file's bytes
};

/// The asset served at `path` ("/" and "" give "/index.html"; a missing leading '/' is added;
/// a query or fragment is ignored), or nullptr. Thread-safe, no allocation.
const Asset* find_asset(std::string_view path);

/// Number of embedded files (0 when the build had no npm: the server then needs --web-root).
std::size_t asset_count();

/// The i-th asset, i < asset_count(), sorted by path.
const Asset& asset_at(std::size_t i);

/// Content type for a file name by its extension (also used for --web-root files).
std::string_view content_type_for(std::string_view path);

}  // namespace g2u::web
