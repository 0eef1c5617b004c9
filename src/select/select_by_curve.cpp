#include "scanmend/select/select_by_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scanmend/core/disjoint_sets.h"
#include "scanmend/core/error.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

float segment_distance(const Vec3f& p, const Vec3f& a, const Vec3f& b) {
  const Vec3f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
  return (p - (a + t * ab)).norm();
}

}  // namespace

CurveSelection select_by_curve(std::span<const Vec3f> positions, const KnnGraph& graph,
                               std::span<const Vec3f> curve, const CurveSelectOptions& options) {
  const std::size_t n = positions.size();
  SCANMEND_CHECK(graph.size() == n && graph.k > 0, "select_by_curve needs the cloud's kNN graph");
  SCANMEND_CHECK(curve.size() >= 3, "a closed selection curve needs at least 3 points");
  CurveSelection out;
  const KdTree tree(positions);
  const std::size_t m = curve.size();
  auto curve_distance = [&](const Vec3f& p) {
    float d = std::numeric_limits<float>::max();
    for (std::size_t s = 0; s < m; ++s)
      d = std::min(d, segment_distance(p, curve[s], curve[(s + 1) % m]));
    return d;
  };
  // Points near the curve: radius queries along the curve sampled finely enough.
  auto near_curve = [&](float radius) {
    std::vector<Index> found;
    std::vector<Neighbor> nb;
    const float step = 0.5f * radius;
    for (std::size_t s = 0; s < m; ++s) {
      const Vec3f a = curve[s], b = curve[(s + 1) % m];
      const int steps = std::max(1, int(std::ceil((b - a).norm() / step)));
      for (int t = 0; t <= steps; ++t) {
        tree.radius(a + (b - a) * (float(t) / float(steps)), radius + step, nb);
        for (const Neighbor& q : nb)
          found.push_back(q.index);
      }
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
  };
  float band = options.band;
  if (band <= 0) {
    // No graph edge may step over the band: half-width ≥ half the longest edge near the curve.
    std::vector<float> row_max(n);
    for (Index i = 0; i < n; ++i)
      row_max[i] = std::sqrt(graph.sq_distances_of(i).back());
    std::vector<float> sorted = row_max;
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    const float typical = sorted[n / 2];
    float longest = typical;
    for (Index i : near_curve(2 * typical))
      if (curve_distance(positions[i]) <= 2 * typical) longest = std::max(longest, row_max[i]);
    band = 0.55f * longest;
  }
  out.band = band;
  std::vector<std::uint8_t> in_band(n, 0);
  for (Index i : near_curve(band))
    if (curve_distance(positions[i]) <= band) in_band[i] = 1;

  // Components of the graph without the band (edges taken both ways: union-find).
  DisjointSets sets(n);
  for (Index i = 0; i < n; ++i) {
    if (in_band[i]) continue;
    for (Index j : graph.neighbors(i)) {
      if (in_band[j]) continue;
      sets.unite(i, j);
    }
  }
  std::vector<std::size_t> size(n, 0);
  for (Index i = 0; i < n; ++i) {
    if (in_band[i]) {
      ++out.band_points;
      continue;
    }
    ++size[sets.find(i)];
  }
  std::vector<Index> roots;
  for (Index i = 0; i < n; ++i)
    if (!in_band[i] && sets.parent[i] == i) roots.push_back(i);
  out.components = int(roots.size());
  if (roots.empty()) return out;
  std::stable_sort(roots.begin(), roots.end(), [&](Index a, Index b) { return size[a] > size[b]; });
  Index chosen = roots.size() >= 2 ? roots[1] : roots[0];  // the smaller of the two sides
  Index other = roots.size() >= 2 ? roots[0] : roots[0];
  if (options.seed) {
    std::vector<Neighbor> nb;
    tree.knn(*options.seed, std::min<std::size_t>(n, 64), nb);
    for (const Neighbor& q : nb)
      if (!in_band[q.index]) {
        chosen = sets.find(q.index);
        break;
      }
    other = chosen == roots[0] && roots.size() >= 2 ? roots[1] : roots[0];
  }
  for (Index i = 0; i < n; ++i) {
    if (in_band[i]) {
      if (!options.include_band) continue;
      int votes_in = 0, votes_out = 0;
      for (Index j : graph.neighbors(i)) {
        if (in_band[j]) continue;
        const Index root = sets.find(j);
        votes_in += root == chosen, votes_out += root == other && other != chosen;
      }
      if (votes_in > 0 && votes_in >= votes_out) out.inside.push_back(i);
    } else if (sets.find(i) == chosen) {
      out.inside.push_back(i);
    } else {
      ++out.other_side;
    }
  }
  return out;
}

std::vector<Index> selection_union(std::span<const Index> a, std::span<const Index> b) {
  SCANMEND_CHECK(std::is_sorted(a.begin(), a.end()) && std::is_sorted(b.begin(), b.end()),
                 "selections must be sorted");
  std::vector<Index> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Index> selection_difference(std::span<const Index> a, std::span<const Index> b) {
  SCANMEND_CHECK(std::is_sorted(a.begin(), a.end()) && std::is_sorted(b.begin(), b.end()),
                 "selections must be sorted");
  std::vector<Index> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace scanmend
