#pragma once
// Coloured ICP for the colour fill (paper §6.1, Eq. 12): correspondences are nearest neighbours
// in the 6-D space (x, y, z, s√w1 r, s√w2 g, s√w3 b), whose Euclidean distance is the paper's
//   d6 = [Δx² + Δy² + Δz² + w1 (sΔr)² + w2 (sΔg)² + w3 (sΔb)²]^½,
// and the rigid motion is estimated in closed form from the geometric positions of those pairs.
// Colour then pulls the source along surfaces that geometry alone leaves free to slide (a flat
// or cylindrical band).
//
// `s` is a length per colour unit: our colours are in [0, 1], the paper's presumably in
// [0, 255], and neither is commensurate with model coordinates, so Eq. 12 needs it. With
// w1 = w2 = w3 = 1/3, a black-to-white mismatch costs as much as a geometric offset of s.

#include <array>
#include <limits>
#include <span>

#include <Eigen/Core>

#include "scanmend/align/registration_result.h"
#include "scanmend/core/types.h"

namespace scanmend {

struct ColoredIcpOptions {
  std::array<float, 3> color_weights{1.f / 3, 1.f / 3, 1.f / 3};  ///< w1, w2, w3 of Eq. 12
  /// s above, in model units per colour unit; 0 picks default_color_scale(source).
  float color_scale = 0.f;
  /// Pairs farther apart than this in d6 are not correspondences (model units).
  float max_correspondence_distance = std::numeric_limits<float>::infinity();
  float trim_fraction = 1.f;  ///< as IcpOptions::trim_fraction
  IcpConvergence convergence;
};

/// The automatic colour scale: a quarter of the bounding-box diagonal of the points being
/// aligned (the source: a copied rim band, not the whole target scan). Over a rim band that is
/// about half the hole's radius, so a clear colour mismatch outweighs any in-band offset ICP
/// has to correct, while colour noise of a few percent stays near the sampling spacing.
float default_color_scale(std::span<const Vec3f> points);

/// Refines `initial` so that the transformed, coloured `source` fits the coloured target.
/// @param[in] source_points  #S source points
/// @param[in] source_colors  #S RGB in [0, 1]
/// @param[in] target_points  #T target points
/// @param[in] target_colors  #T RGB in [0, 1]
/// @param[in] initial        source → target transform to start from (may be mirrored)
/// The result's inlier_rmse is geometric; color_rmse is the RGB RMS of the pairs used.
/// Deterministic whatever the thread count.
RegistrationResult colored_icp(std::span<const Vec3f> source_points,
                               std::span<const Vec3f> source_colors,
                               std::span<const Vec3f> target_points,
                               std::span<const Vec3f> target_colors,
                               const Eigen::Matrix4f& initial = Eigen::Matrix4f::Identity(),
                               const ColoredIcpOptions& options = {});

}  // namespace scanmend
