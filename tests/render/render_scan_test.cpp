#include <gtest/gtest.h>

#include "scanmend/io/ply.h"
#include "scanmend/render/render_points.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

// Background pixels not connected (4-neighbours) to the picture's border: gaps between splats
// that show through the surface, as a fraction of the surface pixels.
double enclosed_background(const Image& image) {
  const int w = image.width, h = image.height;
  auto bg = [&](int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
  };
  std::vector<std::uint8_t> outside(std::size_t(w) * h, 0);
  std::vector<std::pair<int, int>> stack;
  auto push = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::uint8_t& o = outside[std::size_t(y) * w + x];
    if (o || !bg(x, y)) return;
    o = 1;
    stack.emplace_back(x, y);
  };
  for (int x = 0; x < w; ++x)
    push(x, 0), push(x, h - 1);
  for (int y = 0; y < h; ++y)
    push(0, y), push(w - 1, y);
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    push(x + 1, y), push(x - 1, y), push(x, y + 1), push(x, y - 1);
  }
  std::size_t holes = 0, surface = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!bg(x, y))
        ++surface;
      else if (!outside[std::size_t(y) * w + x])
        ++holes;
    }
  return surface ? double(holes) / double(surface) : 1.0;
}

TEST(RenderScan, ClosedBunnyHasNoGapsBetweenSplats) {
  SCANMEND_REQUIRE_DATA(path, "bunny_closed.ply");
  const PointCloud bunny = read_ply(path).cloud;
  RenderOptions o;
  o.width = 400;
  o.height = 400;
  const RenderResult r = render_points(bunny, o);
  EXPECT_EQ(r.points_drawn, bunny.size());
  EXPECT_GT(r.covered_pixels, 400u * 400u / 4);
  // The closed bunny shows no background through its surface from this view.
  EXPECT_LT(enclosed_background(r.image), 0.001);
}

TEST(RenderScan, ChameleonShowsItsOwnColours) {
  SCANMEND_REQUIRE_DATA(path, "chameleon_rgb.ply");
  const PointCloud chameleon = read_ply(path).cloud;
  ASSERT_TRUE(chameleon.has_colors());
  RenderOptions o;
  o.width = 400;
  o.height = 300;
  o.shading = false;
  const RenderResult r = render_points(chameleon, o);
  // Unshaded, every surface pixel is a blend of the scan's colours: its mean is near theirs.
  Vec3f mean_points = Vec3f::Zero(), mean_pixels = Vec3f::Zero();
  for (const Vec3f& c : chameleon.colors)
    mean_points += c;
  mean_points /= float(chameleon.size());
  std::size_t n = 0;
  for (int y = 0; y < r.image.height; ++y)
    for (int x = 0; x < r.image.width; ++x) {
      const std::uint8_t* p = r.image.pixel(x, y);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
      mean_pixels += Vec3f(p[0], p[1], p[2]) / 255.0f;
      ++n;
    }
  ASSERT_GT(n, 10000u);
  mean_pixels /= float(n);
  EXPECT_LT((mean_pixels - mean_points).norm(), 0.08f);
}

}  // namespace
}  // namespace scanmend
