#pragma once
// Colours that tell holes apart in --marked clouds and rendered pictures.

#include "scanmend/core/types.h"

namespace scanmend::cli {

/// A saturated colour for hole `id` (cycles through 8 hues).
inline Vec3f hole_color(int id) {
  static const Vec3f kPalette[] = {
      {0.90f, 0.10f, 0.10f}, {0.10f, 0.45f, 0.95f}, {0.10f, 0.75f, 0.20f}, {0.95f, 0.60f, 0.05f},
      {0.65f, 0.15f, 0.85f}, {0.05f, 0.80f, 0.80f}, {0.95f, 0.20f, 0.65f}, {0.55f, 0.35f, 0.10f}};
  return kPalette[(id % 8 + 8) % 8];
}

/// The colour of an open scan's outer border.
inline Vec3f border_color() {
  return {1.0f, 0.85f, 0.0f};
}

}  // namespace scanmend::cli
