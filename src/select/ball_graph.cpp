#include "scanmend/select/ball_graph.h"

#include "scanmend/core/error.h"

namespace scanmend {

BallGraph make_ball_graph(const KnnGraph& graph, std::span<const Vec3f> positions,
                          std::span<const Index> order) {
  const std::size_t n = positions.size();
  SCANMEND_CHECK(graph.size() == n || (graph.k == 0 && n <= 1),
                 "make_ball_graph: the graph must cover the positions");
  SCANMEND_CHECK(order.size() == n, "make_ball_graph: order must be a permutation of the points");
  BallGraph b;
  b.k = graph.k;
  b.original.assign(order.begin(), order.end());
  b.renumbered.assign(n, Index(n));
  for (std::size_t j = 0; j < n; ++j) {
    SCANMEND_CHECK(order[j] < n && b.renumbered[order[j]] == n,
                   "make_ball_graph: order must be a permutation of the points");
    b.renumbered[order[j]] = Index(j);
  }
  const std::size_t k = graph.k;
  b.rows.resize(n * k);
  b.positions.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Index i = b.original[j];
    b.positions[j] = positions[i];
    const Index* row = graph.indices.data() + std::size_t(i) * k;
    for (std::size_t m = 0; m < k; ++m)
      b.rows[j * k + m] = b.renumbered[row[m]];
  }
  return b;
}

}  // namespace scanmend
