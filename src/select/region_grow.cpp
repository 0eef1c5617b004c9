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
  if (++current_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    current_ = 1;
  }
  const float r2 = radius * radius;
  queue_.clear();
  stamp_[seed] = current_;
  if ((positions[seed] - center).squaredNorm() <= r2) queue_.push_back(seed);
  const std::size_t k = graph.k;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const Index p = queue_[head];
    out.push_back(p);
    const Index* nb = graph.indices.data() + std::size_t(p) * k;
    for (std::size_t j = 0; j < k; ++j) {
      const Index q = nb[j];
      if (stamp_[q] == current_) continue;
      stamp_[q] = current_;
      if ((positions[q] - center).squaredNorm() <= r2) queue_.push_back(q);
    }
  }
}

}  // namespace scanmend
