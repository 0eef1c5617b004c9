#pragma once
// Outlier removal, the first step of the paper's pre-processing (§3: "outliers and noise are
// removed" before hole detection).

#include <cstddef>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct OutlierOptions {
  std::size_t k = 16;      ///< neighbours whose mean distance scores each point
  float std_ratio = 2.0f;  ///< removed when the score exceeds mean + std_ratio × stddev
};

struct OutlierResult {
  std::vector<Index> inliers;   ///< kept points, increasing
  std::vector<Index> outliers;  ///< removed points, increasing
  float mean_distance = 0;      ///< mean over all points of their mean neighbour distance
  float stddev = 0;             ///< standard deviation of that per-point score
};

/// The statistical outlier score of every point: its mean distance to its first `k` neighbours in
/// `graph` (k ≤ graph.k), with the mean and sample standard deviation over the points, summed
/// serially in index order (the same figures whatever the thread count).
struct NeighborDistanceScores {
  std::vector<float> score;  ///< #P
  double mean = 0;
  double stddev = 0;  ///< 0 for fewer than 2 points
};
NeighborDistanceScores neighbor_distance_scores(const KnnGraph& graph, std::size_t k);

/// Statistical outlier removal (as PCL's StatisticalOutlierRemoval and Open3D's
/// remove_statistical_outlier): a point is an outlier when its mean distance to its k nearest
/// other points is more than std_ratio standard deviations above the cloud's mean.
OutlierResult remove_statistical_outliers(const KdTree& tree, const OutlierOptions& options = {});

struct RadiusOutlierOptions {
  float radius = 0;               ///< search radius (> 0), e.g. a few spacings
  std::size_t min_neighbors = 4;  ///< other points needed within `radius` to be kept
};

struct RadiusOutlierResult {
  std::vector<Index> inliers;   ///< kept points, increasing
  std::vector<Index> outliers;  ///< removed points, increasing
  double mean_neighbors = 0;    ///< mean number of other points within the radius
};

/// Radius outlier removal (PCL's RadiusOutlierRemoval): a point is an outlier when fewer than
/// min_neighbors other points lie within `radius` of it.
RadiusOutlierResult remove_radius_outliers(const KdTree& tree, const RadiusOutlierOptions& options);

}  // namespace scanmend
