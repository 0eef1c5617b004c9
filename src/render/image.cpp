#include "scanmend/render/image.h"

#include <algorithm>
#include <cmath>

#include "scanmend/core/error.h"

namespace scanmend {

void to_bytes(const Vec3f& color, std::uint8_t* out) {
  for (int c = 0; c < 3; ++c) {
    const float v = std::clamp(color[c], 0.0f, 1.0f);
    out[c] = std::uint8_t(v * 255.0f + 0.5f);
  }
}

Image make_image(int width, int height, const Vec3f& color) {
  SCANMEND_CHECK(width >= 0 && height >= 0, "image size must not be negative");
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
  std::uint8_t bytes[3];
  to_bytes(color, bytes);
  for (std::size_t i = 0; i < image.rgb.size(); i += 3)
    std::copy(bytes, bytes + 3, &image.rgb[i]);
  return image;
}

void blit(const Image& source, Image& target, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(target.width, x + source.width);
  const int y0 = std::max(0, y), y1 = std::min(target.height, y + source.height);
  if (x0 >= x1) return;
  for (int ty = y0; ty < y1; ++ty) {
    const std::uint8_t* from = source.pixel(x0 - x, ty - y);
    std::copy(from, from + 3 * (x1 - x0), target.pixel(x0, ty));
  }
}

}  // namespace scanmend
