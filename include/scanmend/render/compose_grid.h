#pragma once
// Side-by-side panels for the benchmark report (input / detected holes / result / close-ups),
// with optional captions drawn in stb_easy_font's built-in bitmap font.

#include <string>
#include <vector>

#include "scanmend/render/image.h"

namespace scanmend {

struct GridOptions {
  int gap = 8;                        ///< pixels between panels and around the grid
  Vec3f background = Vec3f(1, 1, 1);  ///< RGB in [0, 1], shows in gaps and unused cells
  /// Empty, or one caption per image (empty strings allowed), drawn under its panel.
  std::vector<std::string> labels;
  int label_scale = 2;  ///< font magnification (1: 6 px wide glyphs, 12 px lines)
  Vec3f label_color = Vec3f(0.1f, 0.1f, 0.1f);
};

/// The images laid out in rows of `columns` cells, each cell as large as the largest image
/// and each image centred in its cell. Throws PreconditionError for columns < 1, a negative gap,
/// or a label count that is neither 0 nor images.size(). An empty list gives an empty image.
Image compose_grid(const std::vector<Image>& images, int columns, const GridOptions& options = {});

}  // namespace scanmend
