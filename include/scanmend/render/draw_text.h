#pragma once
// Captions in stb_easy_font's built-in segment font (Debian libstb-dev), for labelling panels.

#include <string>

#include "scanmend/render/image.h"

namespace scanmend {

/// Height in pixels of one line of text at `scale` (12 × scale).
int text_line_height(int scale);
/// Width in pixels of the widest line of `text` at `scale`.
int text_width(const std::string& text, int scale);

/// Draws `text` (printable ASCII, other bytes shown as '?'; '\n' starts a new line) with its
/// top-left corner at (x, y), magnified by `scale` ≥ 1, clipped to the image. `color` is RGB in
/// [0, 1].
void draw_text(Image& image, int x, int y, const std::string& text, const Vec3f& color,
               int scale = 1);

}  // namespace scanmend
