#pragma once
// An 8-bit RGB raster: what the renderer produces and the PNG codec reads and writes.

#include <cstdint>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

struct Image {
  int width = 0;
  int height = 0;
  /// width × height × 3 bytes, row-major from the top-left pixel, R G B per pixel (sRGB).
  std::vector<std::uint8_t> rgb;

  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* pixel(int x, int y) { return rgb.data() + 3 * (std::size_t(y) * width + x); }
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + 3 * (std::size_t(y) * width + x);
  }
};

/// A width × height image filled with `color` (RGB in [0, 1], clamped). Throws
/// PreconditionError for negative sizes.
Image make_image(int width, int height, const Vec3f& color = Vec3f(1, 1, 1));

/// `color` (RGB in [0, 1]) as bytes, rounded to nearest and clamped.
void to_bytes(const Vec3f& color, std::uint8_t* out);

/// Copies `source` into `target` with its top-left corner at (x, y), clipped to `target`.
void blit(const Image& source, Image& target, int x, int y);

}  // namespace scanmend
