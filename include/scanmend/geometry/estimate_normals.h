#pragma once
// Unoriented surface normals by principal component analysis of each point's neighbourhood
// (Hoppe et al. 1992, the tangent plane estimate the paper's pre-processing assumes, §3).

#include <cstddef>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/progress.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct NormalEstimationOptions {
  /// Neighbours besides the point itself in each PCA neighbourhood (k + 1 points in all). 16 is
  /// about two rings of a uniform sampling: enough to average scanner noise, small enough not to
  /// round sharp features more than necessary. See docs/normals.md.
  std::size_t k = 16;
  ProgressCallback progress;  ///< stage "normals"
};

struct NormalEstimationResult {
  /// #P unit normals, each the eigenvector of the smallest eigenvalue of its neighbourhood's
  /// covariance. The sign is arbitrary; orient_normals_mst makes it consistent. Points with
  /// degenerate neighbourhoods (all neighbours coincide) get (0, 0, 1).
  std::vector<Vec3f> normals;
  /// #P surface variation λ0 / (λ0 + λ1 + λ2) (Pauly et al. 2002), λ0 ≤ λ1 ≤ λ2: 0 on a plane,
  /// 1/3 for isotropic scatter. A cheap curvature and noise indicator.
  std::vector<float> surface_variation;
  std::size_t k = 0;  ///< neighbours used per point (the smaller of options.k and graph.k)
};

/// PCA normals from the neighbours of a prebuilt graph (its first min(options.k, graph.k)
/// neighbours of each point). `graph` must have been built over `cloud.positions`.
NormalEstimationResult estimate_normals(const PointCloud& cloud, const KnnGraph& graph,
                                        const NormalEstimationOptions& options = {});

/// PCA normals with neighbourhoods found in `tree`, which must be built over `cloud.positions`.
/// Builds the kNN graph internally (progress stages "knn graph" then "normals").
NormalEstimationResult estimate_normals(const PointCloud& cloud, const KdTree& tree,
                                        const NormalEstimationOptions& options = {});

}  // namespace scanmend
