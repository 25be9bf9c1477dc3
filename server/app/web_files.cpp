// The dashboard's files: embedded bundle or --web-root.
#include "app/web_files.hpp"

#include <filesystem>

#include "app/files.hpp"
#include "web_assets.hpp"

namespace g2u::app {

namespace {

bool has_extension(std::string_view path) {
  const auto slash = path.rfind('/');
  const auto dot = path.rfind('.');
  return dot != std::string_view::npos && (slash == std::string_view::npos || dot > slash);
}

std::optional<api::StaticFile> from_disk(const std::filesystem::path& root, std::string_view path) {
  namespace fs = std::filesystem;
  std::string rel(path.empty() || path == "/" ? "/index.html" : path);
  if (rel.find("..") != std::string::npos) return std::nullopt;
  std::error_code ec;
  const fs::path full = fs::weakly_canonical(root / rel.substr(1), ec);
  if (ec || full.string().rfind(root.string(), 0) != 0) return std::nullopt;
  const auto text = read_text_file(full.string());
  if (!text) return std::nullopt;
  return api::StaticFile{std::string(web::content_type_for(rel)), *text};
}

}  // namespace

api::HttpServer::FileLookup make_web_files(const std::string& web_root) {
  if (!web_root.empty()) {
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::weakly_canonical(web_root, ec);
    return [root](std::string_view path) -> std::optional<api::StaticFile> {
      if (auto f = from_disk(root, path)) return f;
      if (!has_extension(path)) return from_disk(root, "/index.html");
      return std::nullopt;
    };
  }
  return [](std::string_view path) -> std::optional<api::StaticFile> {
    const web::Asset* a = web::find_asset(path);
    if (a == nullptr && !has_extension(path)) a = web::find_asset("/index.html");
    if (a == nullptr) return std::nullopt;
    return api::StaticFile{std::string(a->content_type), std::string(a->data)};
  };
}

}  // namespace g2u::app
