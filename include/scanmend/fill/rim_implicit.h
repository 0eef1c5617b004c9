#pragma once
// The rim band as an implicit surface: a 3-D polyharmonic spline f with f = 0 on the band's
// points and f = ±ε a distance ε along their normals (Carr et al. 2001's off-surface points).
// Its zero set spans a hole in three dimensions, so it follows a rim that curves away from any
// one plane, where a height field over the plane extrapolates the band's slopes (docs/fill.md,
// "Session 12: the rim as an implicit surface").

#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/core/types.h"

namespace scanmend {

/// f(x) = Σ w_i |x − c_i|³ + a0 + a·x, in coordinates centred on `center` and scaled by `scale`
/// (for conditioning); f is about the signed distance near the band, positive on the side its
/// normals face.
class RimImplicit {
 public:
  RimImplicit() = default;
  /// Fits f to #N `points` with their unit `normals` (same length) and the off-surface distance
  /// `offset` (world units, > 0). `smoothing` is added to the kernel's diagonal (in the scaled
  /// coordinates): 0 interpolates; larger values trade the constraints for less bending, for
  /// noisy points and normals. ok() is false when there are fewer than 4 points or the system
  /// is singular.
  RimImplicit(std::span<const Vec3f> points, std::span<const Vec3f> normals, float offset,
              const Vec3f& center, float scale, double smoothing = 0);
  bool ok() const { return !centers_.empty(); }
  /// f at a world point (0 when not ok()).
  double value(const Vec3f& x) const;
  /// The zero of f on origin + t·dir (dir a unit vector) nearest t = 0 with |t| ≤ reach, found
  /// by stepping outward in both directions by `step` until f changes sign, then bisecting to
  /// a thousandth of `step`. Returns false (t untouched) when there is none.
  bool root_along(const Vec3f& origin, const Vec3f& dir, float reach, float step, float& t) const;

 private:
  std::vector<Eigen::Vector3d> centers_;
  Eigen::VectorXd weights_;
  Eigen::Vector4d affine_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double scale_ = 1;
};

}  // namespace scanmend
