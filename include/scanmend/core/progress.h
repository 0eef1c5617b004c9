#pragma once
// Progress reporting for long steps, in the manner of CGAL's callbacks: a stage name and a
// fraction in [0, 1]. The library never prints; the CLI turns these calls into a terminal bar
// (and stays silent with --quiet or when stderr is not a TTY).

#include <functional>
#include <string_view>

namespace scanmend {

/// Called with the stage name and the fraction done. An empty callback is allowed everywhere.
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

/// Reports progress at most every `stride` steps, so hot loops stay cheap.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressCallback& callback, std::string_view stage, std::size_t total,
                   std::size_t updates = 100)
      : callback_(callback),
        stage_(stage),
        total_(total),
        stride_(total / (updates ? updates : 1) + 1) {
    report(0);
  }
  /// Call from one thread only (e.g. the master thread of a parallel loop).
  void step(std::size_t done) {
    if (callback_ && done % stride_ == 0) report(done);
  }
  void finish() { report(total_); }

 private:
  void report(std::size_t done) {
    if (callback_) callback_(stage_, total_ ? double(done) / double(total_) : 1.0);
  }
  const ProgressCallback& callback_;
  std::string_view stage_;
  std::size_t total_;
  std::size_t stride_;
};

}  // namespace scanmend
