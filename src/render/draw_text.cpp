#include "scanmend/render/draw_text.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scanmend/core/error.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace scanmend {
namespace {

// stb_easy_font indexes its glyph table by (c − 32): keep to printable ASCII.
std::vector<char> printable(const std::string& text) {
  std::vector<char> out;
  out.reserve(text.size() + 1);
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    out.push_back(c == '\n' || (u >= 32 && u < 127) ? c : '?');
  }
  out.push_back('\0');
  return out;
}

}  // namespace

int text_line_height(int scale) {
  return 12 * std::max(1, scale);
}

int text_width(const std::string& text, int scale) {
  std::vector<char> s = printable(text);
  return stb_easy_font_width(s.data()) * std::max(1, scale);
}

void draw_text(Image& image, int x, int y, const std::string& text, const Vec3f& color, int scale) {
  SCANMEND_CHECK(scale >= 1, "text scale must be >= 1");
  std::vector<char> s = printable(text);
  // stb_easy_font emits quads of 4 vertices (x, y, z floats and 4 colour bytes: 16 bytes each),
  // about 270 bytes per character.
  std::vector<float> vertices(s.size() * 100 + 64);
  const int quads = stb_easy_font_print(0, 0, s.data(), nullptr, vertices.data(),
                                        int(vertices.size() * sizeof(float)));
  std::uint8_t rgb[3];
  to_bytes(color, rgb);
  for (int q = 0; q < quads; ++q) {
    const float* v = vertices.data() + std::size_t(q) * 16;  // 4 vertices × 4 floats
    float lo_x = v[0], hi_x = v[0], lo_y = v[1], hi_y = v[1];
    for (int k = 1; k < 4; ++k) {
      lo_x = std::min(lo_x, v[4 * k]), hi_x = std::max(hi_x, v[4 * k]);
      lo_y = std::min(lo_y, v[4 * k + 1]), hi_y = std::max(hi_y, v[4 * k + 1]);
    }
    const int x0 = std::max(0, x + int(std::lround(lo_x * float(scale))));
    const int x1 = std::min(image.width, x + int(std::lround(hi_x * float(scale))));
    const int y0 = std::max(0, y + int(std::lround(lo_y * float(scale))));
    const int y1 = std::min(image.height, y + int(std::lround(hi_y * float(scale))));
    for (int py = y0; py < y1; ++py)
      for (int px = x0; px < x1; ++px)
        std::copy(rgb, rgb + 3, image.pixel(px, py));
  }
}

}  // namespace scanmend
