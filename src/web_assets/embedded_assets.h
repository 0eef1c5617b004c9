#pragma once
// The table that cmake/web_assets_embed.cmake generates at build time from the files under web/
// (web_assets_data.cpp in the build folder): every embedded asset, sorted by URL path.

#include <span>

#include "scanmend/serve/web_assets.h"

namespace scanmend {

std::span<const WebAsset> embedded_web_assets();

}  // namespace scanmend
