#include "scanmend/spatial/spacing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

// The q-quantile (q in [0, 1]) of `values` by the nearest-rank rule; reorders `values`.
float quantile(std::vector<float>& values, double q) {
  const std::size_t rank =
      std::min(values.size() - 1, std::size_t(std::floor(q * double(values.size() - 1) + 0.5)));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(rank), values.end());
  return values[rank];
}

// The figures of the sampled points' nearest and k-th neighbour distances; reorders both.
void summarize(std::vector<float>& nn, std::vector<float>& kth, SpacingStats& stats) {
  double sum = 0;  // serial, in index order: the same sum whatever the thread count
  for (const float d : nn)
    sum += d;
  stats.mean_nn = float(sum / double(nn.size()));
  stats.median_nn = quantile(nn, 0.5);
  stats.median_kth = quantile(kth, 0.5);
  stats.p90_kth = quantile(kth, 0.9);
}

}  // namespace

SpacingStats estimate_spacing(const KdTree& tree, const SpacingOptions& options) {
  SpacingStats stats;
  const std::size_t n = tree.size();
  if (n < 2) return stats;
  const std::size_t k = std::clamp<std::size_t>(options.k, 1, n - 1);
  const std::size_t samples = std::clamp<std::size_t>(options.max_samples, 1, n);
  stats.k = k;
  stats.samples = samples;

  const std::span<const Vec3f> points = tree.points();
  std::vector<float> nn(samples), kth(samples);
#pragma omp parallel
  {
    std::vector<Index> idx(k + 1);
    std::vector<float> d2(k + 1);
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t s = 0; s < std::ptrdiff_t(samples); ++s) {
      // Evenly spaced by index: deterministic, and spread over the whole scan.
      const Index i = Index(std::size_t(s) * n / samples);
      const std::size_t found = tree.knn(points[i], k + 1, idx.data(), d2.data());
      std::size_t m = 0;
      float first = 0, last = 0;
      for (std::size_t j = 0; j < found && m < k; ++j) {
        if (idx[j] == i) continue;
        if (m == 0) first = d2[j];
        last = d2[j];
        ++m;
      }
      nn[std::size_t(s)] = std::sqrt(first);
      kth[std::size_t(s)] = std::sqrt(last);
    }
  }
  summarize(nn, kth, stats);
  return stats;
}

SpacingStats estimate_spacing(const KnnGraph& graph, const SpacingOptions& options) {
  SpacingStats stats;
  const std::size_t n = graph.size();
  if (n < 2) return stats;
  const std::size_t k = std::clamp<std::size_t>(options.k, 1, n - 1);
  SCANMEND_CHECK(graph.k >= k, "estimate_spacing: graph rows shorter than the rank");
  const std::size_t samples = std::clamp<std::size_t>(options.max_samples, 1, n);
  stats.k = k;
  stats.samples = samples;
  std::vector<float> nn(samples), kth(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    const Index i = Index(s * n / samples);
    const auto d2 = graph.sq_distances_of(i);
    nn[s] = std::sqrt(d2[0]);
    kth[s] = std::sqrt(d2[k - 1]);
  }
  summarize(nn, kth, stats);
  return stats;
}

}  // namespace scanmend
