#include "scanmend/render/compose_grid.h"

#include <algorithm>

#include "scanmend/core/error.h"
#include "scanmend/render/draw_text.h"

namespace scanmend {

Image compose_grid(const std::vector<Image>& images, int columns, const GridOptions& options) {
  SCANMEND_CHECK(columns >= 1, "compose_grid needs at least one column");
  SCANMEND_CHECK(options.gap >= 0, "compose_grid gap must be >= 0");
  SCANMEND_CHECK(options.labels.empty() || options.labels.size() == images.size(),
                 "compose_grid needs no labels or one per image");
  SCANMEND_CHECK(options.label_scale >= 1, "label_scale must be >= 1");
  if (images.empty()) return Image{};

  int cell_w = 0, cell_h = 0, label_h = 0;
  for (const Image& image : images) {
    cell_w = std::max(cell_w, image.width);
    cell_h = std::max(cell_h, image.height);
  }
  for (const std::string& label : options.labels) {
    if (label.empty()) continue;
    cell_w = std::max(cell_w, text_width(label, options.label_scale));
    const int lines = 1 + int(std::count(label.begin(), label.end(), '\n'));
    label_h = std::max(label_h, lines * text_line_height(options.label_scale));
  }
  if (label_h > 0) label_h += options.gap / 2;

  const int count = int(images.size());
  const int cols = std::min(columns, count);
  const int rows = (count + cols - 1) / cols;
  const int gap = options.gap;
  Image grid = make_image(gap + cols * (cell_w + gap), gap + rows * (cell_h + label_h + gap),
                          options.background);
  for (int k = 0; k < count; ++k) {
    const int cell_x = gap + (k % cols) * (cell_w + gap);
    const int cell_y = gap + (k / cols) * (cell_h + label_h + gap);
    const Image& image = images[std::size_t(k)];
    blit(image, grid, cell_x + (cell_w - image.width) / 2, cell_y + (cell_h - image.height) / 2);
    if (!options.labels.empty() && !options.labels[std::size_t(k)].empty()) {
      const std::string& label = options.labels[std::size_t(k)];
      const int w = text_width(label, options.label_scale);
      draw_text(grid, cell_x + (cell_w - w) / 2, cell_y + cell_h + gap / 2, label,
                options.label_color, options.label_scale);
    }
  }
  return grid;
}

}  // namespace scanmend
