#pragma once
// A coarser copy of a cloud for ranking the candidates of holes much larger than the sampling
// spacing (docs/select.md, "Large holes"): the signatures and the dense descriptor are averages
// over a patch and a 4 × 24 polar grid, which a couple of thousand points per patch resolve as
// well as the tens of thousands a large hole's patch holds at full resolution.

#include <cstdint>
#include <memory>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/select/rank_candidates.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct CoarseCloud {
  /// #C representatives: positions, normals and colours (when present) of input points.
  PointCloud cloud;
  std::vector<Index> source;  ///< #C: the input index of each representative, increasing
  std::vector<Index> rep_of;  ///< #P: the representative of each input point's cell
  std::vector<float> k1, k2;  ///< #C curvatures (empty when the input context has none)
  /// #C: set when any input point of the cell is excluded (near a hole or the border).
  std::vector<std::uint8_t> excluded;
  std::unique_ptr<KdTree> tree;  ///< over cloud.positions
  KnnGraph graph;                ///< 10-NN graph of cloud.positions
  float cell = 0;                ///< the cell size: the coarse sampling spacing

  /// The selector's view of it (points into this object).
  SelectContext context() const;
};

/// One representative per cubic cell of size `cell` and normal direction (the dominant axis of
/// the normal and its sign, so that the two sides of a thin part stay apart): the cell's point
/// nearest the cell centre (ties by index). Deterministic.
/// @param[in] cloud  #P points with normals
/// @param[in] ctx    its curvatures and exclusion mask (tree and graph are not read)
/// @param[in] cell   > 0
CoarseCloud coarsen_for_selection(const PointCloud& cloud, const SelectContext& ctx, float cell);

}  // namespace scanmend
