#pragma once
// Private to the fill pipeline: the shared preparation's members and the named steps of one
// hole's fill (hole_setup.cpp, place_patch.cpp, copy_fill.cpp), used by fill_holes.cpp and
// patch_preview.cpp.

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/detect/range_image.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_preparation.h"
#include "scanmend/fill/resample.h"
#include "scanmend/fill/smooth_fill.h"
#include "scanmend/select/principal_curvatures.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

/// What every hole of one cloud reads: the cloud with oriented normals, its kd-tree, graph,
/// curvatures and the exclusion mask of rank_candidates; and the per-hole ranking cache.
struct FillPreparation::Impl {
  const PointCloud* input = nullptr;
  const HoleDetectionResult* holes = nullptr;
  PointCloud cloud;  // positions and colours of the input, oriented unit normals
  std::unique_ptr<KdTree> tree;
  KnnGraph graph;
  PrincipalCurvatures curvatures;
  std::vector<std::uint8_t> excluded;
  float spacing = 0;
  /// `cloud.normals` are the input's own (measured by the scanner or taken from a mesh), not
  /// estimated from the positions: only then do they add slope information to the fill.
  bool measured_normals = false;
  /// The input's pixel lattice when it is one depth frame (FillOptions::depth_frame_lattice).
  std::optional<RangeImage> frame;
  /// The frame's depth levels when its depths are quantised (depth_levels); empty otherwise.
  std::vector<float> depth_levels;
  SelectContext ctx;  // points into the members above

  struct CachedRanking {
    CandidateOptions options;
    std::shared_ptr<const CandidateRanking> ranking;
  };
  mutable std::mutex mutex;
  mutable std::map<int, CachedRanking> rankings;

  /// The cached ranking of `hole` for `options` (computed and cached when missing or stale).
  std::shared_ptr<const CandidateRanking> ranking(const Hole& hole,
                                                  const CandidateOptions& options) const;
};

namespace fill_detail {

HoleRegion region_of(const Hole& hole, const PointCloud& cloud);
float median(std::vector<float> v);

/// The points within `radius` of `center` whose normal faces `up` and that are reachable from
/// `seeds` along kNN-graph edges inside that ball by a path no longer than `max_geodesic`: one
/// sheet, not a fold or a second sheet the ball cuts through. Increasing.
std::vector<Index> sheet_component(const FillPreparation::Impl& s, std::span<const Index> seeds,
                                   const Vec3f& center, float radius, const Vec3f& up,
                                   float max_geodesic = std::numeric_limits<float>::infinity());

/// One hole's rim band, frame, outline and new sample positions (docs/fill.md steps 3 and 7).
struct HoleSetup {
  const Hole* hole = nullptr;
  HoleRegion region;
  float r_max = 0;       // largest centre–rim distance (at least one spacing)
  float radius = 0;      // the detector's radius of the hole, or r_max when it gave none
  Vec3f up;              // the rim's mean normal
  float band_outer = 0;  // outer radius of the rim band
  /// The ranking's hole_frame (the band's plane without a ranking): the frame the candidate
  /// transforms and the user's adjustments map into.
  LocalFrame select_frame;
  /// The height-field domain of the fill (outline, samples, splines): the rim band's own plane,
  /// centred on the hole.
  LocalFrame frame;
  std::vector<Index> band;
  std::vector<Vec3f> band_pos, band_nrm, band_col, band_local;
  std::unique_ptr<KdTree> band_tree;  // over band_pos
  std::optional<RimOutline> outline;
  float sample_spacing = 0;  // the rim's nearest-neighbour spacing
  std::vector<Eigen::Vector2f> samples;
  ThinPlateSpline spline;            // the smooth surface over the band (frame coordinates)
  std::vector<Vec3f> rim_pos;        // the hole's boundary points (rim_tree keeps a span of them)
  std::unique_ptr<KdTree> rim_tree;  // over rim_pos
  float spline_reach = 0;            // band points this close to the rim fit the splines
  /// The smooth fill's surface when the input has its own normals: the band's heights and
  /// slopes (fit_rim_spline, FillOptions::rim_slope_spacings). Unset: `spline`.
  std::optional<ThinPlateSpline> slope_spline;
  /// The depth frame's level step at the band's depths over sample_spacing, when at least
  /// kMinDepthStepSpacings (FillOptions::depth_levels); 0 otherwise. Set, the steps are the
  /// band's detail: `spline` is smoothed by cross-validation and is the fill's geometry.
  float depth_step = 0;

  /// The indices into `world` of its points within spline_reach of the rim (all of them when
  /// fewer than 12 are): the points the hole's thin-plate spline is fitted to.
  std::vector<Index> near_rim_indices(std::span<const Vec3f> world) const;

  /// In the rim band's annulus: beyond the outline (+ half a spacing), within band_outer.
  bool in_band(const Vec3f& world, float spacing) const;
};

/// The thin-plate spline of at most `max_points` (evenly subsampled) of `local` points: nearly
/// interpolating (λ = 1e-4), or with the λ ≥ 1e-4 of least generalized cross-validation score
/// when `cross_validated` (gcv_lambda).
ThinPlateSpline fit_spline(std::span<const Vec3f> local, std::size_t max_points, float scale,
                           bool cross_validated);

/// The stride that takes at most about `budget` (≥ 1) of `size` items, evenly.
inline std::size_t subsample_stride(std::size_t size, std::size_t budget) {
  return size / std::max<std::size_t>(budget, 1) + 1;
}

/// Band normals closer than this to edge-on to the plane (normal · w below it) give no slope
/// point: the tangent-plane height of a near-vertical normal is unbounded.
inline constexpr float kMinSlopeNormalZ = 0.3f;
/// A slope point is kept only this far (× its step) in the plane from every band point: inside
/// the hole, where there are no heights.
inline constexpr float kSlopePointClearance = 0.5f;

/// The hole's smooth surface with the rim band's slopes (Hermite-type data, docs/fill.md
/// "Session 5: shape under domes"): the thin-plate spline of at most max_points / 2 (evenly
/// subsampled) of the `local` band points and, for each whose normal (`normals`, frame
/// coordinates) faces the plane, a slope point `slope_step` toward the hole's centre on its
/// tangent plane, unless that lands on the band. λ = 1e-4 as fit_spline. slope_step ≤ 0:
/// fit_spline(local, max_points, scale, false), bit for bit.
ThinPlateSpline fit_rim_spline(std::span<const Vec3f> local, std::span<const Vec3f> normals,
                               std::size_t max_points, float scale, float slope_step);

/// Bends `h.spline` (the hole's T_hole) onto the zero set of the rim band's implicit surface
/// (RimImplicit over h.band's points and normals): the spline's height at up to a few hundred of
/// h.samples is moved along the plane's normal to the implicit's nearest zero, and a thin-plate
/// correction through those moves and zero at the rim is added to it; h.slope_spline is
/// dropped (the implicit has the band's normals). No change when the implicit cannot be fitted
/// or has no zero near the samples (docs/fill.md, "Session 12: the rim as an implicit surface").
void follow_rim_implicit(const FillPreparation::Impl& s, HoleSetup& h);

/// Builds `out` (not movable: band_tree points into band_pos). `ranking` may be null (smooth).
void setup_hole(const FillPreparation::Impl& s, const Hole& hole, const CandidateRanking* ranking,
                const FillOptions& options, HoleSetup& out);

/// A source patch placed on the hole: its points and the source → placed transform.
struct PlacedPatch {
  std::vector<Index> source;  // input indices, increasing
  Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();
  ChosenPatch report;
};

/// Validates `choice` against the cloud (region indices) and the ranking (rank in range) for
/// one channel; PreconditionError with a message naming the hole otherwise.
void check_patch_choice(const PatchChoice& choice, const std::vector<Candidate>& list,
                        std::size_t cloud_size, int hole_id, const char* channel);

/// The geometry source of `choice` (a ranked candidate or a hand-drawn region) placed on the
/// hole: initial alignment, ICP on the rim band (§6.1), then the adjustment.
PlacedPatch place_geometry(const FillPreparation::Impl& s, const HoleSetup& h,
                           const CandidateRanking& ranking, const PatchChoice& choice,
                           const FillOptions& options);

/// The colour source likewise, refined by coloured ICP (Eq. 12).
PlacedPatch place_color(const FillPreparation::Impl& s, const HoleSetup& h,
                        const CandidateRanking& ranking, const PatchChoice& choice,
                        const FillOptions& options);

/// One sample's interpolated surface: height, normal (frame coordinates) and colour.
struct SampleValue {
  float h = 0;
  Vec3f normal = Vec3f::UnitZ();
  Vec3f color = Vec3f::Constant(0.5f);
  bool covered = false;
};

/// Warps the placed geometry copy onto the rim (§6.2–6.3) with colours `copy_colors` (one per
/// geometry source point, empty without colour) and interpolates it at the hole's samples.
/// Returns false (and says why in rep.reason) when the copy does not reach or surround the
/// hole, or when the warp crumples it (FillOptions::max_warp_roughening; not for a copy the
/// user chose, `by_hand`).
bool copy_fill(const FillPreparation::Impl& s, const HoleSetup& h, const PlacedPatch& geometry,
               std::span<const Vec3f> copy_colors, bool by_hand, const FillOptions& options,
               HoleFillReport& rep, std::vector<SampleValue>& values);

/// The new points of one hole and its report.
struct HoleOutput {
  std::vector<Vec3f> positions, normals, colors;
  HoleFillReport report;
};

/// Replaces the harmonic colours of a hole's new points (`out`) by exemplar-inpainted ones on the
/// hole's plane when held-out discs of its context say they predict it better
/// (FillOptions::color_synthesis_margin); reports in out.report.color_synthesis.
void synthesize_hole_colors(const FillPreparation::Impl& s, const HoleSetup& h,
                            const FillOptions& options, HoleOutput& out);

/// Replaces a hole's new points (`out`) by one on each empty pixel of a depth frame's lattice
/// that they cover (docs/fill.md, "Session 8: depth frames"): on the pixel's ray, where the plane
/// of the new points around it crosses it, with their weighted normal and colour. Pixels set in
/// `claimed` (#pixels; by earlier holes) are skipped, and the ones used are set.
void resample_on_lattice(const RangeImage& image, std::vector<char>& claimed, HoleOutput& out);

/// The distinct depths (z) of `pts`, increasing, when the points share them (a depth camera's
/// integer depths: at least 16 points per level on average); empty otherwise.
std::vector<float> depth_levels(std::span<const Vec3f> pts);

/// The gap between the `levels` around depth z (lo ≤ z < hi); infinite outside their range.
float level_step(std::span<const float> levels, float z);

/// The median level_step at the depths of `pts` (0 when none lies within the levels' range).
float median_level_step(std::span<const float> levels, std::span<const Vec3f> pts);

/// z moved to the nearer of the `levels` around it, when these are at most `max_step` apart.
float snap_to_level(std::span<const float> levels, float z, float max_step);

/// Moves each of a hole's new points along its ray from the camera onto the nearer depth level
/// (snap_to_level): the fill continues the frame's quantisation steps.
void snap_to_depth_levels(std::span<const float> levels, float max_step, HoleOutput& out);

/// A hole's depth steps count (HoleSetup::depth_step) from this fraction of the rim spacing.
inline constexpr float kMinDepthStepSpacings = 0.25f;
/// Levels farther apart than this (× the rim spacing) are not one step of the sensor.
inline constexpr float kMaxDepthStepSpacings = 3.0f;

/// RMS over `queries` of the height of the quadric fitted, in the PCA frame of each query's 16
/// nearest `points` (the query among them when it is one), at the query: the scan's roughness
/// there, noise and whatever the quadric does not follow (docs/fill.md, session 9).
double quadric_roughness(std::span<const Vec3f> points, const KdTree& tree,
                         std::span<const Vec3f> queries);

/// Continues the scan's noise into a hole's new points (FillOptions::match_noise): when the
/// rim band's roughness is at least min_noise_spacings × the rim spacing, the new points are
/// moved along their normals (along the pixel's ray on a depth frame's lattice) by Gaussian
/// draws of the roughness they lack; sets the report's noise_sigma.
void match_scan_noise(const FillPreparation::Impl& s, const Hole& hole, const FillOptions& options,
                      HoleOutput& out);

/// Fills what the hole's first fill (`out`) left open, for up to FillOptions::cover_rounds − 1
/// more rounds (docs/fill.md, "Covering the remainder"): the rim points and new points whose
/// neighbours (input and new) leave an angular gap are grouped into loops, and each loop is
/// filled smoothly in the plane normal to its own mean normal. Appends to `out` and sets its
/// report's `rounds`, `remainder_patches` and `remainder_points`.
void cover_remainder(const FillPreparation::Impl& s, const HoleSetup& h, const FillOptions& options,
                     HoleOutput& out);

}  // namespace fill_detail
}  // namespace scanmend
