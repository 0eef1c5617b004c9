#pragma once
// The browser page of `scanmend serve` (index.html, its script, three.js), embedded in the
// binary at build time from web/ (cmake/web_assets.cmake), so the app runs offline and needs no
// install-time files.

#include <span>
#include <string_view>

namespace scanmend {

struct WebAsset {
  std::string_view path;          ///< URL path, e.g. "/index.html"
  std::string_view content_type;  ///< e.g. "text/html; charset=utf-8"
  std::span<const unsigned char> bytes;
};

/// The embedded asset served at `path` ("/" is "/index.html"), or nullptr.
const WebAsset* find_web_asset(std::string_view path);

/// Every embedded asset, sorted by path.
std::span<const WebAsset> web_assets();

}  // namespace scanmend
