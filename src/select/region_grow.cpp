#include "scanmend/select/region_grow.h"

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

}  // namespace scanmend
