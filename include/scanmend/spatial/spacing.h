#pragma once
// The sampling spacing of a cloud: how far apart its points are. Later stages size their grids
// and neighbourhoods from it (the hole detector's cell size, the filler's resampling density).

#include <cstddef>

#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct SpacingOptions {
  /// The neighbour rank of `median_kth` and `p90_kth`. 6 is the hexagonal ring of a uniformly
  /// sampled surface: its distance is about one spacing and is insensitive to the duplicated or
  /// paired samples that make the nearest-neighbour distance unreliable on real scans.
  std::size_t k = 6;
  /// Points sampled (evenly by index, so deterministically) when the cloud is larger.
  std::size_t max_samples = 100000;
};

/// Distances from sampled points to their neighbours (other points only, never themselves).
struct SpacingStats {
  float mean_nn = 0;        ///< mean distance to the nearest neighbour (the benchmark's s)
  float median_nn = 0;      ///< median distance to the nearest neighbour
  float median_kth = 0;     ///< median distance to the k-th neighbour: *the* sampling spacing
  float p90_kth = 0;        ///< 90th percentile of the k-th neighbour distance (gaps between lines)
  std::size_t k = 0;        ///< neighbour rank used (reduced when the cloud has ≤ k points)
  std::size_t samples = 0;  ///< points sampled
};

/// Estimates the spacing of the points of `tree`. All zeros for clouds of fewer than 2 points.
SpacingStats estimate_spacing(const KdTree& tree, const SpacingOptions& options = {});

/// The same figures read off an existing kNN graph instead of queried again: the same sampled
/// points (evenly by index) and, since a row holds a point's nearest other points in the tree's
/// order, the same distances. Needs graph.k ≥ options.k or graph.k = #P − 1 (PreconditionError).
SpacingStats estimate_spacing(const KnnGraph& graph, const SpacingOptions& options = {});

}  // namespace scanmend
