#pragma once
// Separating boundary points into curves with a Euclidean minimum spanning tree (paper §5.4,
// Fig. 10), and ordering one curve as a loop.

#include <span>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

/// The boundary curves of `indices`: the connected parts of the Euclidean minimum spanning tree
/// of those points once every edge longer than `r` is cut (§5.4: points of different curves are
/// assumed more than r apart).
/// @param points   #P point locations
/// @param indices  the boundary points (indices into `points`), any order, no duplicates
/// @param r        tolerance (> 0), e.g. 2–3 sampling spacings
/// @return the curves, each increasing; curves ordered by their smallest index. The parts of an
///         EMST cut at r are exactly the connected components of the graph joining points closer
///         than r, which is what is computed (radius queries and union-find), in O(n log n).
std::vector<std::vector<Index>> separate_boundary_curves(std::span<const Vec3f> points,
                                                         std::span<const Index> indices, float r);

/// The same with a tolerance that follows the local sampling: points i and j (positions in
/// `indices`) are joined when closer than max(`r`, (`link_radius[i]` + `link_radius[j]`) / 2).
/// On unevenly sampled surfaces (coarsely tessellated flat parts of a mesh) a rim's points lie
/// several global spacings apart, and the global r alone breaks one rim into pieces.
/// @param link_radius  per entry of `indices`, its local tolerance (world units, ≥ 0)
std::vector<std::vector<Index>> separate_boundary_curves(std::span<const Vec3f> points,
                                                         std::span<const Index> indices, float r,
                                                         std::span<const float> link_radius);

/// The edges (pairs of indices into `points`) of the Euclidean minimum spanning forest of
/// `indices` restricted to edges not longer than `r` (use +inf for the full EMST; that is
/// quadratic, so keep the set small). Deterministic: ties broken by index.
std::vector<std::pair<Index, Index>> euclidean_mst(std::span<const Vec3f> points,
                                                   std::span<const Index> indices, float r);

struct LoopOrder {
  std::vector<Index> order;  ///< the curve's points in loop order (a permutation of the input)
  bool closed = false;       ///< true when the points go once around their centre
  float coverage = 0;        ///< fraction of 36 angular sectors around the centre holding points
};

/// Orders a boundary curve as a loop: by angle around its centroid in its best-fit plane, which
/// is exact for the star-shaped rims of disc-like holes. `closed` is false (and the order is then
/// only a sweep) when the points cover less than 90 % of the angular sectors around the centre.
LoopOrder order_boundary_loop(std::span<const Vec3f> points, std::span<const Index> curve);

}  // namespace scanmend
