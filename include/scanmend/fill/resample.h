#pragma once
// New samples for a hole at the rim's density: a hexagonal lattice in the hole's plane, clipped
// to the rim (a star-shaped outline around the hole's centre), so that new points are as far
// apart as the rim's neighbours, with neither clumps nor gaps.

#include <span>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

/// The hole's outline in its plane: rim radius per angular sector around the centre.
class RimOutline {
 public:
  /// @param[in] rim_xy  #R rim points' in-plane coordinates (x, y) about the hole's centre
  /// @param[in] fallback_radius  the radius of sectors no rim point falls in when all are empty
  /// Each of `sectors` sectors takes the smallest rim radius in it (the rim's inner edge);
  /// empty sectors are interpolated from their nearest non-empty neighbours.
  RimOutline(std::span<const Eigen::Vector2f> rim_xy, float fallback_radius, int sectors = 48);
  /// Rim radius in the direction of (x, y), linearly interpolated between sector centres.
  float radius(float x, float y) const;
  float max_radius() const;

 private:
  std::vector<float> radius_;
};

/// Points of a hexagonal lattice of edge `spacing` (one lattice point at the origin) with
/// radius < outline.radius(direction) + margin. Row-major, deterministic.
std::vector<Eigen::Vector2f> hex_samples(const RimOutline& outline, float spacing, float margin);

}  // namespace scanmend
