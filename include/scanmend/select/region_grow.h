#pragma once
// Region growing over a kNN graph: the connected part of a point set reachable from seeds through
// graph edges whose endpoints both pass a test. Growing over the graph instead of taking every
// point of a ball keeps a patch on its own sheet of the surface (§5.1's "recursive" check).

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/select/ball_graph.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

/// Reusable visit marks for repeated growth on one graph (one per thread). Clearing is O(1).
class RegionGrower {
 public:
  explicit RegionGrower(std::size_t point_count) : stamp_(point_count, 0) {}

  /// Appends to `out` the points reachable from `seeds` (each seed that passes `accept`), in
  /// breadth-first order with neighbours in graph order: deterministic.
  /// @param graph   kNN graph of the cloud (edges are followed in both stored directions only;
  ///                a kNN graph is not symmetric, which is what we want for a front)
  /// @param accept  accept(i): may point i belong to the region?
  void grow(const KnnGraph& graph, std::span<const Index> seeds,
            const std::function<bool(Index)>& accept, std::vector<Index>& out);

  /// grow() from one seed with accept(i) = |positions[i] − center|² ≤ radius² (the selector's
  /// patch ball), without the std::function call per visited point: the same points in the
  /// same order.
  void grow_ball(const KnnGraph& graph, Index seed, std::span<const Vec3f> positions,
                 const Vec3f& center, float radius, std::vector<Index>& out);

  /// grow_ball() over a renumbered graph (the grower built for graph.size() points), in its
  /// numbering: mapped through graph.original, the appended points and their order are those
  /// grow_ball() over the original graph appends.
  /// @param seed  a renumbered index (graph.renumbered[original seed])
  void grow_ball(const BallGraph& graph, Index seed, const Vec3f& center, float radius,
                 std::vector<Index>& out);

 private:
  /// The ball growth over `k` neighbour indices per point (`rows`) and their positions.
  void grow_ball_rows(const Vec3f* positions, const Index* rows, std::size_t k, Index seed,
                      const Vec3f& center, float radius, std::vector<Index>& out);

  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
  std::vector<Index> queue_;
  std::vector<Index> ball_queue_;  ///< grow_ball's queue, #P + 1 once used
};

}  // namespace scanmend
