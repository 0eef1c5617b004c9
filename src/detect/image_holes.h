#pragma once
// Private to the detect module: step 10 of detect_holes (docs/detect.md, "Session 8: depth
// frames"), the enclosed gaps of a depth frame's pixel lattice as holes.

#include <span>
#include <vector>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend::detail {

/// When `pts` are one depth frame, appends its lattice's hole gaps that no hole in `holes`
/// already covers to `holes` (working indices), and makes `in_border` the frame's outline and
/// its occlusion shadows' rims, less every hole's boundary. Returns whether they are a frame.
/// @param oriented  #P consistently oriented normals
/// @param median_nn the median nearest-neighbour distance (the depth-jump unit)
/// @param diag      range_image, image_size, image_holes, image_occlusions and rejected_small
bool add_image_holes(std::span<const Vec3f> pts, const KnnGraph& graph, const OpenFanResult& fan,
                     std::span<const Vec3f> oriented, float median_nn, const DetectOptions& options,
                     std::vector<Hole>& holes, std::vector<char>& in_border,
                     DetectDiagnostics& diag);

}  // namespace scanmend::detail
