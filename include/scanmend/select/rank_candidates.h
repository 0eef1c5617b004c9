#pragma once
// Automatic patch selection (paper §5.2): candidate source patches for one hole, ranked by the
// curvature signatures f1–f6 (geometry) and the colour signatures g1–g9 (colour) of Eqs. 7–9 at
// 24 rotations, then re-ranked by a dense comparison of the resampled rim annulus at 24
// rotations and their mirror images (polar_descriptor.h).
//
// Departures from the paper (docs/select.md): candidate centres come from a voxel cover of the
// surface at about half the hole radius instead of octree cells; patches are discs of the
// context radius around the centre (a disc, unlike a square, is the same domain at every
// rotation) and are compared in the planar projection of their PCA frame, which is the initial
// value of the least-squares parameterization and equals it on the flat patches that pass the
// fold test.

#include <cstdint>
#include <span>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/progress.h"
#include "scanmend/select/hole_region.h"
#include "scanmend/select/local_frame.h"
#include "scanmend/select/patch_signature.h"
#include "scanmend/select/polar_descriptor.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

/// What the selector reads besides the cloud. Everything is indexed like cloud.positions.
struct SelectContext {
  const KdTree* tree = nullptr;     ///< over cloud.positions (required)
  const KnnGraph* graph = nullptr;  ///< kNN graph of cloud.positions, k ≥ 6 (required)
  std::span<const float> k1, k2;    ///< #P principal curvatures, or empty (no f1–f6, κ channels)
  /// #P flags, non-zero for points near any hole or border: no candidate patch may contain one.
  /// Empty: none.
  std::span<const std::uint8_t> excluded;
  float spacing = 0;  ///< sampling spacing; 0 = estimate (median 6th-neighbour distance)
};

struct CandidateOptions {
  /// Candidate centres are about cover_factor × hole radius apart. 0.35 with refine_count 16
  /// measured right on 8/8 holes of the repeated-relief fixture (0.5: 6/8; docs/select.md).
  float cover_factor = 0.35f;
  /// At most this many candidate centres: on a surface many times the hole's size the cover is
  /// coarsened to this count (and the refinement searches the coarse cells at the fine pitch),
  /// so that a hole's ranking costs about the same whatever the scan's size; 0 = no limit.
  std::size_t max_centers = 32768;
  /// The compared context extends from the hole's rim to context_factor × hole radius.
  float context_factor = 1.6f;
  /// Candidate centres must be at least this × context radius from the hole's centre, so that a
  /// candidate's patch does not overlap the hole's context.
  float min_center_distance = 1.5f;
  int rings = 4;  ///< rings of the dense polar descriptor, over [0.5 r, context radius]
  /// Candidates re-ranked densely per channel (the best by signature similarity).
  std::size_t rerank_count = 64;
  std::size_t top = 8;  ///< candidates returned per channel
  /// The dense comparison also turns each candidate's frame by 15° / angle_steps steps (and
  /// keeps the best turn in Candidate::frame), so that two PCA frames that happen to differ by
  /// an odd angle still meet within 15° / (2 angle_steps).
  int angle_steps = 3;
  /// The best this many densely ranked candidates are refined in translation: every eligible
  /// point within one cover cell of the centre is tried as a centre.
  std::size_t refine_count = 16;
  bool dense_rerank = true;
  bool allow_mirror = true;  ///< include the 24 mirror images in the dense comparison
  /// A patch with fewer points than this fraction of the expected π R² / spacing² is rejected
  /// (a border, a thin part, or undetected holes).
  float min_fill_fraction = 0.6f;
  /// Fold test: rms height over context radius, and the smallest normal · w.
  float max_relative_rms_height = 0.35f;
  float min_normal_dot = 0.2f;
  std::array<float, 6> geometry_weights{1, 1, 1, 1, 1, 1};        ///< w_j of Eq. 9 for f1–f6
  std::array<float, 9> color_weights{1, 1, 1, 1, 1, 1, 1, 1, 1};  ///< w_j for g1–g9
  float sensitivity = 2.0f;                                       ///< r of Eq. 8
  PolarCompareOptions compare;
  /// When a patch would hold more points than this (π (1.25 R)² / spacing²), the ranking runs
  /// on a coarse copy of the cloud (coarse_cloud.h) with about this many points per patch, so
  /// that its cost does not grow with the hole's size in spacings; 0 never coarsens.
  std::size_t max_patch_points = 1000;
  ProgressCallback progress;  ///< stage "select candidates"
};

/// One candidate source patch, for one channel (geometry or colour).
///
/// The transform that maps the candidate onto the hole: a point with coordinates (x, y, h) in
/// `frame` goes to (x', y', h) in the hole's frame, (x', y') = Rot(rotation × 15°) · (x, ±y)
/// with −y when `mirrored`.
struct Candidate {
  Index center_index = 0;  ///< the cloud point at the candidate's centre
  Vec3f center = Vec3f::Zero();
  LocalFrame frame;       ///< the candidate's frame, origin at the centre, w along its normals
  int rotation = 0;       ///< chosen rotation index i (i × 15°), 0..23
  bool mirrored = false;  ///< chosen mirror flag
  float signature_similarity = 0;  ///< Eq. 9 at the signature's best rotation (this channel)
  int signature_rotation = 0;      ///< that best rotation
  /// Dense distance at (rotation, mirrored) for this channel (lower is better); the signature
  /// ranking leaves it at +inf when dense re-ranking is off.
  float dense_distance = 0;
  float score = 0;  ///< the ranking key, higher is better: 1 / (1 + dense distance), or Eq. 9
  std::size_t patch_points = 0;  ///< points in the candidate's disc
};

struct CandidateRanking {
  LocalFrame hole_frame;          ///< the hole context's frame, origin at the hole centre
  PatchSignature hole_signature;  ///< over the hole's context (outside the hole)
  std::size_t hole_context_points = 0;
  float context_radius = 0;           ///< R = context_factor × hole radius
  float spacing = 0;                  ///< the spacing used
  std::vector<Candidate> geometry;    ///< best first, at most `top`
  std::vector<Candidate> color;       ///< best first; empty when the cloud has no colours
  std::size_t centers = 0;            ///< candidate centres from the cover
  std::size_t rejected_excluded = 0;  ///< a patch contained an excluded point, or too near hole
  std::size_t rejected_sparse = 0;    ///< too few points (border, thin part)
  std::size_t rejected_fold = 0;      ///< poor plane fit or a normal turning away
  std::size_t evaluated = 0;          ///< candidates compared
  /// The coarse sampling the ranking ran on (CandidateOptions::max_patch_points), 0 = none.
  /// Candidate centres are input points either way; patch_points then counts coarse points.
  float coarse_cell = 0;
  double seconds = 0;
};

/// Ranks the candidate patches of `cloud` for `hole`.
/// @param[in] cloud  #P points with #P normals (required), colours optional
/// @param[in] ctx    kd-tree, graph, curvatures, exclusion mask
/// @param[in] hole   the hole region (radius > 0)
/// Throws PreconditionError on missing normals/tree/graph or mismatched sizes. Deterministic
/// whatever the thread count (per-candidate results; reductions are serial).
CandidateRanking rank_candidates(const PointCloud& cloud, const SelectContext& ctx,
                                 const HoleRegion& hole, const CandidateOptions& options = {});

/// Maps candidate-frame coordinates (x, y, h) to the hole frame under (rotation, mirrored).
Vec3f candidate_to_hole(const Vec3f& local, int rotation, bool mirrored);

/// The world-space transform that copies the candidate patch onto the hole: a point p near the
/// candidate goes to T · p near the hole (hole frame ∘ candidate_to_hole ∘ candidate frame⁻¹).
/// Its 3 × 3 block is orthogonal with det = −1 when the candidate is mirrored, the convention of
/// the align module's transforms; it is the initial alignment that ICP refines.
Eigen::Matrix4f candidate_transform(const Candidate& candidate, const LocalFrame& hole_frame);

}  // namespace scanmend
