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
                          std::span<const Vec3f> neighbors, Vec3f& bisector) {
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
  bisector = u;
  if (m < 2) return two_pi;
  std::sort(a, a + m);
  float gap = a[0] + two_pi - a[m - 1];
  float start = a[m - 1];
  for (std::size_t j = 1; j < m; ++j)
    if (a[j] - a[j - 1] > gap) {
      gap = a[j] - a[j - 1];
      start = a[j - 1];
    }
  const float mid = start + 0.5f * gap;
  bisector = std::cos(mid) * u + std::sin(mid) * v;
  return gap;
}

float largest_angular_gap(const Vec3f& center, const Vec3f& normal,
                          std::span<const Vec3f> neighbors) {
  Vec3f bisector;
  return largest_angular_gap(center, normal, neighbors, bisector);
}

float projected_centroid_shift(const Vec3f& center, const Vec3f& normal,
                               std::span<const Vec3f> neighbors) {
  Vec3d sum = Vec3d::Zero();
  double dist = 0;
  const Vec3d n = normal.cast<double>();
  for (const Vec3f& q : neighbors) {
    Vec3d d = (q - center).cast<double>();
    d -= d.dot(n) * n;
    sum += d;
    dist += d.norm();
  }
  if (!(dist > 0)) return 0.0f;
  return float(sum.norm() / dist);
}

namespace {

OpenFanResult open_fan_impl(std::span<const Vec3f> points, const KdTree* tree,
                            const KnnGraph& graph, std::span<const Index> subset,
                            const OpenFanOptions& options) {
  const std::size_t n = points.size();
  SCANMEND_CHECK(graph.k == 0 || graph.size() == n,
                 "open_fan_test: the kNN graph was not built over these points");
  OpenFanResult result;
  result.max_gap.assign(n, 0.0f);
  result.centroid_shift.assign(n, 0.0f);
  result.normals.assign(n, Vec3f(0, 0, 1));
  result.gap_direction.assign(n, Vec3f(1, 0, 0));
  result.boundary.assign(n, 0);
  result.narrow.assign(n, 0);
  // Points passing the angle and half-disc criteria whose long probe landed on a sample: the
  // candidates of the narrow-gap probe, decided once every point's own gap is known.
  const bool narrow_probe = tree && options.probe_distance > 0 &&
                            options.narrow_probe_distance > 0 &&
                            options.narrow_probe_distance < options.probe_distance;
  std::vector<char> fan_open(narrow_probe ? n : 0, 0);
  std::vector<Index> blocker(narrow_probe ? n : 0, 0);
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
        result.centroid_shift[i] = 1.0f;
        result.boundary[i] = 1;
        continue;
      }
      const auto ids = graph.neighbors(i);
      for (std::size_t j = 0; j < k; ++j)
        nb[j] = points[ids[j]];
      const Vec3f normal = pca_normal(points[i], nb);
      Vec3f bisector;
      const float gap = largest_angular_gap(points[i], normal, nb, bisector);
      const float shift = projected_centroid_shift(points[i], normal, nb);
      result.normals[i] = normal;
      result.max_gap[i] = gap;
      result.centroid_shift[i] = shift;
      result.gap_direction[i] = bisector;
      bool open = gap > threshold && shift >= options.min_centroid_shift;
      if (narrow_probe) fan_open[i] = open ? 1 : 0;
      if (open && tree && options.probe_distance > 0) {
        const Vec3f q = points[i] + options.probe_distance * bisector;
        const float clear = options.probe_clearance * options.probe_distance;
        const Neighbor nearest = tree->nearest(q);
        open = nearest.sq_distance >= clear * clear;
        if (narrow_probe) blocker[i] = nearest.index;
      }
      result.boundary[i] = open ? 1 : 0;
    }
  }
  if (narrow_probe) {
    // The narrow-gap probe (§4's open fan, after Bendels et al.'s empty-gap criterion): a probe
    // of length d and clearance c d only passes across a gap of half-width ≥ d (1 + c) / 2, 2.4
    // spacings for the long probe, and a slit is narrow one way only. A shorter probe alone
    // flags the uneven sampling the long one was made to ignore (probe 2 s6 alone: 2 false
    // holes on the complete rocker arm, docs/detect.md); so the far side must see the same
    // gap: the sample that blocked the long probe passes the angle and half-disc criteria with
    // its widest gap facing back, and the space between the two is empty across.
    const float ds = options.narrow_probe_distance;
    const float cs = options.narrow_probe_clearance;
    const float facing = std::cos(options.narrow_facing_deg * std::numbers::pi_v<float> / 180.0f);
#pragma omp parallel for schedule(dynamic, 1024)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(count); ++t) {
      const Index i = subset.empty() ? Index(t) : subset[std::size_t(t)];
      if (!fan_open[i] || result.boundary[i]) continue;
      const Vec3f& b = result.gap_direction[i];
      if (tree->nearest(points[i] + ds * b).sq_distance < cs * ds * cs * ds) continue;
      const Index o = blocker[i];
      if (o == i || !fan_open[o]) continue;
      const Vec3f across = points[o] - points[i];
      const float width = across.norm();
      if (!(width > 0)) continue;
      if (b.dot(across) < facing * width || -result.gap_direction[o].dot(across) < facing * width)
        continue;
      const float half = 0.5f * width;
      if (tree->nearest(points[i] + 0.5f * across).sq_distance < cs * half * cs * half) continue;
      result.boundary[i] = 1;
      result.narrow[i] = 1;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (result.boundary[i]) result.boundary_points.push_back(Index(i));
  return result;
}

}  // namespace

OpenFanResult open_fan_test(std::span<const Vec3f> points, const KnnGraph& graph,
                            std::span<const Index> subset, const OpenFanOptions& options) {
  return open_fan_impl(points, nullptr, graph, subset, options);
}

OpenFanResult open_fan_test(std::span<const Vec3f> points, const KdTree& tree,
                            const KnnGraph& graph, std::span<const Index> subset,
                            const OpenFanOptions& options) {
  SCANMEND_CHECK(tree.size() == points.size(),
                 "open_fan_test: the tree does not index these points");
  return open_fan_impl(points, &tree, graph, subset, options);
}

std::vector<Index> open_fan_boundary_points(std::span<const Vec3f> points, const KnnGraph& graph,
                                            std::span<const Index> subset,
                                            const OpenFanOptions& options) {
  return open_fan_test(points, graph, subset, options).boundary_points;
}

}  // namespace scanmend
