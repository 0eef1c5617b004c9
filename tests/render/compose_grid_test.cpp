#include "scanmend/render/compose_grid.h"

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/render/draw_text.h"

namespace scanmend {
namespace {

bool has_color(const Image& image, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const std::uint8_t* p = image.pixel(x, y);
  return p[0] == r && p[1] == g && p[2] == b;
}

TEST(ComposeGrid, LaysOutCellsOfTheLargestSizeWithGaps) {
  const std::vector<Image> images = {make_image(40, 30, Vec3f(1, 0, 0)),
                                     make_image(20, 10, Vec3f(0, 1, 0)),
                                     make_image(40, 30, Vec3f(0, 0, 1))};
  GridOptions o;
  o.gap = 5;
  const Image grid = compose_grid(images, 2, o);
  EXPECT_EQ(grid.width, 5 + 2 * (40 + 5));
  EXPECT_EQ(grid.height, 5 + 2 * (30 + 5));
  EXPECT_TRUE(has_color(grid, 5, 5, 255, 0, 0));        // first cell's corner
  EXPECT_TRUE(has_color(grid, 44, 34, 255, 0, 0));      // and its last pixel
  EXPECT_TRUE(has_color(grid, 2, 2, 255, 255, 255));    // the gap
  EXPECT_TRUE(has_color(grid, 47, 20, 255, 255, 255));  // between the cells
  // The small image is centred in its cell: cell x 50..89, y 5..34.
  EXPECT_TRUE(has_color(grid, 50 + 10, 5 + 10, 0, 255, 0));
  EXPECT_TRUE(has_color(grid, 50 + 29, 5 + 19, 0, 255, 0));
  EXPECT_TRUE(has_color(grid, 50 + 9, 5 + 10, 255, 255, 255));
  EXPECT_TRUE(has_color(grid, 5, 40, 0, 0, 255));       // second row
  EXPECT_TRUE(has_color(grid, 60, 50, 255, 255, 255));  // unused cell
}

TEST(ComposeGrid, LabelsGoUnderTheirPanels) {
  const std::vector<Image> images = {make_image(100, 50, Vec3f(0.5f, 0.5f, 0.5f)),
                                     make_image(100, 50, Vec3f(0.5f, 0.5f, 0.5f))};
  GridOptions o;
  o.labels = {"input", ""};
  o.label_color = Vec3f(1, 0, 0);
  const Image grid = compose_grid(images, 2, o);
  EXPECT_GT(grid.height, o.gap + 50 + o.gap);
  int red_left = 0, red_right = 0;
  for (int y = o.gap + 50; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      if (has_color(grid, x, y, 255, 0, 0)) (x < grid.width / 2 ? red_left : red_right)++;
  EXPECT_GT(red_left, 20);
  EXPECT_EQ(red_right, 0);
  o.labels = {"one"};
  EXPECT_THROW(compose_grid(images, 2, o), PreconditionError);
  EXPECT_THROW(compose_grid(images, 0), PreconditionError);
  EXPECT_TRUE(compose_grid({}, 3).empty());
}

TEST(DrawText, DrawsInsideItsBoxAndClips) {
  Image image = make_image(200, 40);
  const std::string text = "Hole 3: dE 2.5";
  draw_text(image, 10, 5, text, Vec3f(0, 0, 0), 2);
  const int w = text_width(text, 2), h = text_line_height(2);
  int inside = 0, outside = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (has_color(image, x, y, 0, 0, 0))
        (x >= 10 && x < 10 + w && y >= 5 && y < 5 + h ? inside : outside)++;
  EXPECT_GT(inside, 100);
  EXPECT_EQ(outside, 0);
  draw_text(image, 190, 35, "clipped \xff", Vec3f(0, 0, 0), 3);  // no out-of-range writes
  EXPECT_EQ(text_width("ab\nabcd", 1), text_width("abcd", 1));
}

}  // namespace
}  // namespace scanmend
