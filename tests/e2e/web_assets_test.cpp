// The page's assets as embedded in the binary by cmake/web_assets.cmake: byte for byte the files
// of web/ (and three.js's), found by path, typed by extension, and complete — every module the
// page imports, through the import map for "three", is itself embedded, so the page loads
// offline.

#include "scanmend/serve/web_assets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace scanmend {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string_view text_of(const WebAsset& asset) {
  return {reinterpret_cast<const char*>(asset.bytes.data()), asset.bytes.size()};
}

// (url, file) pairs of the manifest the build embedded.
std::vector<std::pair<std::string, std::string>> manifest() {
  std::ifstream in(SCANMEND_WEB_MANIFEST);
  EXPECT_TRUE(in) << SCANMEND_WEB_MANIFEST;
  std::vector<std::pair<std::string, std::string>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const auto bar = line.find('|');
    out.emplace_back(line.substr(0, bar), line.substr(bar + 1));
  }
  return out;
}

// The module specifiers of `from '…'`, `from "…"` and `import '…'` in a script, outside comments.
std::vector<std::string> imports_of(std::string_view js) {
  std::vector<std::string> out;
  for (const std::string_view key : {"from '", "from \"", "import '", "import \""}) {
    for (auto at = js.find(key); at != std::string_view::npos; at = js.find(key, at + 1)) {
      const char quote = key.back();
      const auto begin = at + key.size();
      const auto end = js.find(quote, begin);
      if (end == std::string_view::npos) break;
      // Not in comments (three.js's doc comments show imports of files it does not need).
      const auto line_start =
          js.rfind('\n', at) == std::string_view::npos ? 0 : js.rfind('\n', at) + 1;
      const std::string_view line = js.substr(line_start, at - line_start);
      const auto first = line.find_first_not_of(" \t");
      if (first != std::string_view::npos &&
          (line[first] == '*' || line.substr(first, 2) == "//" || line.substr(first, 2) == "/*")) {
        continue;
      }
      const std::string_view spec = js.substr(begin, end - begin);
      if (!spec.empty() && spec.find_first_of(" \n") == std::string_view::npos)
        out.emplace_back(spec);
    }
  }
  return out;
}

// Resolves a specifier like the browser with index.html's import map.
std::string resolve(const std::string& spec, std::string_view from) {
  if (spec == "three") return "/three/three.module.js";
  if (spec.starts_with("three/addons/")) return "/three/addons/" + spec.substr(13);
  if (spec.starts_with("/")) return spec;
  std::string base(from.substr(0, from.rfind('/') + 1));
  std::string rest = spec;
  while (rest.starts_with("./") || rest.starts_with("../")) {
    if (rest.starts_with("./")) {
      rest = rest.substr(2);
    } else {
      rest = rest.substr(3);
      base = base.substr(0, base.rfind('/', base.size() - 2) + 1);
    }
  }
  return base + rest;
}

TEST(WebAssets, IndexIsServedAtTheRoot) {
  const WebAsset* index = find_web_asset("/index.html");
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(find_web_asset("/"), index);
  EXPECT_EQ(index->content_type, "text/html; charset=utf-8");
  EXPECT_NE(text_of(*index).find("<html"), std::string_view::npos);
}

TEST(WebAssets, UnknownPathsAreNotFound) {
  EXPECT_EQ(find_web_asset(""), nullptr);
  EXPECT_EQ(find_web_asset("/index.htm"), nullptr);
  EXPECT_EQ(find_web_asset("/index.html/"), nullptr);
  EXPECT_EQ(find_web_asset("index.html"), nullptr);
  EXPECT_EQ(find_web_asset("/api/cloud"), nullptr);
  EXPECT_EQ(find_web_asset("/../CMakeLists.txt"), nullptr);
}

TEST(WebAssets, SortedUniqueAndEachFoundByItsPath) {
  const auto assets = web_assets();
  ASSERT_FALSE(assets.empty());
  for (std::size_t i = 1; i < assets.size(); ++i)
    EXPECT_LT(assets[i - 1].path, assets[i].path);
  for (const WebAsset& a : assets) {
    EXPECT_EQ(find_web_asset(a.path), &a) << a.path;
    EXPECT_TRUE(a.path.starts_with("/")) << a.path;
  }
}

TEST(WebAssets, BytesAreTheFilesOnDisk) {
  const auto entries = manifest();
  ASSERT_EQ(entries.size(), web_assets().size());
  for (const auto& [url, file] : entries) {
    const WebAsset* asset = find_web_asset(url);
    ASSERT_NE(asset, nullptr) << url;
    EXPECT_TRUE(text_of(*asset) == file_bytes(file)) << url << " differs from " << file;
  }
}

TEST(WebAssets, ContentTypeFollowsTheExtension) {
  for (const WebAsset& a : web_assets()) {
    if (a.path.ends_with(".js")) {
      // Module scripts are refused under any other type.
      EXPECT_EQ(a.content_type, "text/javascript; charset=utf-8") << a.path;
    } else if (a.path.ends_with(".css")) {
      EXPECT_EQ(a.content_type, "text/css; charset=utf-8") << a.path;
    } else if (a.path.ends_with(".html")) {
      EXPECT_EQ(a.content_type, "text/html; charset=utf-8") << a.path;
    }
  }
}

#if SCANMEND_WEB_THREE_PRESENT
TEST(WebAssets, EveryImportedModuleIsEmbedded) {
  std::set<std::string> reached;
  std::vector<std::string> todo{"/app.js"};
  while (!todo.empty()) {
    const std::string path = todo.back();
    todo.pop_back();
    if (!reached.insert(path).second) continue;
    const WebAsset* asset = find_web_asset(path);
    ASSERT_NE(asset, nullptr) << path << " is imported but not embedded";
    for (const std::string& spec : imports_of(text_of(*asset)))
      todo.push_back(resolve(spec, path));
  }
  // The page's own modules and the three.js files it uses.
  for (const char* path :
       {"/js/viewer.js", "/js/patch_editor.js", "/three/three.module.js", "/three/three.core.js",
        "/three/addons/controls/OrbitControls.js", "/three/addons/controls/TransformControls.js"}) {
    EXPECT_TRUE(reached.contains(path)) << path;
  }
  const std::string_view index = text_of(*find_web_asset("/index.html"));
  EXPECT_NE(index.find("\"three\": \"/three/three.module.js\""), std::string_view::npos);
  EXPECT_NE(index.find("src=\"/app.js\""), std::string_view::npos);
  // Nothing is fetched from another host.
  EXPECT_EQ(index.find("https://"), std::string_view::npos);
  EXPECT_NE(find_web_asset("/three/LICENSE"), nullptr);
}
#else
TEST(WebAssets, WithoutLibrariesTheIndexSaysSo) {
  const std::string_view index = text_of(*find_web_asset("/index.html"));
  EXPECT_NE(index.find("scripts/install-deps"), std::string_view::npos);
  EXPECT_EQ(web_assets().size(), 1u);
}
#endif

}  // namespace
}  // namespace scanmend
