#pragma once
// The hole-filling pipeline (paper §5–6): for each detected hole, the most similar patch of the
// model itself is copied onto it (rank_candidates, candidate_transform), refined by ICP on the
// rim band (§6.1), warped by a Dirichlet Laplace solve so that it meets the rim (§6.2–6.3), and
// resampled at the rim's density. Colour comes from the best colour candidate, aligned by
// coloured ICP (Eq. 12) and corrected by the same Laplace solve. When no candidate is similar
// enough, or on request, a smooth fill (thin-plate spline height, harmonic colour) is used.
// See docs/fill.md for the method, its departures from the paper and its measurements.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scanmend/core/point_cloud.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/fill_options.h"
#include "scanmend/fill/fill_preparation.h"
#include "scanmend/fill/hole_choice.h"
#include "scanmend/select/rank_candidates.h"

namespace scanmend {

/// The source patch used for one channel of one hole.
struct ChosenPatch {
  bool used = false;
  /// Rank of `candidate` in its channel's list; −1 when the source is a hand-drawn region.
  int rank = 0;
  Candidate candidate;            ///< centre, rotation, mirror, similarity (unset for a region)
  std::size_t region_points = 0;  ///< points of the hand-drawn region (0 for a candidate)
  PatchAdjustment adjust;         ///< the user's adjustment applied after the alignment
  /// Source → placed: initial alignment, refinement, then the adjustment.
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();
  /// Registration of the copied rim band onto the hole's band (ICP for geometry, coloured ICP
  /// for colour).
  double fitness = 0, rmse = 0, color_rmse = 0;
  int iterations = 0;
  /// How far the refinement moved the copied points' centroid, in hole radii, and whether its
  /// transform was kept (false: not run — fewer than 6 copied points in the band —, little
  /// overlap, or a shift beyond FillOptions::max_icp_shift; the fitness and RMSE above are then
  /// the initial placement's).
  double shift = 0;
  bool refined = false;
};

/// The colour synthesis of a hole whose colour is not copied (FillOptions::
/// color_synthesis_margin; docs/fill.md, "Session 17: colour that continues").
struct ColorSynthesisReport {
  bool tried = false;   ///< the context was rasterized and tested
  bool chosen = false;  ///< the new points' colours are the exemplar fill's
  int trials = 0;       ///< held-out discs of the context (0: none fitted in it)
  /// Share of the synthesized cells whose colour fewer than 2 % of the rim's cells show within
  /// 15 ΔE (exemplar_inpainting.h foreign_share); above 3 % the synthesis is refused.
  double foreign_share = 0;
  double harmonic_de = 0, synthesized_de = 0;  ///< their mean ΔE76 by either method
  int grid_width = 0, grid_height = 0;
  float cell = 0;          ///< grid cell (world units)
  std::size_t points = 0;  ///< new points given a synthesized colour
  double seconds = 0;
};

/// What happened at one hole.
struct HoleFillReport {
  int hole_id = 0;
  FillMethod method = FillMethod::Context;  ///< the method that filled it
  std::string reason;                       ///< why that method
  ChosenPatch geometry, color;
  std::vector<Candidate> top_geometry, top_color;  ///< the ranked candidates, best first
  int cg_iterations = 0, color_cg_iterations = 0;  ///< Laplace solves (warp or harmonic colour)
  double cg_residual = 0, color_cg_residual = 0;
  std::size_t band_points = 0;        ///< existing points of the hole's rim band
  std::size_t copied_points = 0;      ///< copied points in the warp (band + interior)
  std::size_t uncovered_samples = 0;  ///< samples the copy did not reach (smooth surface there)
  std::size_t points_added = 0;
  /// Fill rounds: 1 = the hole's own height field only; each further round filled what the
  /// previous ones left open (FillOptions::cover_rounds); 0 when nothing was added.
  int rounds = 0;
  std::size_t remainder_patches = 0;  ///< smooth patches of rounds ≥ 2, each in its own plane
  std::size_t remainder_points = 0;   ///< points those patches added (part of points_added)
  /// First-round points a remainder patch lay over or under, dropped (not in points_added).
  std::size_t replaced_points = 0;
  double remainder_seconds = 0;  ///< time of the rounds after the first (part of seconds)
  float sample_spacing = 0;      ///< rim nearest-neighbour spacing used for the new samples
  /// The new points were moved onto the empty pixels of a depth frame's lattice
  /// (FillOptions::depth_frame_lattice); the counts above are those before.
  bool on_lattice = false;
  /// The depth frame's level step at the hole over the rim spacing when the fill followed the
  /// frame's quantised depths (FillOptions::depth_levels), 0 otherwise.
  float depth_step = 0;
  /// The rim band's roughness (world units; FillOptions::match_noise), and the standard
  /// deviation of the noise the new points were given to match it (0 when none).
  double rim_roughness = 0, noise_sigma = 0;
  /// How many times as rough the warp onto the rim made the copy where it fills the hole
  /// (FillOptions::max_warp_roughening); 0 when no copy was warped.
  double warp_roughening = 0;
  ColorSynthesisReport color_synthesis;
  double seconds = 0;
};

struct FillResult {
  /// The new points only, with unit normals, and colours when the input has colours.
  PointCloud added;
  std::vector<int> added_hole_id;  ///< #added: the hole each new point fills
  std::vector<HoleFillReport> holes;
  /// The oriented unit normals the fill used for the input's points (#P, in input order: the
  /// file's, or the detector's directions re-signed along the MST, or estimated; docs/fill.md
  /// step 1); empty when nothing was filled. The new points' normals face the same side.
  std::vector<Vec3f> input_normals;
  double seconds = 0;
};

/// Fills the holes of `cloud`.
/// @param[in] cloud  #P points; normals (used when present) and colours optional
/// @param[in] holes  the detection result for this cloud (holes_from_json results work too:
///                   missing oriented normals are estimated)
/// Holes are filled independently from the input (never from each other's new points), in the
/// order of `holes.holes`. Deterministic whatever the thread count.
/// Equal, bit for bit, to fill_holes(*prepare_fill(cloud, holes, options), options).
/// Throws PreconditionError for ids or choices that name no hole, and for choices out of range
/// (a candidate rank beyond the channel's list, a region index ≥ #P, a region of < 3 points).
FillResult fill_holes(const PointCloud& cloud, const HoleDetectionResult& holes,
                      const FillOptions& options = {});

/// Fills the holes of a prepared cloud (fill_preparation.h), reusing its cached rankings.
FillResult fill_holes(const FillPreparation& prep, const FillOptions& options);

/// The repaired cloud: `input` unchanged and in order, then `fill.added`, with an Int32 field
/// `hole_id` (−1 for input points); colours are kept when the input has them. Every point has a
/// normal: an input without normals gets `fill.input_normals` (never zeros, which viewers shade
/// as black or flat); an input with its own keeps them, and the new points' normals are turned
/// to the side the input's face when most of the input's face away from `fill.input_normals`.
PointCloud filled_cloud(const PointCloud& input, const FillResult& fill);

/// The candidate ranking of one hole, as fill_holes sees it (for `scanmend candidates`).
/// Throws PreconditionError when no hole has id `hole_id`.
CandidateRanking rank_hole_candidates(const PointCloud& cloud, const HoleDetectionResult& holes,
                                      int hole_id, const CandidateOptions& options = {});

}  // namespace scanmend
