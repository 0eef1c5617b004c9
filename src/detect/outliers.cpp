#include "outliers.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "scanmend/core/disjoint_sets.h"
#include "scanmend/core/error.h"
#include "scanmend/geometry/remove_outliers.h"

#include "sparse_grid.h"

namespace scanmend::detail {

namespace {

// Clusters far from the scan (a reflection, a floater, a second object metres away) are too
// many points for the statistical test, whose 16 neighbours lie inside them, but they stretch
// the distance field's box, and its cell with it (DetectOptions::max_grid_cells). A cluster —
// a connected component of the kNN graph among the points not yet dropped — is detached when
// the components larger than it hold 99 % of the points, and the gap between its bounding box
// and theirs exceeds their box's longest side. Such clusters are dropped with the outliers.
void drop_detached_clusters(std::span<const Vec3f> positions, const KnnGraph& graph,
                            std::vector<char>& dropped) {
  const std::size_t n = positions.size();
  DisjointSets sets(n);
  for (Index i = 0; i < n; ++i) {
    if (dropped[i]) continue;
    for (const Index q : graph.neighbors(i))
      if (!dropped[q]) sets.unite(i, q);
  }
  struct Component {
    std::size_t size = 0;
    Eigen::AlignedBox3f box;
    Index root = 0;
  };
  std::vector<Index> slot(n, kNoPoint);
  std::vector<Component> comps;
  std::size_t live = 0;
  for (Index i = 0; i < n; ++i) {
    if (dropped[i]) continue;
    ++live;
    const Index r = sets.find(i);
    if (slot[r] == kNoPoint) {
      slot[r] = Index(comps.size());
      comps.push_back({0, {}, r});
    }
    Component& c = comps[slot[r]];
    ++c.size;
    c.box.extend(positions[i]);
  }
  if (comps.size() < 2) return;
  // Largest first (ties by root: the order does not depend on the threads that built the graph).
  std::vector<std::size_t> order(comps.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return comps[a].size != comps[b].size ? comps[a].size > comps[b].size
                                          : comps[a].root < comps[b].root;
  });
  Eigen::AlignedBox3f body;
  std::size_t in_body = 0, first_small = order.size();
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (double(in_body) >= 0.99 * double(live)) {
      first_small = k;
      break;
    }
    body.extend(comps[order[k]].box);
    in_body += comps[order[k]].size;
  }
  const float reach = body.sizes().maxCoeff();
  std::vector<char> detached(comps.size(), 0);
  bool any = false;
  for (std::size_t k = first_small; k < order.size(); ++k) {
    const Eigen::AlignedBox3f& b = comps[order[k]].box;
    const Vec3f gap = (body.min() - b.max()).cwiseMax(b.min() - body.max()).cwiseMax(0.f);
    if (gap.norm() > reach) detached[order[k]] = any = 1;
  }
  if (!any) return;
  for (Index i = 0; i < n; ++i)
    if (!dropped[i] && detached[slot[sets.find(i)]]) dropped[i] = 1;
}

}  // namespace

void remove_outliers_keeping_graph(std::span<const Vec3f> positions, const OutlierOptions& options,
                                   std::vector<Vec3f>& pts, std::unique_ptr<KdTree>& tree_ptr,
                                   KnnGraph& graph, std::vector<Index>& kept) {
  // One kNN graph serves the outlier scores, the open-fan test and the orientation: on the
  // dragon the separate queries of the first version cost as much as the distance field.
  const std::size_t n_input = positions.size();
  pts.assign(positions.begin(), positions.end());
  tree_ptr = std::make_unique<KdTree>(pts);
  graph = build_knn_graph(*tree_ptr, options.graph_k);
  std::vector<char> dropped(n_input, 0);
  if (options.remove && n_input > 32 && graph.k >= 16) {
    // Statistical outlier removal (k = 16, 3 σ, as remove_statistical_outliers computes it, from
    // the shared graph). On evenly sampled surfaces σ is tiny, and the points of a hole's rim
    // (neighbours on one side only, score ~1.3× the mean) exceed mean + 3σ: they must stay. An
    // outlier must also score more than twice the mean neighbour distance.
    const NeighborDistanceScores scores = neighbor_distance_scores(graph, 16);
    const std::vector<float>& score = scores.score;
    const double mean = scores.mean;
    const double threshold = mean + 3.0 * scores.stddev;
    // With outlier_neighbor_ratio > 0 it must also stand out from its own neighbours: the
    // samples of a sparsely tessellated region (the dragon's base, triangles 5–7× the median
    // edge) score high against the cloud but not against each other, and dropping them makes
    // point-set gaps (docs/detect.md: on by default, ratio 2).
    for (Index i = 0; i < n_input; ++i) {
      bool outlier = score[i] > threshold && score[i] > 2.0 * mean;
      if (outlier && options.neighbor_ratio > 0) {
        double around = 0;
        for (const Index q : graph.neighbors(i).first(16))
          around += score[q];
        outlier = score[i] > double(options.neighbor_ratio) * around / 16.0;
      }
      dropped[i] = outlier;
    }
    if (options.detached_extent_spacings > 0) {
      // Only a box wider than the field resolves coarsens it: otherwise a cluster does no harm.
      Eigen::AlignedBox3f box;
      for (const Vec3f& p : positions)
        box.extend(p);
      const float spacing = estimate_spacing(graph).median_kth;
      if (spacing > 0 && box.sizes().maxCoeff() > options.detached_extent_spacings * spacing)
        drop_detached_clusters(positions, graph, dropped);
    }
  }
  kept.clear();
  for (Index i = 0; i < n_input; ++i)
    if (!dropped[i]) kept.push_back(i);
  if (kept.size() < n_input) {
    // Rebuild the tree on the kept points, but keep the graph: a row none of whose neighbours
    // was dropped is the same row among the kept points (renumbered: the renumbering keeps the
    // order, so ties stay broken by index); only the rows next to an outlier are queried again.
    // On the dragon (1925 outliers) that is ~4 % of the rows instead of a second graph (1.0 s).
    for (std::size_t j = 0; j < kept.size(); ++j)
      pts[j] = positions[kept[j]];
    pts.resize(kept.size());
    tree_ptr = std::make_unique<KdTree>(pts);
    std::vector<Index> new_index(n_input, kNoPoint);
    for (std::size_t j = 0; j < kept.size(); ++j)
      new_index[kept[j]] = Index(j);
    KnnGraph renumbered;
    renumbered.k = std::min(graph.k, kept.size() > 0 ? kept.size() - 1 : 0);
    const std::size_t kk = renumbered.k;
    renumbered.indices.resize(kept.size() * kk);
    renumbered.sq_distances.resize(kept.size() * kk);
#pragma omp parallel
    {
      std::vector<Index> idx(kk + 1);
      std::vector<float> d2(kk + 1);
#pragma omp for schedule(dynamic, 1024)
      for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(kept.size()); ++t) {
        const std::size_t j = std::size_t(t);
        Index* out_i = renumbered.indices.data() + j * kk;
        float* out_d = renumbered.sq_distances.data() + j * kk;
        const auto row = graph.neighbors(kept[j]);
        const auto row_d = graph.sq_distances_of(kept[j]);
        bool intact = kk == graph.k;
        for (std::size_t m = 0; m < kk && intact; ++m)
          intact = new_index[row[m]] != kNoPoint;
        if (intact) {
          for (std::size_t m = 0; m < kk; ++m) {
            out_i[m] = new_index[row[m]];
            out_d[m] = row_d[m];
          }
          continue;
        }
        // As build_knn_graph does: k + 1 results, the point itself left out.
        const std::size_t found = tree_ptr->knn(pts[j], kk + 1, idx.data(), d2.data());
        std::size_t m = 0;
        for (std::size_t q = 0; q < found && m < kk; ++q) {
          if (idx[q] == Index(j)) continue;
          out_i[m] = idx[q];
          out_d[m] = d2[q];
          ++m;
        }
        for (; m < kk; ++m) {
          out_i[m] = out_i[m > 0 ? m - 1 : 0];
          out_d[m] = out_d[m > 0 ? m - 1 : 0];
        }
      }
    }
    graph = std::move(renumbered);
  }
}

}  // namespace scanmend::detail
