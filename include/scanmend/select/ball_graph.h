#pragma once
// A kNN graph with its points renumbered in a spatially coherent order, for growing many balls
// over it (the selector grows one per candidate centre, tens of thousands per hole: docs/select.md,
// "Speed"). In a scan's own order the points of one ball lie scattered over the arrays, so every
// visit is a cache miss; renumbered in a kd-tree's leaf order they are nearly contiguous.
// Growing follows the same edges in the same order, so the grown points (mapped back to the
// original indices) and their order are exactly those of the original graph.

#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct BallGraph {
  std::size_t k = 0;
  std::vector<Index> original;    ///< #P: the original index of each renumbered point
  std::vector<Index> renumbered;  ///< #P: the renumbered index of each original point
  std::vector<Index> rows;        ///< #P·k: row i lists the renumbered neighbours of point i,
                                  ///< in the original graph's order
  std::vector<Vec3f> positions;   ///< #P positions in the renumbered order

  std::size_t size() const { return original.size(); }
};

/// Renumbers `graph` and `positions` (#P each) in `order`.
/// @param order  a permutation of 0..#P−1 (KdTree::leaf_order() of the same points)
BallGraph make_ball_graph(const KnnGraph& graph, std::span<const Vec3f> positions,
                          std::span<const Index> order);

}  // namespace scanmend
