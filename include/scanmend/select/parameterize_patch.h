#pragma once
// Least-squares local parameterization of a patch (paper §5.1, Eq. 1, after Zwicker et al. [34]).
//
// What we solve, and why. Eq. 1 asks for a map whose values meet positional constraints and
// whose second derivatives along rays are small. Zwicker et al. discretize the smoothness term
// on a point cloud by asking each point's parameter-space offsets to its neighbours to reproduce
// a local (tangent-plane) picture of them. We use that discretization directly, linearly:
//
//   minimize  Σ_i Σ_{j ∈ kNN(i)} ‖(U_j − U_i) − e_ij‖²  +  λ Σ_{c ∈ fixed} ‖U_c − ū_c‖²,
//
// where e_ij is the edge p_j − p_i laid into i's tangent plane (normal n_i), rescaled to its
// 3-D length and carried onto the reference plane by the minimal rotation n_i → w. On a flat
// patch e_ij is the planar projection and the solution is the projection itself; on a curved
// patch the map "unrolls" the surface, keeping edge lengths (the planar projection shrinks them
// by cos of the tilt). The system is sparse and symmetric positive definite once constrained;
// one Cholesky factorization (Eigen SimplicialLDLT) solves it for u and v together.
//
// Constraints: the hole context's rim is fixed at its projection on the fitted reference plane
// (§5.1, Fig. 6); for a patch without constraints the four corners of the four-sided patch can
// be fixed at their projections (the paper's choice) or, with none given, the map is pinned by a
// weak pull (weight 1e-4) toward the projection, which fixes translation and nothing else.
//
// Folds: a patch is rejected, with a reason, when its plane fit is poor, when a normal turns
// away from the reference plane (the projection is then not injective), or when the solved map
// flips orientation somewhere (the local Jacobian has a non-positive determinant).

#include <span>
#include <string>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/select/local_frame.h"

namespace scanmend {

struct ParameterizeOptions {
  std::size_t neighbors = 8;      ///< kNN edges per point of the smoothness term
  float constraint_weight = 1e3;  ///< λ for fixed points
  /// A patch is rejected when rms height / (patch radius in the plane) exceeds this.
  float max_relative_rms_height = 0.35f;
  /// ... or when some normal has n · w below this (the surface turns by more than ~78°).
  float min_normal_dot = 0.2f;
  /// ... or when more than this fraction of points have an orientation-flipping Jacobian.
  float max_flipped_fraction = 0.0f;
};

/// A positional constraint: patch point `local` (an index into the `indices` passed) at `uv`.
struct UvConstraint {
  std::size_t local = 0;
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();
};

struct PatchParameterization {
  std::vector<Eigen::Vector2f> uv;  ///< one per patch point, in the frame's (u, v) units
  bool valid = false;               ///< injective and not folded
  std::string reason;               ///< why it is not valid ("" when valid)
  float relative_rms_height = 0;    ///< plane-fit residual / patch radius
  float min_normal_dot = 1;         ///< smallest n · w
  std::size_t flipped = 0;          ///< points whose local Jacobian has det ≤ 0
  /// Sander et al.'s L2 stretch of the map from parameters to the surface, per point
  /// (sqrt((1/σ1² + 1/σ2²)/2) with σ the singular values of the surface → uv Jacobian): 1 is
  /// isometric. Mean and max over the patch.
  float mean_stretch = 0, max_stretch = 0;
  /// The same for plain planar projection, to show what the solve bought.
  float projection_mean_stretch = 0, projection_max_stretch = 0;
};

/// Parameterizes the patch `indices` over the reference plane of `frame`.
/// @param[in] positions  #P point locations
/// @param[in] normals    #P unit normals (consistently oriented with frame.w)
/// @param[in] indices    the patch (≥ 3 points)
/// @param[in] frame      its reference frame (from fit_local_frame)
/// @param[in] fixed      positional constraints (may be empty)
PatchParameterization parameterize_patch(std::span<const Vec3f> positions,
                                         std::span<const Vec3f> normals,
                                         std::span<const Index> indices, const LocalFrame& frame,
                                         std::span<const UvConstraint> fixed,
                                         const ParameterizeOptions& options = {});

/// Constraints fixing `points` (indices into the patch's `indices`) at their projection onto the
/// frame's plane: the hole boundary of §5.1 (Fig. 6), or the four corners of Fig. 5b.
std::vector<UvConstraint> project_constraints(std::span<const Vec3f> positions,
                                              std::span<const Index> indices,
                                              std::span<const std::size_t> points,
                                              const LocalFrame& frame);

}  // namespace scanmend
