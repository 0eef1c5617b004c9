#pragma once
// Private to the select module: the voxel of a point in a grid of cubes, as the candidate cover
// (rank_candidates.cpp) and the coarse cloud (coarse_cloud.cpp) both bin points.

#include <Eigen/Core>

#include "scanmend/core/types.h"

namespace scanmend::select_detail {

struct Voxel {
  Eigen::Array3i cell;  ///< integer coordinates, each in [0, 2^20]
  float d2 = 0;         ///< squared distance from the voxel's centre, in voxel sides
};

/// The voxel of side `side` holding `p`, counted from `origin` (the points' box corner).
/// Coordinates are capped at 2^20 so that the float-to-int cast stays defined for points far
/// away (a clump 1e17 away gave ~1e18 cells); such points share the last voxels.
inline Voxel voxel_of(const Vec3f& p, const Vec3f& origin, float side) {
  const Eigen::Array3f g = ((p - origin).array() / side).min(float(1 << 20));
  Voxel v;
  v.cell = g.floor().cast<int>();
  v.d2 = (g - v.cell.cast<float>() - 0.5f).matrix().squaredNorm();
  return v;
}

}  // namespace scanmend::select_detail
