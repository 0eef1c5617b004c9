#pragma once
// The "four-sided" local patch of paper §5.1 (Fig. 5b): the points p with |op·u| ≤ L and
// |op·v| ≤ L in the patch's own PCA frame (origin o at its centre of mass), reached by region
// growing from o over the kNN graph so that the patch does not jump to another sheet.

#include <array>
#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/select/local_frame.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct FourSidedPatchOptions {
  float half_length = 0;  ///< L, in model units (> 0)
  /// Frame/selection rounds: the frame is refitted on the selected square and the square
  /// re-selected. 2 settles the frame of a smooth patch.
  int iterations = 2;
};

struct FourSidedPatch {
  std::vector<Index> indices;  ///< the patch's points, in growth order
  LocalFrame frame;            ///< PCA frame of `indices` (origin at their centre of mass)
  /// The four farthest corner points (maximal ±x ± y, in the order (+,+), (−,+), (−,−), (+,−)):
  /// the positional constraints of Eq. 1's first term.
  std::array<Index, 4> corners{};
};

/// Selects the four-sided patch around point `seed`.
/// @param[in] positions  #P point locations
/// @param[in] normals    empty, or #P normals (orients w toward their mean)
/// @param[in] graph      kNN graph of `positions`
/// @param[in] seed       index of the start point
/// The first frame is the PCA of the points within L of `seed` reached over the graph.
FourSidedPatch select_four_sided_patch(std::span<const Vec3f> positions,
                                       std::span<const Vec3f> normals, const KnnGraph& graph,
                                       Index seed, const FourSidedPatchOptions& options);

}  // namespace scanmend
