#pragma once
// Basic types shared by every module.

#include <cstdint>

#include <Eigen/Core>

namespace scanmend {

/// Index of a point in a PointCloud. 32 bits hold 4 billion points, far above the
/// --max-points cap, and halve the memory of kNN graphs against 64-bit indices.
using Index = std::uint32_t;

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;

}  // namespace scanmend
