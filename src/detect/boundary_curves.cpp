#include "scanmend/detect/boundary_curves.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "scanmend/core/disjoint_sets.h"
#include "scanmend/core/error.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {

std::vector<std::vector<Index>> separate_boundary_curves(std::span<const Vec3f> points,
                                                         std::span<const Index> indices, float r) {
  return separate_boundary_curves(points, indices, r, {});
}

std::vector<std::vector<Index>> separate_boundary_curves(std::span<const Vec3f> points,
                                                         std::span<const Index> indices, float r,
                                                         std::span<const float> link_radius) {
  SCANMEND_CHECK(r > 0, "separate_boundary_curves: r must be positive");
  SCANMEND_CHECK(link_radius.empty() || link_radius.size() == indices.size(),
                 "separate_boundary_curves: one link radius per index");
  const std::size_t m = indices.size();
  std::vector<std::vector<Index>> curves;
  if (m == 0) return curves;
  std::vector<Vec3f> sub(m);
  for (std::size_t j = 0; j < m; ++j) {
    SCANMEND_CHECK(indices[j] < points.size(), "separate_boundary_curves: index out of range");
    sub[j] = points[indices[j]];
  }
  const KdTree tree(sub);
  DisjointSets uf(m);
  std::vector<Neighbor> found;
  const float max_link =
      link_radius.empty() ? r
                          : std::max(r, *std::max_element(link_radius.begin(), link_radius.end()));
  for (std::size_t j = 0; j < m; ++j) {
    // Partner j2 joins j within max(r, (l_j + l_j2) / 2) ≤ max(r, (l_j + max_link) / 2).
    const float reach = link_radius.empty() ? r : std::max(r, 0.5f * (link_radius[j] + max_link));
    tree.radius(sub[j], reach, found);
    for (const Neighbor& nb : found) {
      if (nb.index <= j) continue;
      if (!link_radius.empty()) {
        const float lim = std::max(r, 0.5f * (link_radius[j] + link_radius[nb.index]));
        if (nb.sq_distance > lim * lim) continue;
      }
      uf.unite(Index(j), nb.index);
    }
  }
  std::vector<Index> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return indices[a] < indices[b]; });
  std::vector<int> slot(m, -1);
  for (const Index j : order) {
    const Index root = uf.find(j);
    if (slot[root] < 0) {
      slot[root] = int(curves.size());
      curves.emplace_back();
    }
    curves[std::size_t(slot[root])].push_back(indices[j]);
  }
  return curves;
}

std::vector<std::pair<Index, Index>> euclidean_mst(std::span<const Vec3f> points,
                                                   std::span<const Index> indices, float r) {
  // Prim's algorithm on the complete graph, O(m²): the sets handled here are single curves.
  const std::size_t m = indices.size();
  std::vector<std::pair<Index, Index>> edges;
  if (m < 2) return edges;
  const float inf = std::numeric_limits<float>::infinity();
  const float r2 = std::isfinite(r) ? r * r : inf;
  std::vector<char> in_tree(m, 0);
  std::vector<float> best(m, inf);
  std::vector<std::size_t> from(m, 0);
  for (std::size_t start = 0; start < m; ++start) {
    if (in_tree[start]) continue;
    best[start] = 0;
    for (;;) {
      std::size_t u = m;
      for (std::size_t j = 0; j < m; ++j)
        if (!in_tree[j] && best[j] <= r2 && (u == m || best[j] < best[u])) u = j;
      if (u == m) break;
      in_tree[u] = 1;
      if (u != start) edges.emplace_back(indices[from[u]], indices[u]);
      const Vec3f& pu = points[indices[u]];
      for (std::size_t j = 0; j < m; ++j) {
        if (in_tree[j]) continue;
        const float d2 = (points[indices[j]] - pu).squaredNorm();
        if (d2 < best[j]) {
          best[j] = d2;
          from[j] = u;
        }
      }
    }
  }
  return edges;
}

LoopOrder order_boundary_loop(std::span<const Vec3f> points, std::span<const Index> curve) {
  LoopOrder result;
  result.order.assign(curve.begin(), curve.end());
  const std::size_t m = curve.size();
  if (m < 3) return result;
  Vec3d mean = Vec3d::Zero();
  for (const Index i : curve)
    mean += points[i].cast<double>();
  mean /= double(m);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Index i : curve) {
    const Vec3d d = points[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Vec3d u = solver.eigenvectors().col(2), v = solver.eigenvectors().col(1);
  std::vector<std::pair<double, Index>> keyed(m);
  constexpr int sectors = 36;
  std::vector<char> hit(sectors, 0);
  for (std::size_t j = 0; j < m; ++j) {
    const Vec3d d = points[curve[j]].cast<double>() - mean;
    const double a = std::atan2(d.dot(v), d.dot(u));
    keyed[j] = {a, curve[j]};
    int s = int((a + std::numbers::pi) / (2 * std::numbers::pi) * sectors);
    hit[std::size_t(std::clamp(s, 0, sectors - 1))] = 1;
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t j = 0; j < m; ++j)
    result.order[j] = keyed[j].second;
  result.coverage = float(std::count(hit.begin(), hit.end(), 1)) / float(sectors);
  result.closed = result.coverage >= 0.9f;
  return result;
}

}  // namespace scanmend
