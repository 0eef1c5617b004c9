#pragma once
// PCA frame of a surface patch (paper §5.1): principal directions u, v (the reference plane) and
// w (its normal), origin at the centre of mass.

#include <span>

#include "scanmend/core/types.h"

namespace scanmend {

struct LocalFrame {
  Vec3f origin = Vec3f::Zero();
  Vec3f u = Vec3f::UnitX();  ///< direction of largest spread
  Vec3f v = Vec3f::UnitY();  ///< w × u
  Vec3f w = Vec3f::UnitZ();  ///< direction of least spread: the reference plane's normal
  /// Covariance eigenvalues along u, v, w (descending), per point.
  Vec3f eigenvalues = Vec3f::Zero();
  float rms_height = 0;   ///< root mean square of (p − origin) · w over the fitted points
  std::size_t count = 0;  ///< points fitted

  /// (x, y, h): coordinates of `p` in the frame.
  Vec3f to_local(const Vec3f& p) const {
    const Vec3f d = p - origin;
    return {d.dot(u), d.dot(v), d.dot(w)};
  }
  Vec3f to_world(const Vec3f& l) const { return origin + l.x() * u + l.y() * v + l.z() * w; }
};

/// Fits the PCA frame of the points `indices` of `positions`.
/// @param[in] positions  #P point locations
/// @param[in] indices    the patch (at least 3 points)
/// @param[in] up  w is oriented so that w · up ≥ 0 (pass the patch's mean normal); zero leaves
///                the eigen-solver's sign
/// The frame is right-handed (v = w × u). Sums are serial in `indices` order: deterministic.
LocalFrame fit_local_frame(std::span<const Vec3f> positions, std::span<const Index> indices,
                           const Vec3f& up = Vec3f::Zero());

/// fit_local_frame(positions, indices, mean_normal(normals, indices)) in one pass over the
/// points, with the mean normal returned in `mean_normal_out`: equal results bit for bit (the
/// selector fits tens of thousands of patches per hole).
/// @param[in] normals  #P normals
LocalFrame fit_local_frame(std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                           std::span<const Index> indices, Vec3f& mean_normal_out);

/// The same plane with its origin moved to the projection of `point` onto it (rms_height is
/// unchanged: it measures the fit, not the origin).
LocalFrame recenter_frame(const LocalFrame& frame, const Vec3f& point);

/// Mean of the normals `indices` of `normals` (not normalized; zero when empty).
Vec3f mean_normal(std::span<const Vec3f> normals, std::span<const Index> indices);

}  // namespace scanmend
