#include "scanmend/serve/web_assets.h"

#include <algorithm>

#include "embedded_assets.h"

namespace scanmend {

const WebAsset* find_web_asset(std::string_view path) {
  if (path == "/") path = "/index.html";
  const std::span<const WebAsset> assets = embedded_web_assets();
  // The generator sorts the table by path, so a bisection finds the asset.
  const auto it =
      std::lower_bound(assets.begin(), assets.end(), path,
                       [](const WebAsset& a, std::string_view p) { return a.path < p; });
  if (it == assets.end() || it->path != path) return nullptr;
  return &*it;
}

std::span<const WebAsset> web_assets() {
  return embedded_web_assets();
}

}  // namespace scanmend
