#pragma once
// Consistent orientation of unoriented normals by propagation along a minimum spanning tree of
// the neighbour graph (Hoppe et al. 1992, §3.3), turned outward on closed models.

#include <cstddef>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/progress.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct OrientNormalsOptions {
  /// Neighbours per point taken from the graph (the first min(k, graph.k)); the graph is
  /// symmetrized, so i–j is an edge when either point lists the other.
  std::size_t k = 10;
  /// Turn each connected component so that its normals point away from its inside (a
  /// divergence-theorem vote, see docs/normals.md). When false, each component keeps the sign
  /// of its seed (its lowest-index point).
  bool outward = true;
  /// Weight of the cross-sheet penalty added to Hoppe's edge weight 1 − |n_i·n_j|: the mean of
  /// |n_i·ê| and |n_j·ê| for the edge direction ê. 0 gives Hoppe et al.'s original weight; 0.25–1
  /// measured alike on the armadillo's thin parts, 2 worse (docs/normals.md).
  float tangency_weight = 0.5f;
  ProgressCallback progress;  ///< stage "orient normals"
};

struct OrientNormalsResult {
  std::size_t components = 0;  ///< connected components of the symmetrized graph
  std::size_t flipped = 0;     ///< normals whose sign was changed
};

/// Orients `normals` (#P unit vectors, one per point of `cloud`, changed in place) so that
/// neighbours agree. `graph` must have been built over `cloud.positions`.
OrientNormalsResult orient_normals_mst(const PointCloud& cloud, const KnnGraph& graph,
                                       std::vector<Vec3f>& normals,
                                       const OrientNormalsOptions& options = {});

}  // namespace scanmend
