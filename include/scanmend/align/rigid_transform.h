#pragma once
// Rigid motions as 4 × 4 matrices: the closed-form least-squares step of ICP (paper §6.1,
// Eqs. 10–11) and applying a transform to points and normals.
//
// Transforms are Eigen::Matrix4f [A t; 0 1] with A orthogonal. det A = +1 is a rotation; det A = −1
// is a rotation composed with a mirror, which the user may ask for (§6.1: "symmetrically reflect
// the patch"). Every estimator here returns a proper rotation, so composing it with a mirrored
// initial transform keeps the mirror.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/core/types.h"

namespace scanmend {

/// The proper rigid motion (rotation R, det R = +1, and translation t) minimizing
/// Σ w_i |R s_i + t − d_i|² in closed form (Kabsch / Umeyama without scale, SVD of the 3 × 3
/// cross-covariance, accumulated in double).
/// @param[in] source   #N points s_i
/// @param[in] target   #N points d_i, target[i] paired with source[i]
/// @param[in] weights  empty (all 1) or #N non-negative weights
/// Returns the identity when fewer than 3 pairs or zero total weight; with collinear pairs the
/// rotation about their line is left at the SVD's choice.
Eigen::Matrix4d estimate_rigid_motion(std::span<const Vec3f> source, std::span<const Vec3f> target,
                                      std::span<const double> weights = {});

/// `transform` applied to each point: #N points in, #N points out.
std::vector<Vec3f> transform_points(const Eigen::Matrix4f& transform,
                                    std::span<const Vec3f> points);

/// Normals under `transform`: multiplied by its orthogonal block A (A⁻ᵀ = A), renormalized.
std::vector<Vec3f> transform_normals(const Eigen::Matrix4f& transform,
                                     std::span<const Vec3f> normals);

/// A transform mirroring across the plane through `point` with unit normal `normal`
/// (det = −1). Compose it with a rigid initial alignment to copy a patch mirrored.
Eigen::Matrix4f mirror_transform(const Vec3f& point, const Vec3f& normal);

}  // namespace scanmend
