#pragma once
// The scale-dependent umbrella operator of paper §6.3, Eq. 16 (after Desbrun et al.), on a kNN
// graph of a point set:
//   U(p_i) = Σ_j ε_ij (f(q_j) − f(p_i)),  ε_ij = (1/|q_j − p_i|) / Σ_k (1/|q_k − p_i|).
//
// As written, U is not symmetric (ε_ij ≠ ε_ji), so conjugate gradients does not apply. Its
// symmetric form multiplies row i by Σ_k 1/|q_k − p_i| and takes the union of the kNN
// neighbourhoods (an edge when j ∈ N(i) or i ∈ N(j)) with w_ij = w_ji = 1/|p_i − p_j|: the
// weighted graph Laplacian W − D. Row scaling does not change the solutions of U f = 0, so on
// the symmetrized graph the two forms define the same harmonic interpolation, and D − W is
// symmetric positive definite on the free block once every connected component has a fixed
// point. The Laplace solve uses that form (docs/poisson_warp.md).

#include <span>

#include <Eigen/SparseCore>

#include "scanmend/core/types.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

enum class UmbrellaForm {
  /// Eq. 16 as written: row i holds ε_ij over N(i) and −1 on the diagonal. Not symmetric.
  RowNormalized,
  /// W − D on the symmetrized graph, w_ij = w_ji = 1/|p_i − p_j|: symmetric, negative
  /// semi-definite, rows summing to zero.
  Symmetric,
};

struct UmbrellaOptions {
  UmbrellaForm form = UmbrellaForm::Symmetric;
  /// Edge lengths are clamped below this fraction of the median edge length, so that duplicate
  /// or nearly coincident points get a large but finite weight.
  float min_distance_ratio = 1e-3f;
};

/// The #P × #P umbrella matrix U with (U f)_i = U(p_i) for a per-point function f.
/// @param[in] points  #P points
/// @param[in] graph   kNN graph of `points` (graph.size() == #P)
/// Deterministic: built from the graph in index order.
Eigen::SparseMatrix<double> umbrella_laplacian(std::span<const Vec3f> points, const KnnGraph& graph,
                                               const UmbrellaOptions& options = {});

}  // namespace scanmend
