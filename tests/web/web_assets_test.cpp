// The embedded dashboard bundle: index.html is found at "/", every asset it references is
// embedded with the right content type, the embedded bytes are the built files', and lookups of
// unknown paths fail cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "web_assets.hpp"

namespace {

namespace fs = std::filesystem;
using g2u::web::asset_at;
using g2u::web::asset_count;
using g2u::web::find_asset;

TEST(WebAssets, IndexIsServedAtRootAndByName) {
  ASSERT_GT(asset_count(), 0u) << "the build embedded no dashboard (npm missing?)";
  for (const char* p : {"/", "", "/index.html", "index.html", "/?token=abc", "/#/live"}) {
    const auto* a = find_asset(p);
    ASSERT_NE(a, nullptr) << p;
    EXPECT_EQ(a->path, "/index.html") << p;
    EXPECT_EQ(a->content_type, "text/html; charset=utf-8");
    EXPECT_NE(a->data.find("id=\"page\""), std::string_view::npos);
  }
}

TEST(WebAssets, EveryAssetReferencedByIndexIsEmbeddedWithItsType) {
  const auto* index = find_asset("/");
  ASSERT_NE(index, nullptr);
  const std::string html(index->data);
  const std::regex ref(R"re((?:src|href)="(/assets/[^"]+)")re");
  int found = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) {
    const std::string path = (*it)[1];
    const auto* a = find_asset(path);
    ASSERT_NE(a, nullptr) << path;
    EXPECT_GT(a->data.size(), 0u) << path;
    if (path.ends_with(".js")) {
      EXPECT_EQ(a->content_type, "text/javascript; charset=utf-8");
    }
    if (path.ends_with(".css")) {
      EXPECT_EQ(a->content_type, "text/css; charset=utf-8");
    }
    ++found;
  }
  EXPECT_GE(found, 2) << "index.html should load a script and a stylesheet";
}

TEST(WebAssets, TableIsSortedAndUnknownPathsAreNotFound) {
  for (std::size_t i = 1; i < asset_count(); ++i) EXPECT_LT(asset_at(i - 1).path, asset_at(i).path);
  for (const char* p : {"/nope.js", "/assets/", "/index.htm", "/api/state", "/../index.html"}) {
    EXPECT_EQ(find_asset(p), nullptr) << p;
  }
}

// Every file of the Vite build the library embedded (G2U_WEB_DIST, web/CMakeLists.txt), byte for
// byte, and no other file: the generated literals must carry whatever bytes the bundle holds.
TEST(WebAssets, BytesSurviveEmbedding) {
  const fs::path dist = G2U_WEB_DIST;
  ASSERT_TRUE(fs::is_directory(dist)) << "the build's dashboard output " << dist << " is missing";
  std::map<std::string, std::string> built;  // "/assets/x.js" -> its bytes
  for (const auto& e : fs::recursive_directory_iterator(dist)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    ASSERT_TRUE(in) << "cannot read " << e.path();
    std::string path = "/";
    path += e.path().lexically_relative(dist).generic_string();
    built[path] = std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_FALSE(built.empty()) << dist << " holds no file";
  std::set<std::string> embedded;
  for (std::size_t i = 0; i < asset_count(); ++i) {
    const auto& a = asset_at(i);
    embedded.insert(std::string(a.path));
    const auto it = built.find(std::string(a.path));
    if (it == built.end()) {
      ADD_FAILURE() << a.path << " is embedded but not in " << dist;
      continue;
    }
    const std::string& want = it->second;
    ASSERT_EQ(a.data.size(), want.size()) << a.path;
    const auto diff = std::mismatch(want.begin(), want.end(), a.data.begin());
    EXPECT_TRUE(diff.first == want.end())
        << a.path << ": first different byte at offset " << (diff.first - want.begin());
  }
  for (const auto& [path, bytes] : built) EXPECT_TRUE(embedded.contains(path)) << path << " is not embedded";
  EXPECT_EQ(embedded.size(), built.size());
}

TEST(WebAssets, ContentTypeByExtension) {
  EXPECT_EQ(g2u::web::content_type_for("a/b.svg"), "image/svg+xml");
  EXPECT_EQ(g2u::web::content_type_for("x.woff2"), "font/woff2");
  EXPECT_EQ(g2u::web::content_type_for("x.bin"), "application/octet-stream");
  EXPECT_EQ(g2u::web::content_type_for("js"), "application/octet-stream");
}

}  // namespace
