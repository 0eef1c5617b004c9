#pragma once
// The user's correction of a copied patch (hole_choice.h, paper §6.1) as a world transform.

#include <Eigen/Core>

#include "scanmend/fill/hole_choice.h"
#include "scanmend/select/local_frame.h"

namespace scanmend {

/// The world-space transform of `adjust` in `frame` (the hole's frame): in frame coordinates
/// l ↦ Rot_w(rotate_degrees) · M · l + translate, with M = diag(1, −1, 1) when mirrored, else the
/// identity. Composed after the automatic alignment: placed = adjustment_transform · aligned.
/// det of its 3 × 3 block is −1 when mirrored.
Eigen::Matrix4f adjustment_transform(const LocalFrame& frame, const PatchAdjustment& adjust);

}  // namespace scanmend
