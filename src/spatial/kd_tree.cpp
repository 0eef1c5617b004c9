#include "scanmend/spatial/kd_tree.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <nanoflann.hpp>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"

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

// nanoflann's k-nearest result set, but ordered by (distance, index): among points at equal
// distance the lower index wins, also at the k-th place, so the neighbour set is the one a
// brute-force sort would give and does not depend on the tree's traversal order. That makes
// the first m neighbours of a k-query equal to an m-query, and every result independent of
// the thread count. worstDist() is nudged one ulp up once full, so that nanoflann still offers
// points (and visits cells) tied with the current k-th distance.
class TieBreakingKnnResult {
  // std::nextafter(d, max) for the squared distances (finite, ≥ 0), without the libm call that
  // nanoflann's inner loop made for every candidate point: the next float up is the next bit
  // pattern up.
  static float next_up(float d) {
    if (!(d < std::numeric_limits<float>::max()))
      return std::isnan(d) ? d : std::numeric_limits<float>::max();
    return std::bit_cast<float>(std::bit_cast<std::uint32_t>(d) + 1u);
  }

 public:
  TieBreakingKnnResult(std::size_t capacity, Index* indices, float* dists)
      : capacity_(capacity), indices_(indices), dists_(dists) {}

  std::size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  float worstDist() const {
    return full() ? next_up(dists_[capacity_ - 1]) : std::numeric_limits<float>::max();
  }
  bool addPoint(float dist, Index index) {
    if (full() && !precedes(dist, index, dists_[capacity_ - 1], indices_[capacity_ - 1]))
      return true;
    std::size_t i = count_ < capacity_ ? count_++ : capacity_ - 1;
    for (; i > 0 && precedes(dist, index, dists_[i - 1], indices_[i - 1]); --i) {
      dists_[i] = dists_[i - 1];
      indices_[i] = indices_[i - 1];
    }
    dists_[i] = dist;
    indices_[i] = index;
    return true;
  }

 private:
  static bool precedes(float d, Index i, float d2, Index i2) {
    return d < d2 || (d == d2 && i < i2);
  }
  std::size_t capacity_;
  std::size_t count_ = 0;
  Index* indices_;
  float* dists_;
};

}  // namespace

struct KdTree::Impl {
  SpanAdaptor adaptor;
  Tree tree;
  Impl(std::span<const Vec3f> pts, int leaf)
      : adaptor{pts}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf)) {
    tree.buildIndex();
  }
};

KdTree::KdTree(std::span<const Vec3f> points, const KdTreeOptions& options) : points_(points) {
  // Every stage's neighbourhoods come from a tree: one check here keeps NaN and overflowing
  // squared distances out of all of them (the readers drop such points before).
  SCANMEND_CHECK(std::all_of(points.begin(), points.end(), is_usable_position),
                 "KdTree: a coordinate is NaN/Inf or beyond ±1e18 (squared distances overflow)");
  impl_ = std::make_unique<Impl>(points, std::max(1, options.leaf_size));
}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::knn(const Vec3f& query, std::size_t k, Index* indices,
                        float* sq_distances) const {
  if (k == 0 || points_.empty()) return 0;
  TieBreakingKnnResult result(k, indices, sq_distances);
  impl_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return result.size();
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

std::span<const Index> KdTree::leaf_order() const {
  return impl_->tree.vAcc;
}

Neighbor KdTree::nearest(const Vec3f& query) const {
  SCANMEND_CHECK(!points_.empty(), "nearest() on an empty kd-tree");
  Index i = 0;
  float d2 = 0;
  knn(query, 1, &i, &d2);
  return {i, d2};
}

}  // namespace scanmend
