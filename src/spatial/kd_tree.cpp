#include "scanmend/spatial/kd_tree.h"

#include <algorithm>

#include <nanoflann.hpp>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

// nanoflann's dataset adaptor over a span of Vec3f.
struct SpanAdaptor {
  std::span<const Vec3f> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SpanAdaptor>,
                                                 SpanAdaptor, 3, Index>;

// Equal distances are ordered by index so that neighbour lists are deterministic.
void sort_ties(Index* idx, float* d2, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    if (d2[i] == d2[i - 1] && idx[i] < idx[i - 1]) {
      std::size_t j = i;
      while (j > 0 && d2[j] == d2[j - 1] && idx[j] < idx[j - 1]) {
        std::swap(idx[j], idx[j - 1]);
        --j;
      }
    }
  }
}

}  // namespace

struct KdTree::Impl {
  SpanAdaptor adaptor;
  Tree tree;
  Impl(std::span<const Vec3f> pts, int leaf)
      : adaptor{pts}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf)) {
    tree.buildIndex();
  }
};

KdTree::KdTree(std::span<const Vec3f> points, const KdTreeOptions& options)
    : points_(points), impl_(std::make_unique<Impl>(points, std::max(1, options.leaf_size))) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::knn(const Vec3f& query, std::size_t k, Index* indices,
                        float* sq_distances) const {
  if (k == 0 || points_.empty()) return 0;
  const std::size_t n = impl_->tree.knnSearch(query.data(), k, indices, sq_distances);
  sort_ties(indices, sq_distances, n);
  return n;
}

std::size_t KdTree::knn(const Vec3f& query, std::size_t k, std::vector<Neighbor>& out) const {
  k = std::min(k, points_.size());
  thread_local std::vector<Index> idx;
  thread_local std::vector<float> d2;
  idx.resize(k);
  d2.resize(k);
  const std::size_t n = knn(query, k, idx.data(), d2.data());
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = {idx[i], d2[i]};
  return n;
}

std::size_t KdTree::radius(const Vec3f& query, float radius, std::vector<Neighbor>& out) const {
  out.clear();
  if (points_.empty() || !(radius > 0)) return 0;
  thread_local std::vector<std::pair<Index, float>> matches;
  matches.clear();
  impl_->tree.radiusSearch(query.data(), radius * radius, matches,
                           nanoflann::SearchParams(32, 0, true));
  std::stable_sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  });
  out.reserve(matches.size());
  for (const auto& [i, d] : matches)
    out.push_back({i, d});
  return out.size();
}

Neighbor KdTree::nearest(const Vec3f& query) const {
  SCANMEND_CHECK(!points_.empty(), "nearest() on an empty kd-tree");
  Index i = 0;
  float d2 = 0;
  impl_->tree.knnSearch(query.data(), 1, &i, &d2);
  return {i, d2};
}

}  // namespace scanmend
