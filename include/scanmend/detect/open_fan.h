#pragma once
// The open-fan boundary test of the paper (§4, reused in §5.4): project a point's neighbours
// onto its tangent plane; when the widest empty angular sector (the "open fan") exceeds a
// threshold, the point lies on a boundary of the surface (a hole's rim or an open scan's border).

#include <cstddef>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct OpenFanOptions {
  /// Neighbours projected per point (the first min(k, graph.k) of the graph). 16 measured best
  /// on the noisy synthetic holes (docs/detect.md): fewer make noise gaps look like rims, more
  /// reach across small holes.
  std::size_t k = 16;
  /// A point is a boundary point when its largest angular gap exceeds this (degrees). Interior
  /// points of a uniform sampling have gaps near 60°, rim points near 180°.
  float gap_angle_deg = 110.0f;
};

/// Per-point result of the test.
struct OpenFanResult {
  std::vector<float> max_gap;  ///< #P largest angular gap (radians, 0..2π) of each tested point
  std::vector<Vec3f> normals;  ///< #P unoriented PCA tangent-plane normals (unit)
  std::vector<char> boundary;  ///< #P 1 when the point is a boundary point, else 0
  std::vector<Index> boundary_points;  ///< the boundary points, increasing
};

/// The open-fan test on the points `subset` of `points` (all points when `subset` is empty).
/// @param points  #P point locations
/// @param graph   kNN graph over `points` (neighbours nearest first)
/// @param subset  points to test; untested points get gap 0, normal (0,0,1), boundary 0
/// Runs in parallel; each point's result is written by one thread (thread-count independent).
OpenFanResult open_fan_test(std::span<const Vec3f> points, const KnnGraph& graph,
                            std::span<const Index> subset = {}, const OpenFanOptions& options = {});

/// The boundary points among `subset` (all points when empty), increasing: the short form used
/// by the filler on a selected patch (§5.4).
std::vector<Index> open_fan_boundary_points(std::span<const Vec3f> points, const KnnGraph& graph,
                                            std::span<const Index> subset = {},
                                            const OpenFanOptions& options = {});

/// The largest angular gap (radians) of `neighbors` around `center` projected onto the plane
/// through `center` with unit normal `normal`. Neighbours at the centre's position are ignored;
/// with fewer than 2 usable neighbours the gap is 2π.
float largest_angular_gap(const Vec3f& center, const Vec3f& normal,
                          std::span<const Vec3f> neighbors);

}  // namespace scanmend
