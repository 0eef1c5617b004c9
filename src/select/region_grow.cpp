#include "scanmend/select/region_grow.h"

#include <algorithm>

#include "scanmend/core/error.h"

namespace scanmend {

void RegionGrower::grow(const KnnGraph& graph, std::span<const Index> seeds,
                        const std::function<bool(Index)>& accept, std::vector<Index>& out) {
  SCANMEND_CHECK(graph.size() == stamp_.size(), "RegionGrower built for another graph");
  if (++current_ == 0) {  // wrapped: clear the marks once every 2^32 growths
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_ = 1;
  }
  queue_.clear();
  for (Index s : seeds) {
    if (stamp_[s] == current_) continue;
    stamp_[s] = current_;
    if (accept(s)) queue_.push_back(s);
  }
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const Index p = queue_[head];
    out.push_back(p);
    for (Index q : graph.neighbors(p)) {
      if (stamp_[q] == current_) continue;
      stamp_[q] = current_;
      if (accept(q)) queue_.push_back(q);
    }
  }
}

void RegionGrower::grow_ball(const KnnGraph& graph, Index seed, std::span<const Vec3f> positions,
                             const Vec3f& center, float radius, std::vector<Index>& out) {
  SCANMEND_CHECK(graph.size() == stamp_.size(), "RegionGrower built for another graph");
  grow_ball_rows(positions.data(), graph.indices.data(), graph.k, seed, center, radius, out);
}

void RegionGrower::grow_ball(const BallGraph& graph, Index seed, const Vec3f& center, float radius,
                             std::vector<Index>& out) {
  SCANMEND_CHECK(graph.size() == stamp_.size(), "RegionGrower built for another graph");
  grow_ball_rows(graph.positions.data(), graph.rows.data(), graph.k, seed, center, radius, out);
}

void RegionGrower::grow_ball_rows(const Vec3f* pos, const Index* rows, std::size_t k, Index seed,
                                  const Vec3f& center, float radius, std::vector<Index>& out) {
  if (++current_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_ = 1;
  }
  // The selector grows tens of thousands of these balls (docs/select.md, "Speed"): the queue is
  // a preallocated array (each point enters it at most once) and the visit test is branch-free,
  // because whether a neighbour is new and inside is unpredictable. The order is grow()'s: a
  // neighbour is appended when it was unvisited and inside, and marked visited either way.
  const float r2 = radius * radius;
  // One slot more than points: the branch-free append writes one past the last queued point.
  if (ball_queue_.size() <= stamp_.size()) ball_queue_.resize(stamp_.size() + 1);
  Index* const queue = ball_queue_.data();
  std::uint32_t* const stamp = stamp_.data();
  const std::uint32_t now = current_;
  std::size_t tail = 0;
  stamp[seed] = now;
  if ((pos[seed] - center).squaredNorm() <= r2) queue[tail++] = seed;
  for (std::size_t head = 0; head < tail; ++head) {
    // The row of a point a few places ahead in the queue: its load is what the loop waits for
    // (measured on the dragon's rankings: 8 % less CPU; also prefetching that row's neighbours'
    // positions and marks was slower).
    if (head + 6 < tail) __builtin_prefetch(rows + std::size_t(queue[head + 6]) * k);
    const Index* nb = rows + std::size_t(queue[head]) * k;
    for (std::size_t j = 0; j < k; ++j) {
      const Index q = nb[j];
      const bool fresh = stamp[q] != now;
      stamp[q] = now;
      const bool inside = (pos[q] - center).squaredNorm() <= r2;
      queue[tail] = q;
      tail += std::size_t(fresh & inside);
    }
  }
  out.insert(out.end(), queue, queue + tail);
}

}  // namespace scanmend
