#include "scanmend/fill/umbrella_laplacian.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scanmend/core/error.h"

namespace scanmend {

Eigen::SparseMatrix<double> umbrella_laplacian(std::span<const Vec3f> points, const KnnGraph& graph,
                                               const UmbrellaOptions& options) {
  const std::size_t n = points.size();
  SCANMEND_CHECK(graph.size() == n || (graph.k == 0 && n <= 1),
                 "the kNN graph must be built over the same points");
  const auto size = Eigen::Index(n);
  Eigen::SparseMatrix<double> U(size, size);
  if (graph.k == 0) return U;

  // Clamp distances relative to the median edge (nth_element on a copy: deterministic).
  std::vector<float> d2 = graph.sq_distances;
  std::nth_element(d2.begin(), d2.begin() + std::ptrdiff_t(d2.size() / 2), d2.end());
  const double median = std::sqrt(double(d2[d2.size() / 2]));
  const double min_d = std::max(double(options.min_distance_ratio) * median, 1e-30);
  auto weight = [&](float sq_distance) {
    return 1.0 / std::max(std::sqrt(double(sq_distance)), min_d);
  };

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(n * graph.k * (options.form == UmbrellaForm::Symmetric ? 2 : 1) + n);
  if (options.form == UmbrellaForm::RowNormalized) {
    for (Index i = 0; i < n; ++i) {
      const auto nb = graph.neighbors(i);
      const auto dd = graph.sq_distances_of(i);
      double sum = 0;
      for (std::size_t j = 0; j < nb.size(); ++j)
        sum += weight(dd[j]);
      for (std::size_t j = 0; j < nb.size(); ++j)
        triplets.emplace_back(Eigen::Index(i), Eigen::Index(nb[j]), weight(dd[j]) / sum);
      triplets.emplace_back(Eigen::Index(i), Eigen::Index(i), -1.0);
    }
    // A point listed twice as a neighbour (only in degenerate rows) sums its weights, as Eq. 16.
    U.setFromTriplets(triplets.begin(), triplets.end());
    return U;
  }
  // Symmetric: each undirected edge once, even when both ends list each other (the squared
  // distances of a mutual pair are bit-identical, so keeping either copy is the same).
  for (Index i = 0; i < n; ++i) {
    const auto nb = graph.neighbors(i);
    const auto dd = graph.sq_distances_of(i);
    for (std::size_t j = 0; j < nb.size(); ++j) {
      if (nb[j] == i) continue;
      const double w = weight(dd[j]);
      triplets.emplace_back(Eigen::Index(i), Eigen::Index(nb[j]), w);
      triplets.emplace_back(Eigen::Index(nb[j]), Eigen::Index(i), w);
    }
  }
  U.setFromTriplets(triplets.begin(), triplets.end(), [](double a, double) { return a; });
  // Diagonal: minus the row sums, accumulated in column order.
  std::vector<Eigen::Triplet<double>> diagonal;
  diagonal.reserve(n);
  for (Eigen::Index c = 0; c < U.outerSize(); ++c) {
    double sum = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(U, c); it; ++it)
      sum += it.value();
    diagonal.emplace_back(c, c, -sum);
  }
  Eigen::SparseMatrix<double> D(size, size);
  D.setFromTriplets(diagonal.begin(), diagonal.end());
  return U + D;
}

}  // namespace scanmend
