// Lookup over the generated table of embedded dashboard files (web_assets_data.cpp).
#include "web_assets.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace g2u::web {
namespace detail {
extern const Asset kAssets[];
extern const std::size_t kAssetCount;
}  // namespace detail

std::size_t asset_count() { return detail::kAssetCount; }

const Asset& asset_at(std::size_t i) { return detail::kAssets[i]; }

const Asset* find_asset(std::string_view path) {
  if (const auto cut = path.find_first_of("?#"); cut != std::string_view::npos) path = path.substr(0, cut);
  while (!path.empty() && path.front() == '/') path.remove_prefix(1);
  if (path.empty()) path = "index.html";
  const Asset* begin = detail::kAssets;
  const Asset* end = detail::kAssets + detail::kAssetCount;
  // the table is sorted by path; every stored path starts with '/'
  const Asset* it = std::lower_bound(begin, end, path,
                                     [](const Asset& a, std::string_view p) { return a.path.substr(1) < p; });
  return (it != end && it->path.substr(1) == path) ? it : nullptr;
}

std::string_view content_type_for(std::string_view path) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 13> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".ico", "image/x-icon"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
  }};
  for (const auto& [ext, type] : kTypes) {
    if (path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext) return type;
  }
  return "application/octet-stream";
}

}  // namespace g2u::web
