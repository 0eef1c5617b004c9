#pragma once
// Internal to the render module: what render_points measures on a random sample of the cloud.

#include <span>

#include "scanmend/core/types.h"

namespace scanmend::render_detail {

struct CloudSample {
  float spacing = 0;  ///< 1 / sqrt(points per unit area); 0 for fewer than 2 distinct points
  /// Among pairs of sampled neighbours with non-zero normals, the fraction whose normals point
  /// to opposite sides (n_i · n_j < 0): near 0 for consistently oriented normals, near 0.5 for
  /// unoriented ones. 0 without normals.
  double flipped_fraction = 0;
};

/// `normals` is empty or one per position.
CloudSample sample_cloud(std::span<const Vec3f> positions, std::span<const Vec3f> normals);

}  // namespace scanmend::render_detail
