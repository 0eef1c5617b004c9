#pragma once
// The k-nearest-neighbour graph of a whole cloud, built once and shared by the stages that need
// neighbourhoods (normals, orientation, spacing, boundary tests).

#include <cstddef>
#include <span>
#include <vector>

#include "scanmend/core/progress.h"
#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {

/// #P × k neighbour lists, row-major: row i holds the k nearest other points of point i, nearest
/// first, ties broken by index. A point is never its own neighbour (an exact duplicate of it is
/// a neighbour at distance 0).
struct KnnGraph {
  std::size_t k = 0;                ///< neighbours per point
  std::vector<Index> indices;       ///< #P·k neighbour indices
  std::vector<float> sq_distances;  ///< #P·k squared distances, matching `indices`

  /// Number of points #P.
  std::size_t size() const { return k ? indices.size() / k : 0; }
  /// The k neighbours of point i, nearest first.
  std::span<const Index> neighbors(Index i) const {
    return {indices.data() + std::size_t(i) * k, k};
  }
  /// Their squared distances.
  std::span<const float> sq_distances_of(Index i) const {
    return {sq_distances.data() + std::size_t(i) * k, k};
  }
};

/// Builds the kNN graph of every point of `tree` (#P = tree.size()).
/// @param k  neighbours per point; reduced to #P − 1 when the cloud has fewer than k + 1 points
///           (the result's `k` says what was used; an empty or one-point cloud gives k = 0).
/// @param progress  stage "knn graph", called from one thread.
/// Queries run in parallel (OpenMP) in the tree's leaf order, which keeps consecutive queries in
/// cache; each row is written by one thread, so the graph does not depend on the thread count.
KnnGraph build_knn_graph(const KdTree& tree, std::size_t k, const ProgressCallback& progress = {});

}  // namespace scanmend
