#pragma once
// The open-fan boundary test of the paper (§4, reused in §5.4): project a point's neighbours
// onto its tangent plane; when the widest empty angular sector (the "open fan") exceeds a
// threshold, the point lies on a boundary of the surface (a hole's rim or an open scan's border).

#include <cstddef>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"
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
  /// Half-disc criterion (Bendels et al. 2006): a boundary point must also have the centroid
  /// of its projected neighbours shifted away from it by at least this fraction of their mean
  /// projected distance (half disc: 4/(3π) ÷ 2/3 ≈ 0.64; full disc: ≈ 0). It rejects the false
  /// gaps of anisotropic and uneven sampling (neighbours all in one scan line or one mesh row
  /// leave two wide gaps but a centred centroid). 0 disables it (the plain angle test).
  float min_centroid_shift = 0.25f;
  /// Empty-gap probe (used by the overload taking a KdTree): the point q at this distance from
  /// the point along the bisector of its widest gap must be at least `probe_clearance` × this
  /// distance from every sample, i.e. the gap must be empty at the scale of the sampling and
  /// not only among the k neighbours. Uneven and anisotropic mesh sampling (a dense row next to
  /// sparse ones) leaves wide gaps among the k nearest neighbours while the next samples lie
  /// just beyond them. World units; 0 disables the probe. detect_holes sets 3 × its spacing.
  float probe_distance = 0.0f;
  float probe_clearance = 0.6f;  ///< see probe_distance
  /// Narrow-gap probe (with the KdTree overload, when > 0 and below probe_distance): a point
  /// whose angle and half-disc criteria pass but whose probe at probe_distance lands on a
  /// sample is still a boundary point when the gap is a narrow one seen from both sides: the
  /// probe at this shorter distance is clear by narrow_probe_clearance × it, the sample that
  /// blocked the long probe (the far side of the gap) passes the angle and half-disc criteria
  /// itself with its widest gap facing back (within narrow_facing_deg), and the midpoint between
  /// the two is clear by narrow_probe_clearance × half their distance (the gap is empty across).
  /// A probe of length d and clearance c only passes across a gap of half-width ≥ d (1 + c) / 2.
  float narrow_probe_distance = 0.0f;
  float narrow_probe_clearance = 0.6f;  ///< see narrow_probe_distance
  float narrow_facing_deg = 45.0f;      ///< see narrow_probe_distance
};

/// Per-point result of the test.
struct OpenFanResult {
  std::vector<float> max_gap;  ///< #P largest angular gap (radians, 0..2π) of each tested point
  /// #P centroid shift of each tested point's projected neighbours ÷ their mean projected
  /// distance (0..1)
  std::vector<float> centroid_shift;
  std::vector<Vec3f> normals;  ///< #P unoriented PCA tangent-plane normals (unit)
  /// #P unit tangent direction halving each tested point's widest gap (towards the open side)
  std::vector<Vec3f> gap_direction;
  std::vector<char> boundary;  ///< #P 1 when the point is a boundary point, else 0
  /// #P 1 for the boundary points accepted by the narrow-gap probe only (not by the long one)
  std::vector<char> narrow;
  std::vector<Index> boundary_points;  ///< the boundary points, increasing
};

/// The open-fan test on the points `subset` of `points` (all points when `subset` is empty).
/// @param points  #P point locations
/// @param graph   kNN graph over `points` (neighbours nearest first)
/// @param subset  points to test; untested points get gap 0, normal (0,0,1), boundary 0
/// Runs in parallel; each point's result is written by one thread (thread-count independent).
OpenFanResult open_fan_test(std::span<const Vec3f> points, const KnnGraph& graph,
                            std::span<const Index> subset = {}, const OpenFanOptions& options = {});

/// The same with the empty-gap probe of `options.probe_distance`; `tree` indexes `points`.
OpenFanResult open_fan_test(std::span<const Vec3f> points, const KdTree& tree,
                            const KnnGraph& graph, std::span<const Index> subset = {},
                            const OpenFanOptions& options = {});

/// The boundary points among `subset` (all points when empty), increasing: the short form used
/// by the filler on a selected patch (§5.4).
std::vector<Index> open_fan_boundary_points(std::span<const Vec3f> points, const KnnGraph& graph,
                                            std::span<const Index> subset = {},
                                            const OpenFanOptions& options = {});

/// The distance from `center` to the centroid of `neighbors` projected onto the plane through
/// `center` with unit normal `normal`, divided by their mean projected distance to `center`
/// (0 when they all project onto the centre).
float projected_centroid_shift(const Vec3f& center, const Vec3f& normal,
                               std::span<const Vec3f> neighbors);

/// The largest angular gap as `largest_angular_gap` returns it, and in `bisector` the unit
/// tangent direction halving that gap (any tangent direction when the gap is the full turn).
float largest_angular_gap(const Vec3f& center, const Vec3f& normal,
                          std::span<const Vec3f> neighbors, Vec3f& bisector);

/// The largest angular gap (radians) of `neighbors` around `center` projected onto the plane
/// through `center` with unit normal `normal`. Neighbours at the centre's position are ignored;
/// with fewer than 2 usable neighbours the gap is 2π.
float largest_angular_gap(const Vec3f& center, const Vec3f& normal,
                          std::span<const Vec3f> neighbors);

}  // namespace scanmend
