#pragma once
// Private to the detect module: step 8 of detect_holes (docs/detect.md), the record of an
// accepted hole: orientation, boundary loop, area, confidence, centre and radius.

#include <span>
#include <vector>

#include "rim_geometry.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/open_fan.h"

namespace scanmend::detail {

/// Fills `hole` from its boundary (working indices) and the rim's plane `fit`. `hole.center`
/// must hold a first guess of the centre and `hole.normal` the plane's normal (turned outward
/// here by the oriented normals).
/// @param fan       the open-fan result (tangent-plane normals)
/// @param oriented  #P consistently oriented normals
/// @param coverage  rim coverage, for the confidence
/// @param saddle    distance-field value at the hole's saddle (world units)
/// @param two_sides whether the membrane separates two different fronts
void finish_hole(Hole& hole, std::span<const Vec3f> pts, const OpenFanResult& fan,
                 std::span<const Vec3f> oriented, const std::vector<Index>& boundary,
                 const PlaneFit& fit, float coverage, float saddle, bool two_sides);

/// The gap's inner radius about `center`: the 10th percentile of the boundary's distances to it
/// (the open-fan test also keeps a second row of points behind the rim).
float inner_radius(std::span<const Vec3f> pts, std::span<const Index> boundary,
                   const Vec3f& center);

}  // namespace scanmend::detail
