#include "scanmend/geometry/orient_normals.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

struct Edge {
  Index a, b;
};

// Undirected edges of the symmetrized graph, each once: i–j is kept from i's row when i < j,
// or when j < i and i is not among j's first k neighbours (else j's row already holds it).
// Two parallel passes (flag and count, then fill) keep the edge order the row order. Each edge
// gets its sort key: the top 16 bits of its float weight (see edge_weight), a logarithmic
// quantization (7 mantissa bits, < 1 % relative) that keeps the MST's preferences while halving
// the radix sort; equal keys are ordered by edge id, so the tree is unique.
// Hoppe et al.'s 1 − |n_i·n_j|, which prefers edges along which the tangent plane barely turns,
// plus tangency_weight × the mean |n·ê| of the edge direction ê against both normals. Hoppe's
// term alone is ~0 across a thin part (the two sheets' normals are anti-parallel, so the
// lines are parallel) and the tree happily hops between sheets, flipping whole regions; the
// second term is ~0 along a sheet (ê in both tangent planes) and ~1 across sheets.
float edge_weight(const Vec3f& pi, const Vec3f& ni, const Vec3f& pj, const Vec3f& nj,
                  float tangency_weight) {
  float w = std::max(0.0f, 1.0f - std::abs(ni.dot(nj)));
  if (tangency_weight > 0) {
    const Vec3f d = pj - pi;
    const float len = d.norm();
    if (len > 0) w += tangency_weight * 0.5f * (std::abs(ni.dot(d)) + std::abs(nj.dot(d))) / len;
  }
  return w;
}

struct EdgeList {
  std::vector<Edge> edges;
  std::vector<std::uint16_t> keys;
};

EdgeList weighted_edges(const KnnGraph& graph, std::size_t k, const std::vector<Vec3f>& normals,
                        const std::vector<Vec3f>& positions, float tangency_weight) {
  const std::size_t n = graph.size();
  std::vector<std::uint8_t> keep(n * k);
  std::vector<std::size_t> offset(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
    const Index i = Index(t);
    const auto row = graph.neighbors(i).first(k);
    std::size_t c = 0;
    for (std::size_t r = 0; r < k; ++r) {
      const Index j = row[r];
      bool kept = i < j;
      if (j < i) {
        const auto nj = graph.neighbors(j).first(k);
        kept = std::find(nj.begin(), nj.end(), i) == nj.end();
      }
      keep[std::size_t(t) * k + r] = kept;
      c += kept;
    }
    offset[std::size_t(t) + 1] = c;
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  EdgeList list;
  list.edges.resize(offset[n]);
  list.keys.resize(offset[n]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n); ++t) {
    const Index i = Index(t);
    const auto row = graph.neighbors(i).first(k);
    std::size_t e = offset[std::size_t(t)];
    for (std::size_t r = 0; r < k; ++r) {
      if (!keep[std::size_t(t) * k + r]) continue;
      const Index j = row[r];
      const float w =
          edge_weight(positions[i], normals[i], positions[j], normals[j], tangency_weight);
      list.edges[e] = {i, j};
      list.keys[e] = std::uint16_t(std::bit_cast<std::uint32_t>(w) >> 16);
      ++e;
    }
  }
  return list;
}

// Sorts the edges by increasing key, equal keys staying in edge order (stable LSD radix sort,
// 8-bit digits). The edges travel with their keys, so Kruskal then reads them sequentially
// instead of gathering them through a permutation.
void sort_by_key(EdgeList& list) {
  const std::size_t m = list.keys.size();
  std::vector<Edge> edges(m);
  std::vector<std::uint16_t> keys(m);
  for (int shift = 0; shift < 16; shift += 8) {
    std::array<std::size_t, 257> count{};
    for (const std::uint16_t key : list.keys)
      ++count[((key >> shift) & 0xFF) + 1];
    if (count[1] == m) continue;  // this digit is 0 everywhere
    std::partial_sum(count.begin(), count.end(), count.begin());
    for (std::size_t e = 0; e < m; ++e) {
      const std::size_t to = count[(list.keys[e] >> shift) & 0xFF]++;
      edges[to] = list.edges[e];
      keys[to] = list.keys[e];
    }
    list.edges.swap(edges);
    list.keys.swap(keys);
  }
}

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), rank_(n, 0) {
    std::iota(parent_.begin(), parent_.end(), Index(0));
  }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  bool unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (rank_[a] < rank_[b]) std::swap(a, b);
    parent_[b] = a;
    rank_[a] += rank_[a] == rank_[b];
    return true;
  }

 private:
  std::vector<Index> parent_;
  std::vector<std::uint8_t> rank_;  // union by rank: ranks stay below 32, a byte is enough
};

}  // namespace

OrientNormalsResult orient_normals_mst(const PointCloud& cloud, const KnnGraph& graph,
                                       std::vector<Vec3f>& normals,
                                       const OrientNormalsOptions& options) {
  const std::size_t n = cloud.size();
  SCANMEND_CHECK(normals.size() == n, "orient_normals_mst: one normal per point is required");
  SCANMEND_CHECK(graph.k == 0 || graph.size() == n,
                 "orient_normals_mst: the kNN graph was not built over this cloud");
  OrientNormalsResult result;
  if (n == 0) return result;
  const std::size_t k = std::min(options.k, graph.k);
  const auto& progress = options.progress;
  if (progress) progress("orient normals", 0.0);

  SCANMEND_CHECK(options.tangency_weight >= 0, "orient_normals_mst: tangency_weight must be >= 0");
  EdgeList list = weighted_edges(graph, k, normals, cloud.positions, options.tangency_weight);
  if (progress) progress("orient normals", 0.2);
  sort_by_key(list);
  if (progress) progress("orient normals", 0.4);

  // Kruskal: the minimum spanning forest, as adjacency lists (CSR).
  DisjointSets sets(n);
  std::vector<Edge> tree_edges;
  tree_edges.reserve(n);
  for (const Edge& e : list.edges) {
    if (sets.unite(e.a, e.b)) {
      tree_edges.push_back(e);
      if (tree_edges.size() + 1 == n) break;
    }
  }
  std::vector<std::size_t> start(n + 1, 0);
  for (const Edge& e : tree_edges) {
    ++start[e.a + 1];
    ++start[e.b + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Index> adjacent(start[n]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const Edge& e : tree_edges) {
      adjacent[fill[e.a]++] = e.b;
      adjacent[fill[e.b]++] = e.a;
    }
  }
  if (progress) progress("orient normals", 0.7);

  // Propagate from each component's lowest-index point, then (optionally) turn the component
  // outward. Outwardness is the flux Σ a_i n_i·(p_i − c) of the field x − c through the
  // oriented surface, which by the divergence theorem is 3·volume > 0 exactly when a closed
  // surface's normals point out, whatever its shape; a_i ≈ the area a point stands for
  // (squared distance to its k-th neighbour), so uneven sampling does not bias the vote.
  const std::vector<Vec3f> original = normals;
  std::vector<std::uint8_t> visited(n, 0);
  std::vector<Index> component;
  component.reserve(n);
  for (Index seed = 0; seed < n; ++seed) {
    if (visited[seed]) continue;
    ++result.components;
    component.clear();
    component.push_back(seed);
    visited[seed] = 1;
    for (std::size_t head = 0; head < component.size(); ++head) {
      const Index p = component[head];
      for (std::size_t a = start[p]; a < start[p + 1]; ++a) {
        const Index q = adjacent[a];
        if (visited[q]) continue;
        visited[q] = 1;
        if (normals[p].dot(normals[q]) < 0) normals[q] = -normals[q];
        component.push_back(q);
      }
    }
    if (!options.outward) continue;
    Vec3d centre = Vec3d::Zero();
    double area = 0;
    for (const Index p : component) {
      const double a = graph.k ? double(graph.sq_distances_of(p).back()) : 1.0;
      centre += a * cloud.positions[p].cast<double>();
      area += a;
    }
    centre = area > 0 ? Vec3d(centre / area) : cloud.positions[seed].cast<double>();
    double flux = 0;
    for (const Index p : component) {
      const double a = graph.k ? double(graph.sq_distances_of(p).back()) : 1.0;
      flux += a * normals[p].cast<double>().dot(cloud.positions[p].cast<double>() - centre);
    }
    if (flux < 0)
      for (const Index p : component)
        normals[p] = -normals[p];
  }
  for (std::size_t i = 0; i < n; ++i)
    result.flipped += normals[i].dot(original[i]) < 0;
  if (progress) progress("orient normals", 1.0);
  return result;
}

}  // namespace scanmend
