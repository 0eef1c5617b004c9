#pragma once
// Private to the detect module: step 11 of detect_holes (docs/detect.md, "Session 8: depth
// frames"), the enclosed gaps of a depth frame's pixel lattice as holes.

#include <span>
#include <vector>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/detect/range_image.h"

namespace scanmend::detail {

/// For `pts` that are one depth frame (`image`, recover_range_image): appends the lattice's hole
/// gaps that no hole in `holes` already covers to `holes` (working indices), drops the holes
/// that lie behind a nearer surface, and makes `in_border` the frame's outline and its occlusion
/// shadows' rims, less every hole's boundary.
/// @param oriented  #P consistently oriented normals
/// @param median_nn the median nearest-neighbour distance (the depth-jump unit)
/// @param diag      image_holes, image_occlusions and rejected_small
void add_image_holes(const RangeImage& image, std::span<const Vec3f> pts, const OpenFanResult& fan,
                     std::span<const Vec3f> oriented, float median_nn, const DetectOptions& options,
                     std::vector<Hole>& holes, std::vector<char>& in_border,
                     DetectDiagnostics& diag);

}  // namespace scanmend::detail
