#pragma once
// Private to the detect module: step 6 of detect_holes (docs/detect.md, "Active contours", §4
// after Xie et al.): fronts launched at every local maximum of the distance field (and from the
// far space when it takes part), grown furthest-first, merged at passages, kept apart at leaks
// and at the membranes.

#include <cstdint>
#include <span>
#include <vector>

#include "scanmend/core/disjoint_sets.h"
#include "scanmend/detect/detect_holes.h"
#include "sparse_grid.h"

namespace scanmend::detail {

// The flood's nodes: stored cells, then one node per unstored block (those are all "far"), then
// the space past the grid's bounding box.
struct FloodNodes {
  const SparseGrid& grid;
  std::uint32_t outside() const { return std::uint32_t(grid.cell_count() + grid.block_count()); }
  // Node of the cell at (x, y, z): a stored cell, its unstored block, or the outside.
  std::uint32_t node(int x, int y, int z) const {
    const std::int64_t c = grid.cell(x, y, z);
    if (c >= 0) return std::uint32_t(c);
    if (c == kOutside) return outside();
    return std::uint32_t(grid.cell_count() +
                         std::size_t(grid.block_linear(x >> 3, y >> 3, z >> 3)));
  }
};

/// The flood's regions: every empty, non-membrane cell reached, its front (the root of its
/// union-find set, flattened), and which fronts are the outside.
struct Fronts {
  std::vector<char> reached;        ///< #cells 1 for cells the fronts reached
  std::vector<std::uint32_t> root;  ///< per FloodNodes node: its front
  std::vector<char> is_outer;       ///< per node: 1 when its front is the outside
};

/// Grows the fronts over `grid`, never entering occupied or membrane cells.
/// @param membrane        #cells 1 for membrane cells
/// @param boundary_flags  #P 1 for boundary points (a collision whose nearest sample is one
///                        met through a gap: not merged)
/// @param band            the band half-width in cells (sizes the bucket queue)
/// @param diag            maxima, passages and leaks are counted here
Fronts grow_fronts(const SparseGrid& grid, const std::vector<char>& membrane,
                   std::span<const char> boundary_flags, int band, const DetectOptions& options,
                   DetectDiagnostics& diag);

}  // namespace scanmend::detail
