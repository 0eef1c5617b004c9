#include "scanmend/detect/open_fan.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

// Unit normal of the PCA plane of the point and its neighbours (double accumulation about the
// mean, as estimate_normals does, so flat patches far from the origin stay exact).
Vec3f pca_normal(const Vec3f& p, std::span<const Vec3f> nb) {
  Vec3d mean = p.cast<double>();
  for (const Vec3f& q : nb)
    mean += q.cast<double>();
  mean /= double(nb.size() + 1);
  Eigen::Matrix3d cov = (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  for (const Vec3f& q : nb) {
    const Vec3d d = q.cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  const double trace = cov.trace();
  if (!(trace > 0)) return Vec3f(0, 0, 1);
  cov /= trace;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  Vec3f n = solver.eigenvectors().col(0).cast<float>();
  const float len = n.norm();
  return len > 0 ? Vec3f(n / len) : Vec3f(0, 0, 1);
}

}  // namespace

float largest_angular_gap(const Vec3f& center, const Vec3f& normal,
                          std::span<const Vec3f> neighbors) {
  // Any orthonormal tangent basis will do: the gap does not depend on where angles start.
  const Vec3f helper = std::abs(normal.x()) < 0.9f ? Vec3f(1, 0, 0) : Vec3f(0, 1, 0);
  const Vec3f u = normal.cross(helper).normalized();
  const Vec3f v = normal.cross(u);
  float angles[64];
  std::vector<float> heap_angles;
  float* a = angles;
  if (neighbors.size() > 64) {
    heap_angles.resize(neighbors.size());
    a = heap_angles.data();
  }
  std::size_t m = 0;
  for (const Vec3f& q : neighbors) {
    const Vec3f d = q - center;
    const float x = d.dot(u), y = d.dot(v);
    if (x == 0.0f && y == 0.0f) continue;
    a[m++] = std::atan2(y, x);
  }
  constexpr float two_pi = 2.0f * std::numbers::pi_v<float>;
  if (m < 2) return two_pi;
  std::sort(a, a + m);
  float gap = a[0] + two_pi - a[m - 1];
  for (std::size_t j = 1; j < m; ++j)
    gap = std::max(gap, a[j] - a[j - 1]);
  return gap;
}

OpenFanResult open_fan_test(std::span<const Vec3f> points, const KnnGraph& graph,
                            std::span<const Index> subset, const OpenFanOptions& options) {
  const std::size_t n = points.size();
  SCANMEND_CHECK(graph.k == 0 || graph.size() == n,
                 "open_fan_test: the kNN graph was not built over these points");
  OpenFanResult result;
  result.max_gap.assign(n, 0.0f);
  result.normals.assign(n, Vec3f(0, 0, 1));
  result.boundary.assign(n, 0);
  const std::size_t k = std::min(options.k, graph.k);
  const float threshold = options.gap_angle_deg * std::numbers::pi_v<float> / 180.0f;
  const std::size_t count = subset.empty() ? n : subset.size();
  for (const Index i : subset)
    SCANMEND_CHECK(i < n, "open_fan_test: subset index out of range");
#pragma omp parallel
  {
    std::vector<Vec3f> nb(k);
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(count); ++t) {
      const Index i = subset.empty() ? Index(t) : subset[std::size_t(t)];
      if (k == 0) {
        result.max_gap[i] = 2.0f * std::numbers::pi_v<float>;
        result.boundary[i] = 1;
        continue;
      }
      const auto ids = graph.neighbors(i);
      for (std::size_t j = 0; j < k; ++j)
        nb[j] = points[ids[j]];
      const Vec3f normal = pca_normal(points[i], nb);
      const float gap = largest_angular_gap(points[i], normal, nb);
      result.normals[i] = normal;
      result.max_gap[i] = gap;
      result.boundary[i] = gap > threshold ? 1 : 0;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (result.boundary[i]) result.boundary_points.push_back(Index(i));
  return result;
}

std::vector<Index> open_fan_boundary_points(std::span<const Vec3f> points, const KnnGraph& graph,
                                            std::span<const Index> subset,
                                            const OpenFanOptions& options) {
  return open_fan_test(points, graph, subset, options).boundary_points;
}

}  // namespace scanmend
