#pragma once
// Manual selection (paper §5.3): a user's closed curve on the surface splits the points into two
// sides. The paper propagates fronts on a narrow band of its volumetric grid; we propagate over
// the kNN graph instead (the same two-manifold assumption, no grid): the points within a band
// around the curve block the growth, every other point is reached from one side or the other.

#include <optional>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct CurveSelectOptions {
  /// Half-width of the blocking band around the curve; 0 = the largest kNN edge length of the
  /// points near the curve, so that no graph edge can step over the band.
  float band = 0;
  /// Return the side containing the point nearest this seed; unset = the smaller side.
  std::optional<Vec3f> seed;
  bool include_band = true;  ///< add the band points adjacent to the chosen side
};

struct CurveSelection {
  std::vector<Index> inside;    ///< the selected side, sorted
  std::size_t other_side = 0;   ///< points of the other side(s)
  std::size_t band_points = 0;  ///< points within the band
  int components = 0;           ///< connected parts left when the band is removed (2 expected)
  float band = 0;               ///< half-width used
};

/// Splits the surface by the closed polyline `curve` (its last point joins its first).
/// @param[in] positions  #P locations; graph: their kNN graph
/// @param[in] curve      ≥ 3 points on or near the surface
CurveSelection select_by_curve(std::span<const Vec3f> positions, const KnnGraph& graph,
                               std::span<const Vec3f> curve,
                               const CurveSelectOptions& options = {});

/// Union and difference of two selections (sorted, unique index lists).
std::vector<Index> selection_union(std::span<const Index> a, std::span<const Index> b);
std::vector<Index> selection_difference(std::span<const Index> a, std::span<const Index> b);

}  // namespace scanmend
