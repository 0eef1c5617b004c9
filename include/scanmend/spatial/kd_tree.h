#pragma once
// A kd-tree over a cloud's own position storage (nanoflann, through an adaptor: no copy).
// The points must outlive the tree and must not be moved or resized while it is in use.

#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

struct KdTreeOptions {
  int leaf_size = 10;  ///< nanoflann's leaf_max_size; 10 measured fastest for k = 16 queries
};

/// A neighbour found by a query: its index and squared distance.
struct Neighbor {
  Index index;
  float sq_distance;
};

class KdTree {
 public:
  /// Builds the tree over `points` (#P by 3, read in place).
  explicit KdTree(std::span<const Vec3f> points, const KdTreeOptions& options = {});
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  std::size_t size() const { return points_.size(); }
  std::span<const Vec3f> points() const { return points_; }

  /// The min(k, size()) nearest points of `query`, nearest first (ties broken by index, so
  /// results do not depend on thread count). Returns the number found.
  std::size_t knn(const Vec3f& query, std::size_t k, std::vector<Neighbor>& out) const;
  /// Raw form: fills `indices` and `sq_distances` (each at least k long).
  std::size_t knn(const Vec3f& query, std::size_t k, Index* indices, float* sq_distances) const;

  /// All points within `radius` of `query`, nearest first. Returns the number found.
  std::size_t radius(const Vec3f& query, float radius, std::vector<Neighbor>& out) const;

  /// The nearest point of `query` (size() must be > 0).
  Neighbor nearest(const Vec3f& query) const;

  /// A permutation of the point indices in which the points of each leaf are contiguous and
  /// nearby leaves are near each other. Visiting queries in this order keeps the tree nodes and
  /// points they touch in cache: for the 1M-point kNN graph, 3× faster than file order on a
  /// shuffled file, and within 15 % of it on a spatially coherent one.
  std::span<const Index> leaf_order() const;

 private:
  struct Impl;
  std::span<const Vec3f> points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scanmend
