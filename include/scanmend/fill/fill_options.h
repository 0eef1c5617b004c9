#pragma once
// The options of the hole-filling pipeline (fill_holes.h), including the user's per-hole choices
// (hole_choice.h).

#include <cstddef>
#include <limits>
#include <vector>

#include "scanmend/align/icp.h"
#include "scanmend/core/progress.h"
#include "scanmend/fill/hole_choice.h"
#include "scanmend/select/rank_candidates.h"

namespace scanmend {

/// How the copied patch's shape is bent to meet the rim (docs/fill.md, step 5).
enum class GeometryWarp {
  /// Thin-plate: the copy's own smooth surface (a thin-plate spline of its rim band) is replaced
  /// by the hole's, so only the copy's detail is pasted. Carries a curvature difference between
  /// source and hole across the whole hole.
  ThinPlate,
  /// The paper's Laplace warp (§6.2–6.3): a harmonic displacement from the rim. Cannot bend the
  /// middle of the hole (a harmonic function has no interior extremum).
  Laplace,
};

struct FillOptions {
  FillMethod method = FillMethod::Context;
  /// Ids of the holes to fill (HoleDetectionResult::holes[i].id); empty fills all.
  std::vector<int> ids;
  /// The user's choices, at most one per hole id (a hole id without a hole, or given twice, is a
  /// PreconditionError). Holes without a choice are filled automatically. A choice for a hole
  /// that `ids` leaves out is ignored. On a cloud without colours the colour choice is ignored.
  std::vector<HoleChoice> choices;
  CandidateOptions candidates;  ///< patch selection (its `progress` is ignored)
  /// ICP of the copied rim band onto the hole's rim band. max_correspondence_distance = inf
  /// means "pick from the hole": max(2 spacings, hole radius / 4).
  IcpOptions icp{.max_correspondence_distance = std::numeric_limits<float>::infinity(),
                 .trim_fraction = 0.9f,
                 .metric = IcpMetric::PointToPlane,
                 .convergence = {}};
  /// Below this candidate score (CandidateRanking's 1 / (1 + dense distance)) the context
  /// method falls back to the smooth fill for that hole. Only the automatic choice is tested: a
  /// hole whose geometry the user chose (another rank, a region, an adjustment) is copied.
  float min_similarity = 0.0f;
  /// Below this ICP fitness of the automatic geometry copy (the fraction of its copied rim-band
  /// points that find a point of the hole's band within the correspondence distance) the copy
  /// does not meet the hole's surroundings and the hole is filled smoothly (docs/fill.md
  /// "Session 7: copies that do not meet their rim"). A copy the user chose is kept. 0: off.
  float min_band_fitness = 0.5f;
  /// Above this ratio of the copy's roughness where it fills the hole after its warp onto the
  /// rim to the same before it (quadric_roughness of the same copied points), the warp has not
  /// bent the copy but crumpled it — its displacement swings within a few spacings, as where
  /// the copy's band is a poor height field — and the hole is filled smoothly (docs/fill.md
  /// "Session 16: warps that crumple the copy"). A copy the user chose is kept. 0: off.
  float max_warp_roughening = 3.0f;
  /// ICP refines the selector's placement of a copy; it does not relocate it. A refinement that
  /// moves the copied points' centroid by more than this many hole radii has slid along the
  /// surface to another match (a groove, a cylinder: point-to-plane ICP is free along them) and
  /// is dropped: the placement it started from is kept (docs/fill.md "Session 13: ICP that
  /// slides away").
  float max_icp_shift = 1.0f;
  /// Width of the rim band (ICP and Dirichlet band) in spacings; at least band_radius_fraction ×
  /// hole radius, and never beyond the candidate's context disc.
  float band_spacings = 3.0f;
  float band_radius_fraction = 0.5f;
  /// New samples closer than this (× the rim's nearest-neighbour spacing) to an existing point
  /// are dropped: nothing is stacked on the scan.
  float min_existing_distance = 0.6f;
  /// Copied points within this (× spacing) of an existing point are rim band, not fill.
  float overlap_distance = 0.7f;
  GeometryWarp geometry_warp = GeometryWarp::ThinPlate;
  /// Below this score of the best colour candidate (1 / (1 + dense colour distance over the rim
  /// annulus)) the colour is not copied but interpolated harmonically from the rim, as in the
  /// smooth fill: a texture that does not continue anywhere else on the model is better
  /// guessed smooth than copied from a place that does not match (measured, docs/fill.md).
  /// Only the automatic colour choice is gated; 0 always copies.
  float min_color_similarity = 0.7f;
  /// The thin-plate splines (the smooth fill, and the hole's and copy's smooth surfaces of the
  /// thin-plate warp) are fitted to the band points within this many spacings (the larger of
  /// the input's and the rim's) of the rim, not the whole band: beyond a fillet or a crease the
  /// band's far points bend a nearly interpolating spline wildly inside the hole (rocker arm,
  /// docs/fill.md). 0 or less, or fewer than 12 such points: the whole band.
  float spline_band_spacings = 3.0f;
  /// When the input has its own normals, the smooth fill's surface (smooth method or fallback;
  /// not the T_hole of a copy) also fits the rim band's slopes: for each fitted band point, a
  /// point this many spacings (as spline_band_spacings) toward the hole's centre on the point's
  /// tangent plane, where that lands in the hole (docs/fill.md, "Session 5: shape under
  /// domes"). Estimated normals are never used so: they add no information to the heights they
  /// come from. 0: heights only.
  float rim_slope_spacings = 0.5f;
  /// A copy's heights are blended into the hole's smooth surface (`spline`, fitted to the rim
  /// band) over this many rim spacings inside the rim (smoothstep weight): the warp pins the
  /// copy's band, not the copied detail just inside it, which otherwise meets the rim with a
  /// step twice the input's own (bunny, two-sided seam 0.095 against 0.054 s; docs/fill.md
  /// "Session 6: the seam"). Deeper inside, the copy is kept as it is. The blend is at most a
  /// quarter of the hole's radius wide. 0: no blend.
  float seam_feather_spacings = 3.0f;
  /// Harmonic colours (the smooth fill's, a gated copy's, the remainder's) are blended into the
  /// nearest input point's colour over this many spacings from the input (weight 1 − d / reach):
  /// the harmonic solve blurs a textured rim's pattern within a spacing of the seam (docs/fill.md,
  /// "Session 11: the rim's texture continues"). 0: off.
  float rim_texture_spacings = 6.0f;
  /// A hole whose colour is not copied (no colour candidate passes min_color_similarity, or the
  /// smooth fill) gets exemplar-inpainted colours on its plane instead of harmonic ones when,
  /// on discs of its own context hidden and refilled by both methods, the synthesis's mean ΔE
  /// is below this fraction of the harmonic fill's: a line or an edge crossing the hole
  /// continues through it instead of being smeared (exemplar_inpainting.h; docs/fill.md,
  /// "Session 17: colour that continues"). 0: always harmonic.
  float color_synthesis_margin = 0.9f;
  /// The hole's own thin-plate surface (the smooth fill's, and T_hole of a copy; not the slope
  /// spline of rim_slope_spacings) is smoothed by the λ of least generalized cross-validation
  /// score instead of nearly interpolating the rim band. Off by default: on the punched meshes
  /// it flattens domes (armadillo 0.668 → 0.989 s, dragon 3.23 → 4.25 s); on a depth camera's
  /// quantised frame it follows the surface instead of the steps (Kinect, smooth fill, 0.497 →
  /// 0.352 s; docs/fill.md "Session 6: smoothing the rim spline for depth cameras").
  bool cross_validate_hole_spline = false;
  /// The hole's smooth surface (the smooth fill's, and T_hole of a copy) follows the zero set of
  /// the rim band's implicit surface (RimImplicit: a 3-D spline through the band's points and
  /// normals) rather than only the thin-plate extrapolation of the band's heights over its
  /// plane (docs/fill.md, "Session 12: the rim as an implicit surface"). false: the heights'
  /// spline alone.
  bool implicit_surface = true;
  /// The copy's thin-plate surface (GeometryWarp::ThinPlate) is smoothed by the λ of least
  /// generalized cross-validation score, so the noise of the copied band does not enter the
  /// displacement T_hole − T_copy; false: nearly interpolating, like the hole's (docs/fill.md).
  bool cross_validate_copy_spline = true;
  /// Rounds of filling per hole (docs/fill.md, "Covering the remainder"). Round 1 is the hole's
  /// height field; each further round re-runs the boundary test on the hole's rim points and new
  /// points (the new points counted as surface) and fills each loop of open points smoothly in
  /// its own plane: the parts of a hole that turn past 90° from the rim's mean normal (over an
  /// edge, a fold) that one height field cannot represent. 1: the first round only.
  int cover_rounds = 3;
  /// A point is open when its neighbours within open_test_spacings (× the rim's spacing),
  /// projected on its tangent plane, leave an angular gap wider than open_gap_degrees.
  float open_test_spacings = 2.5f;
  float open_gap_degrees = 100.0f;
  /// A remainder sample is kept only where the surface is open within this (× spacing): not
  /// over or under surface that is already there.
  float open_sample_spacings = 2.0f;
  /// Open points this close (× spacing) are one loop; loops of fewer points are left.
  float open_link_spacings = 3.0f;
  std::size_t min_open_points = 6;
  /// When the input is one depth frame (recover_range_image: points in camera coordinates on a
  /// pixel lattice), each hole's new points become one point per empty pixel they cover, on the
  /// pixel's ray (docs/fill.md, "Session 8: depth frames"): the output stays a frame, at the
  /// sensor's own density, with nothing stacked on the input.
  bool depth_frame_lattice = true;
  /// When that frame's depths are quantised (a sensor's integer depths: few distinct values,
  /// depth_levels) in steps of at least a quarter of the rim spacing at a hole, the steps are
  /// the sensor's, not the surface's: the hole's surface is smoothed by cross-validation (as
  /// cross_validate_hole_spline), that surface is the fill's geometry (an automatic copy gives
  /// the colour only: its steps lie at other depths), and the new points' depths are put on the
  /// frame's levels, after the scan's noise (docs/fill.md, "Session 11: a depth frame's depth
  /// levels"; Kinect frame 0.575 → 0.344 s, 6.2 → 0.5 % uncovered). false: depths kept continuous.
  bool depth_levels = true;
  /// The scan's noise continues into the new points (docs/fill.md, "Session 9: the scan's
  /// noise"): where the rim band's roughness (the RMS residual of each band point against a
  /// quadric over its 16 neighbours) is at least min_noise_spacings × the rim's spacing, each
  /// new point is moved along its normal by a Gaussian draw of the roughness the fill lacks
  /// (deterministic per hole and point); below it the fill stays smooth. Measured per hole: the
  /// clean meshes 0.01–0.09, but 0.07–0.16 at the rocker arm's creases and 0.12–0.24 on the
  /// armadillo's fine relief; the benchmark's noisy scans and the Kinect frame 0.24–0.42.
  /// false: always smooth.
  bool match_noise = true;
  float min_noise_spacings = 0.15f;
  /// Largest thin-plate spline system (band points beyond it are subsampled evenly).
  std::size_t max_spline_points = 400;
  ProgressCallback progress;  ///< stages "fill select" (one step per ranked hole), then "fill"
};

}  // namespace scanmend
