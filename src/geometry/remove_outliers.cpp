#include "scanmend/geometry/remove_outliers.h"

#include <cmath>

#include "scanmend/core/error.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

NeighborDistanceScores neighbor_distance_scores(const KnnGraph& graph, std::size_t k) {
  SCANMEND_CHECK(k >= 1 && k <= graph.k, "neighbor_distance_scores: k must be in 1..graph.k");
  const std::size_t n = graph.size();
  NeighborDistanceScores out;
  out.score.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
    double sum = 0;
    for (const float d2 : graph.sq_distances_of(Index(t)).first(k))
      sum += std::sqrt(double(d2));
    out.score[std::size_t(t)] = float(sum / double(k));
  }
  // Serial sums in index order: the same statistics whatever the thread count.
  double sum = 0;
  for (const float s : out.score)
    sum += s;
  out.mean = n ? sum / double(n) : 0.0;
  double var = 0;
  for (const float s : out.score)
    var += (s - out.mean) * (s - out.mean);
  out.stddev = n > 1 ? std::sqrt(var / double(n - 1)) : 0.0;
  return out;
}

OutlierResult remove_statistical_outliers(const KdTree& tree, const OutlierOptions& options) {
  SCANMEND_CHECK(options.std_ratio >= 0, "remove_statistical_outliers: std_ratio must be >= 0");
  OutlierResult result;
  const std::size_t n = tree.size();
  const KnnGraph graph = build_knn_graph(tree, options.k);
  if (graph.k == 0) {  // nothing to compare with: keep everything
    for (Index i = 0; i < n; ++i)
      result.inliers.push_back(i);
    return result;
  }
  const NeighborDistanceScores scores = neighbor_distance_scores(graph, graph.k);
  const double mean = scores.mean, stddev = scores.stddev;
  const std::vector<float>& score = scores.score;
  const double threshold = mean + double(options.std_ratio) * stddev;
  for (Index i = 0; i < n; ++i)
    (score[i] > threshold ? result.outliers : result.inliers).push_back(i);
  result.mean_distance = float(mean);
  result.stddev = float(stddev);
  return result;
}

RadiusOutlierResult remove_radius_outliers(const KdTree& tree,
                                           const RadiusOutlierOptions& options) {
  SCANMEND_CHECK(options.radius > 0, "remove_radius_outliers: radius must be > 0");
  const std::size_t n = tree.size();
  const std::span<const Vec3f> points = tree.points();
  std::vector<std::uint32_t> count(n);
#pragma omp parallel
  {
    std::vector<Neighbor> found;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
      tree.radius(points[std::size_t(t)], options.radius, found);
      count[std::size_t(t)] = std::uint32_t(found.empty() ? 0 : found.size() - 1);  // not self
    }
  }
  RadiusOutlierResult result;
  double total = 0;
  for (Index i = 0; i < n; ++i) {
    total += count[i];
    (count[i] < options.min_neighbors ? result.outliers : result.inliers).push_back(i);
  }
  result.mean_neighbors = n ? total / double(n) : 0.0;
  return result;
}

}  // namespace scanmend
