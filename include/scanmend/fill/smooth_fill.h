#pragma once
// The smooth fallback fill: a thin-plate spline height over the hole's plane, fitted to the rim
// band (the membrane of least bending, C¹ with the band), and colours harmonic from the rim's
// (a Laplace solve with Dirichlet values on the band, §6.2 with a zero guidance field).

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/core/types.h"
#include "scanmend/select/local_frame.h"

namespace scanmend {

/// h(x, y) = a0 + a1 x + a2 y + Σ w_i φ(|(x, y) − c_i|), φ(r) = r² log r, in a frame's
/// coordinates (scaled by `scale` for conditioning).
class ThinPlateSpline {
 public:
  ThinPlateSpline() = default;
  /// Fits the spline to `local` (#N ≥ 3 points as (x, y, h)) with smoothing `lambda` (added to
  /// the kernel diagonal, in units of scale²). Falls back to the least-squares plane when the
  /// system is singular.
  ThinPlateSpline(std::span<const Vec3f> local, float scale, double lambda = 1e-4);
  float height(float x, float y) const;
  /// ∂h/∂x, ∂h/∂y at (x, y).
  Eigen::Vector2f gradient(float x, float y) const;
  bool empty() const { return centers_.empty() && !plane_only_; }
  /// Adds `other` (fitted at the same scale): the sum of two thin-plate splines is one, over
  /// both sets of centres. A spline of another scale is not added (returns false).
  bool add(const ThinPlateSpline& other);

 private:
  std::vector<Eigen::Vector2d> centers_;
  Eigen::VectorXd weights_;
  Eigen::Vector3d affine_ = Eigen::Vector3d::Zero();
  double scale_ = 1;
  bool plane_only_ = false;
};

/// The smoothing λ (≥ `min_lambda`) of ThinPlateSpline(local, scale, λ) that minimizes the
/// generalized cross-validation score (Craven & Wahba 1979): the λ that best predicts each
/// height from the others, so white noise is smoothed and spatially coherent shape is kept.
/// With the affine part projected out and the kernel diagonalized once, each λ costs O(N); λ
/// is searched on a log grid up to 10³ × the largest kernel eigenvalue.
double gcv_lambda(std::span<const Vec3f> local, float scale, double min_lambda = 1e-4);

/// Harmonic interpolation of colours: free points get the Laplace solution with Dirichlet
/// values at the fixed points.
struct HarmonicColors {
  std::vector<Vec3f> colors;  ///< #free colours, in the order of `free_points`
  int iterations = 0;
  double residual = 0;
};

/// @param[in] fixed_points  #F points with known colours
/// @param[in] fixed_colors  #F colours
/// @param[in] free_points   #Q points to colour
/// The kNN graph (k = 8) is built over fixed and free points together.
HarmonicColors harmonic_colors(std::span<const Vec3f> fixed_points,
                               std::span<const Vec3f> fixed_colors,
                               std::span<const Vec3f> free_points);

}  // namespace scanmend
