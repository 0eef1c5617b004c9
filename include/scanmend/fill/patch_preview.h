#pragma once
// The copied source patch of one hole before it is glued (paper §6.1): where the automatic
// alignment and the user's adjustment put it, so that an interactive front end can show it and
// let the user turn, move or mirror it before the warp (§6.2).

#include <vector>

#include <Eigen/Core>

#include "scanmend/core/point_cloud.h"
#include "scanmend/fill/fill_preparation.h"
#include "scanmend/fill/hole_choice.h"

namespace scanmend {

struct PatchPreview {
  int hole_id = 0;
  /// Source → placed: the candidate's transform (or the initial alignment of a hand-drawn
  /// region), refined by ICP on the rim band, then the adjustment.
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();
  /// The placed source patch: #S positions, unit normals, and colours when the cloud has them.
  PointCloud patch;
  std::vector<Index> source_indices;  ///< #S input points of the patch, increasing
  float icp_fitness = 0;              ///< of the automatic refinement (0 when not run)
};

/// The geometry channel of `choice` placed on hole `choice.hole_id`, exactly as fill_holes
/// places it before the warp (`choice.method` and `choice.color` are not read).
/// Throws PreconditionError for an unknown hole id, a candidate rank out of range, a region
/// index out of range or a region of fewer than 3 points, and when the hole has no candidate
/// and no region is given.
PatchPreview preview_patch(const FillPreparation& prep, const HoleChoice& choice,
                           const FillOptions& options = {});

}  // namespace scanmend
