#include "scanmend/spatial/knn_graph.h"

#include <algorithm>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

// Queries are issued in blocks so that progress can be reported from the master thread
// between parallel loops, without synchronization inside them.
constexpr std::size_t kBlock = 1 << 16;

}  // namespace

KnnGraph build_knn_graph(const KdTree& tree, std::size_t k, const ProgressCallback& progress) {
  const std::size_t n = tree.size();
  KnnGraph graph;
  graph.k = n > 0 ? std::min(k, n - 1) : 0;
  if (graph.k == 0) return graph;
  const std::size_t kk = graph.k;
  graph.indices.resize(n * kk);
  graph.sq_distances.resize(n * kk);
  const std::span<const Vec3f> points = tree.points();
  const std::span<const Index> order = tree.leaf_order();
  SCANMEND_CHECK(order.size() == n, "kd-tree leaf order does not cover its points");

  if (progress) progress("knn graph", 0.0);
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::ptrdiff_t end = std::ptrdiff_t(std::min(n, begin + kBlock));
#pragma omp parallel
    {
      // k + 1 results: the point itself comes back first (or among the zero-distance ties).
      std::vector<Index> idx(kk + 1);
      std::vector<float> d2(kk + 1);
#pragma omp for schedule(dynamic, 512)
      for (std::ptrdiff_t t = std::ptrdiff_t(begin); t < end; ++t) {
        const Index i = order[std::size_t(t)];
        const std::size_t found = tree.knn(points[i], kk + 1, idx.data(), d2.data());
        Index* out_i = graph.indices.data() + std::size_t(i) * kk;
        float* out_d = graph.sq_distances.data() + std::size_t(i) * kk;
        std::size_t m = 0;
        for (std::size_t j = 0; j < found && m < kk; ++j) {
          if (idx[j] == i) continue;
          out_i[m] = idx[j];
          out_d[m] = d2[j];
          ++m;
        }
        // Only reachable if the tree returned fewer than k + 1 points; keep rows well formed.
        for (; m < kk; ++m) {
          out_i[m] = out_i[m > 0 ? m - 1 : 0];
          out_d[m] = out_d[m > 0 ? m - 1 : 0];
        }
      }
    }
    if (progress) progress("knn graph", double(end) / double(n));
  }
  return graph;
}

}  // namespace scanmend
