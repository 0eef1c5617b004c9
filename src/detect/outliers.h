#pragma once
// Private to the detect module: step 1 of detect_holes (docs/detect.md, "Outliers"), the
// statistical outlier removal computed from the one kNN graph that also serves the boundary
// test and the orientation, with the graph kept across the removal.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend::detail {

struct OutlierOptions {
  std::size_t graph_k = 16;  ///< neighbours of the shared graph (at least 16: the score's k)
  bool remove = true;        ///< statistical outlier removal (k = 16, 3 σ, and > 2 × the mean)
  float neighbor_ratio = 0;  ///< DetectOptions::outlier_neighbor_ratio (0: no such test)
  /// Also drop clusters detached from the scan (DetectOptions::remove_detached_clusters) when
  /// the points' box is wider than this many spacings (median 6th-neighbour distances; 0: never).
  float detached_extent_spacings = 0;
};

/// Builds the kNN graph of `positions`, drops the outliers and renumbers the graph onto the kept
/// points (only rows next to an outlier are queried again).
/// @param pts       out: the kept points (working point j is input point kept[j])
/// @param tree_ptr  out: a tree over `pts`
/// @param graph     out: the kNN graph over `pts` (k = options.graph_k)
/// @param kept      out: input index of each working point, increasing
void remove_outliers_keeping_graph(std::span<const Vec3f> positions, const OutlierOptions& options,
                                   std::vector<Vec3f>& pts, std::unique_ptr<KdTree>& tree_ptr,
                                   KnnGraph& graph, std::vector<Index>& kept);

}  // namespace scanmend::detail
