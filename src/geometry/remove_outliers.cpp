#include "scanmend/geometry/remove_outliers.h"

#include <cmath>

#include "scanmend/core/error.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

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
  std::vector<float> score(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
    double sum = 0;
    for (const float d2 : graph.sq_distances_of(Index(t)))
      sum += std::sqrt(double(d2));
    score[std::size_t(t)] = float(sum / double(graph.k));
  }
  // Serial sums in index order: the same statistics whatever the thread count.
  double sum = 0;
  for (const float s : score)
    sum += s;
  const double mean = sum / double(n);
  double var = 0;
  for (const float s : score)
    var += (s - mean) * (s - mean);
  const double stddev = n > 1 ? std::sqrt(var / double(n - 1)) : 0.0;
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
