#pragma once
// A surface sample thinned to a budget evenly over its extent: one representative per cell of a
// grid sized for that count. The fill's implicit rim surface (docs/fill.md, "Session 12") solves
// a dense system over such a thinning; a stride subsample of a scan would cluster along its
// scan lines instead.

#include <cstddef>
#include <span>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

struct ThinnedSample {
  std::vector<Vec3f> positions;  ///< one input point per occupied cell
  std::vector<Vec3f> normals;    ///< the cell's mean normal, unit length
};

/// About `budget` representatives of the points of a surface: per occupied cell of a grid, the
/// point nearest the cell's mean, with the cell's mean normal (a cell whose normals cancel is
/// skipped). The cell starts at the bounding box's largest side / √budget (a surface's cells
/// number about its area over a cell's square) and grows until at most `budget` cells are
/// occupied, for up to 16 rounds; after those, up to twice the budget is accepted, and a cloud
/// that occupies more (it fills a volume) gives an empty result rather than a system that size.
/// Cells in key order: deterministic.
/// Throws PreconditionError when the normals do not match the positions or budget is 0.
ThinnedSample thin_evenly(std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                          std::size_t budget);

}  // namespace scanmend
