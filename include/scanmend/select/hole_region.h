#pragma once
// The hole to be filled, as the selector needs it. The selector does not depend on the detector:
// the pipeline builds a HoleRegion from a detected hole, or from a user's selection (§5.3).

#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

struct HoleRegion {
  Vec3f center = Vec3f::Zero();  ///< a point at the middle of the hole (need not be on a sample)
  /// Approximate surface normal across the hole (any orientation; the selector orients its frame
  /// by the surrounding points' normals and uses this only to keep the hole's own sheet).
  Vec3f normal = Vec3f::UnitZ();
  float radius = 0;  ///< radius of the hole: max distance from `center` to its rim, > 0
  /// Indices of the hole's rim points in the cloud. May be empty: the hole region is then the
  /// disc of `radius` around `center`.
  std::vector<Index> boundary;
};

}  // namespace scanmend
