// The embedded dashboard bundle: index.html is found at "/", every asset it references is
// embedded with the right content type, and lookups of unknown paths fail cleanly.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "web_assets.hpp"

namespace {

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

TEST(WebAssets, BytesSurviveEmbedding) {
  // the JS bundle is large and contains every byte class the escaping must carry (quotes, '\\')
  for (std::size_t i = 0; i < asset_count(); ++i) {
    const auto& a = asset_at(i);
    if (!a.path.ends_with(".js")) continue;
    EXPECT_GT(a.data.size(), 100000u);
    EXPECT_NE(a.data.find('"'), std::string_view::npos);
    EXPECT_NE(a.data.find('\\'), std::string_view::npos);
    EXPECT_EQ(a.data.find('\0'), std::string_view::npos);
  }
}

TEST(WebAssets, ContentTypeByExtension) {
  EXPECT_EQ(g2u::web::content_type_for("a/b.svg"), "image/svg+xml");
  EXPECT_EQ(g2u::web::content_type_for("x.woff2"), "font/woff2");
  EXPECT_EQ(g2u::web::content_type_for("x.bin"), "application/octet-stream");
  EXPECT_EQ(g2u::web::content_type_for("js"), "application/octet-stream");
}

}  // namespace
