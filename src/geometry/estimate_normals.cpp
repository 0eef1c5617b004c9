#include "scanmend/geometry/estimate_normals.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

constexpr std::size_t kBlock = 1 << 16;

struct Pca {
  Vec3f normal;
  float variation;
};

// PCA of one neighbourhood. The covariance is accumulated in double about the neighbourhood's
// mean: centring first avoids the cancellation that the one-pass E[xxᵀ] − μμᵀ form suffers far
// from the origin, and double keeps λ0 accurate on nearly flat patches, where λ0/λ2 ~ 1e-6.
// The closed-form 3×3 solver is exact to rounding here: the test suite checks it against
// Eigen's iterative solver on flat and curved neighbourhoods.
Pca pca_normal(const Vec3f* const* pts, std::size_t m) {
  Vec3d mean = Vec3d::Zero();
  for (std::size_t j = 0; j < m; ++j)
    mean += pts[j]->cast<double>();
  mean /= double(m);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < m; ++j) {
    const Vec3d d = pts[j]->cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  const double trace = cov.trace();
  if (!(trace > 0)) return {Vec3f(0, 0, 1), 0.0f};
  cov /= trace;  // scale-free: the solver's tolerances then mean the same on any scan
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);  // increasing
  const double sum = lambda.sum();
  Vec3f normal = solver.eigenvectors().col(0).cast<float>();
  const float len = normal.norm();
  if (!(len > 0)) return {Vec3f(0, 0, 1), 0.0f};
  normal /= len;
  return {normal, sum > 0 ? float(lambda[0] / sum) : 0.0f};
}

}  // namespace

NormalEstimationResult estimate_normals(const PointCloud& cloud, const KnnGraph& graph,
                                        const NormalEstimationOptions& options) {
  const std::size_t n = cloud.size();
  SCANMEND_CHECK(graph.k == 0 || graph.size() == n,
                 "estimate_normals: the kNN graph was not built over this cloud");
  NormalEstimationResult result;
  result.k = std::min(options.k, graph.k);
  result.normals.assign(n, Vec3f(0, 0, 1));
  result.surface_variation.assign(n, 0.0f);
  if (result.k == 0 || n == 0) return result;
  const std::size_t k = result.k;

  if (options.progress) options.progress("normals", 0.0);
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::ptrdiff_t end = std::ptrdiff_t(std::min(n, begin + kBlock));
#pragma omp parallel
    {
      std::vector<const Vec3f*> pts(k + 1);
#pragma omp for schedule(static)
      for (std::ptrdiff_t t = std::ptrdiff_t(begin); t < end; ++t) {
        const Index i = Index(t);
        const auto nb = graph.neighbors(i);
        pts[0] = &cloud.positions[i];  // the point belongs to its own neighbourhood
        for (std::size_t j = 0; j < k; ++j)
          pts[j + 1] = &cloud.positions[nb[j]];
        const Pca pca = pca_normal(pts.data(), k + 1);
        result.normals[i] = pca.normal;
        result.surface_variation[i] = pca.variation;
      }
    }
    if (options.progress) options.progress("normals", double(end) / double(n));
  }
  return result;
}

NormalEstimationResult estimate_normals(const PointCloud& cloud, const KdTree& tree,
                                        const NormalEstimationOptions& options) {
  SCANMEND_CHECK(tree.size() == cloud.size(),
                 "estimate_normals: the kd-tree was not built over this cloud");
  const KnnGraph graph = build_knn_graph(tree, options.k, options.progress);
  return estimate_normals(cloud, graph, options);
}

}  // namespace scanmend
