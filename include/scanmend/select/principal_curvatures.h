#pragma once
// Principal curvatures and directions of a point cloud by normal voting (paper §5.2.1,
// Eqs. 2–6, after Page et al.'s normal voting). Each neighbour q_i of p votes a normal curvature
// κ_i along the tangent direction T_i toward q_i; the votes are assembled into the tensor
// M̃_p = 1/(2π) Σ ω_i κ_i T_i T_iᵀ whose eigenvalues m1 ≥ m2 give κ1 = 3 m1 − m2 and
// κ2 = 3 m2 − m1 (Eq. 3).
//
// Sign convention: with outward normals, a convex surface has positive curvature (a sphere of
// radius R gives κ1 = κ2 = +1/R); flipping every normal flips every sign.

#include <cstddef>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

/// How the votes (T_i, κ_i) become the tensor M̃_p.
enum class CurvatureEstimator {
  /// Eq. 6 with ω_i = 2π / m. Biased toward the directions where neighbours crowd.
  VotingUniform,
  /// Eq. 6 with ω_i = half the angle between T_i's angular neighbours in the tangent plane, so
  /// that each vote stands for the sector of directions it samples (Σ ω_i = 2π).
  VotingCoverage,
  /// Beyond Eq. 6: fits Euler's form κ(θ) = A + B cos 2θ + C sin 2θ to the votes by least
  /// squares (weighted as VotingCoverage) and takes M̃_p as the exact integral of Eq. 2 for it.
  /// A sum of ω_i T_i T_iᵀ over a dozen directions is not isotropic, which splits κ1 and κ2 even
  /// on a sphere (measured ±6 % with k = 16 under VotingCoverage, ±20 % under VotingUniform);
  /// the fit is exact for any quadric-like neighbourhood with three or more directions. Falls
  /// back to VotingCoverage when the votes span fewer than three directions.
  EulerFit,
};

/// How Δs of Eq. 4 is estimated from the chord |q_i − p|.
enum class ArcLength {
  /// Δs = |q_i − p|: underestimates the arc, overestimating |κ| by a factor ≈ 1 + Δθ²/24
  /// (measured on a 4000-point sphere under EulerFit: +0.05 % at k = 16).
  Chord,
  /// Δs = chord · (Δθ/2) / sin(Δθ/2): the arc of the circle through p and q_i that turns by Δθ,
  /// exact on a sphere or along a cylinder's circular section.
  CircularArc,
};

struct CurvatureOptions {
  std::size_t k = 16;  ///< neighbours per point (the point itself excluded); widen under noise
  CurvatureEstimator estimator = CurvatureEstimator::EulerFit;
  ArcLength arc_length = ArcLength::CircularArc;
};

struct PrincipalCurvatures {
  std::vector<float> k1;  ///< #P maximum principal curvature (k1 ≥ k2)
  std::vector<float> k2;  ///< #P minimum principal curvature
  std::vector<Vec3f> d1;  ///< #P unit principal direction of k1 (tangent, sign arbitrary)
  std::vector<Vec3f> d2;  ///< #P unit principal direction of k2 (d2 = N × d1)
  /// Points with fewer than two usable neighbours (coincident or along the normal): k1 = k2 = 0
  /// and d1, d2 an arbitrary tangent frame.
  std::size_t degenerate = 0;
};

/// Estimates the principal curvatures of every point of `cloud`.
/// @param[in] cloud  #P points with #P unit normals, consistently oriented (outward for the
///                   documented signs); throws PreconditionError without normals
/// @param[in] tree   kd-tree over cloud.positions
/// @param[in] options  neighbourhood size, estimator and arc-length model
/// Deterministic whatever the OpenMP thread count (each point written independently).
PrincipalCurvatures estimate_principal_curvatures(const PointCloud& cloud, const KdTree& tree,
                                                  const CurvatureOptions& options = {});

/// The same from the cloud's kNN graph instead of kd-tree queries: identical results (a graph
/// row is the tree's (k + 1)-query without the point itself, ties broken by index) without
/// querying again (on the 418k-point dragon the queries were 40 % of the estimate).
/// @param[in] graph  kNN graph of cloud.positions with graph.k ≥ options.k
PrincipalCurvatures estimate_principal_curvatures(const PointCloud& cloud, const KnnGraph& graph,
                                                  const CurvatureOptions& options = {});

}  // namespace scanmend
