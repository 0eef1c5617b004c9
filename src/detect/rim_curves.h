#pragma once
// Private to the detect module: step 9 of detect_holes (docs/detect.md, "Rim curves"), the §5.4
// curves of boundary points that no membrane hole claimed, each classified by itself: a hole
// when it goes around an empty centre and its points' open fans face that centre.

#include <span>
#include <vector>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend::detail {

/// Appends the holes found as rim curves to `holes` (working indices) and clears their points
/// from `in_border`.
/// @param local6    #P 6th-neighbour distance of each point (local_spacings)
/// @param oriented  #P consistently oriented normals
/// @param spacing   the global spacing s6
/// @param r_curve   the global §5.4 tolerance; the local one is options.curve_link_spacings ×
///                  local6
/// @param diag      curve_holes and rejected_curves are counted here
void add_rim_curve_holes(std::span<const Vec3f> pts, const KdTree& tree, const KnnGraph& graph,
                         std::span<const float> local6, const OpenFanResult& fan,
                         std::span<const Vec3f> oriented, float spacing, float r_curve,
                         const DetectOptions& options, std::vector<Hole>& holes,
                         std::vector<char>& in_border, DetectDiagnostics& diag);

}  // namespace scanmend::detail
