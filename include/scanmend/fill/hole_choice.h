#pragma once
// What a user decides for one hole (paper §5.3 and §6.1): which method fills it, which source
// patch gives its geometry and which its colour (a ranked candidate or a region drawn by hand),
// and how the copied patch is turned, moved or mirrored after the automatic alignment, before it
// is glued. `scanmend serve` builds these interactively; a plan file (fill_plan_json.h) stores
// them and `scanmend fill --plan` replays them exactly.

#include <optional>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

enum class FillMethod {
  Context,  ///< copy, align, warp a similar patch (§6); smooth fallback when none is similar
  Smooth,   ///< thin-plate spline height and harmonic colour only
};

/// "context" or "smooth".
const char* fill_method_name(FillMethod method);

/// The user's correction of a copied patch after the automatic alignment (§6.1), applied in the
/// hole's frame (origin at the hole centre, w along the hole's normal): first the mirror, then
/// the turn about w, then the move. The identity leaves the automatic alignment unchanged.
struct PatchAdjustment {
  bool mirror = false;       ///< reflect the patch across the frame's (u, w) plane: v → −v
  float rotate_degrees = 0;  ///< turn about the hole's normal, counter-clockwise about w
  Vec3f translate = Vec3f::Zero();  ///< move, in hole-frame coordinates (u, v, w), world units

  bool is_identity() const { return !mirror && rotate_degrees == 0 && translate.isZero(); }
};

/// Where one channel (geometry or colour) of one hole comes from.
struct PatchChoice {
  /// Rank in that channel's candidate list (0 = the best, the automatic choice).
  int candidate_rank = 0;
  /// A source region chosen by hand (select_by_curve, selection_union / selection_difference):
  /// sorted indices of input points. When non-empty it replaces the ranked candidates: the
  /// region is placed on the hole by initial_alignment (centroid, oriented box, normal flip
  /// check) and then refined like a candidate (ICP / coloured ICP on the rim band).
  std::vector<Index> source_region;
  PatchAdjustment adjust;  ///< applied after the automatic alignment (ICP), before the warp
};

/// All the choices for one hole. Holes without a HoleChoice are filled automatically.
struct HoleChoice {
  int hole_id = 0;
  std::optional<FillMethod> method;  ///< unset: FillOptions::method
  PatchChoice geometry;
  /// Colour source; unset: automatic (the best colour candidate, as without choices).
  std::optional<PatchChoice> color;
};

}  // namespace scanmend
