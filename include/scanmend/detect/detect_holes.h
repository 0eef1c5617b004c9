#pragma once
// Automatic hole detection on raw, unoriented, noisy point sets (paper §4): an unsigned distance
// field on a sparse blocked grid, active contours grown furthest-first from its maxima and from
// the outer bounding space, and the open-fan boundary test at the places where the contours
// meet across a gap of the surface. See docs/detect.md for the method and its measurements.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/progress.h"
#include "scanmend/core/types.h"

namespace scanmend {

struct DetectOptions {
  /// Grid cell size (world units). 0: `cell_factor` × the sampling spacing (the median distance
  /// to the 6th neighbour), raised when needed so the grid's longest side has at most
  /// `max_grid_cells` cells. An explicit size must lie between the scan's extent / 1e6 and its
  /// extent (PreconditionError otherwise).
  float cell_size = 0;
  /// Cell size in spacings when cell_size is 0. 1.5 measured best (docs/detect.md): smaller lets
  /// gaps between scan lines leak the fronts, larger hides holes under ~3 spacings.
  float cell_factor = 1.5f;
  /// Upper bound on cells along the grid's longest side when cell_size is 0 (bounds memory on
  /// very dense scans; the smallest detectable hole then grows with the scan's extent).
  int max_grid_cells = 1024;
  /// Neighbours of the open-fan test and of the PCA tangent planes.
  std::size_t boundary_k = 16;
  /// Open-fan threshold (degrees): a point whose widest empty angular sector on its tangent
  /// plane exceeds it is a boundary point.
  float fan_angle_deg = 110.0f;
  /// Half-disc criterion of the boundary test (OpenFanOptions::min_centroid_shift): the
  /// centroid of a boundary point's projected neighbours must be shifted by at least this
  /// fraction of their mean distance. 0: the plain open-fan test.
  float fan_centroid_shift = 0.25f;
  /// Empty-gap probe of the boundary test (OpenFanOptions::probe_distance), in spacings; 0
  /// disables it. 3 spacings with clearance 0.6 measured best (docs/detect.md): 2 / 0.8 flags
  /// fewer points but loses the noisy rims of small holes.
  float fan_probe_spacings = 3.0f;
  float fan_probe_clearance = 0.6f;  ///< OpenFanOptions::probe_clearance
  /// Narrow-gap probe of the boundary test (OpenFanOptions::narrow_probe_distance), in
  /// spacings; 0 disables it. Its points serve the rim curves and the border only (no
  /// membrane, no front, no membrane hole's boundary) and may be at most
  /// `max_curve_narrow_fraction` of a rim curve. Measured (docs/detect.md, session 6): with
  /// the loop coverage below, detect_eval's punched recall 0.861 / 0.861 → 0.889 / 0.861 and
  /// one false hole fewer; 60° facing, or a minimum width across of 2.5 local spacings, did
  /// no better.
  float fan_narrow_probe_spacings = 2.0f;
  float fan_narrow_probe_clearance = 0.6f;  ///< OpenFanOptions::narrow_probe_clearance
  float fan_narrow_facing_deg = 45.0f;      ///< OpenFanOptions::narrow_facing_deg
  /// Holes wider than this radius (world units) are not looked for; the grid's band around the
  /// surface is sized from it (inf: the band is max_band_cells wide).
  float max_hole_radius = std::numeric_limits<float>::infinity();
  /// Band half-width cap in cells: the distance field is stored only this far from the surface.
  int max_band_cells = 24;
  /// The band's cap on a depth frame (recover_range_image; with range_image_holes): the frame's
  /// enclosed holes are all found on its pixel lattice whatever their size, so the field need
  /// not reach the middle of large ones. Measured on the Kinect frame and its punched case:
  /// the same holes at 8 cells as at 24, detection 5.5 → 1.8 s (docs/detect.md, session 9).
  int frame_band_cells = 8;
  /// Half-angle (degrees) of the wedge around a boundary point's tangent plane whose cells form
  /// the membrane: the continuation of the sheet across the gap, allowing for the rim's tilt on
  /// curved surfaces.
  float membrane_angle_deg = 20.0f;
  /// Group membrane cells by 26-connectivity (true) or 6-connectivity (false).
  bool membrane_26_connected = true;
  /// Holes whose boundary has fewer points are dropped.
  std::size_t min_hole_points = 8;
  /// Smallest hole: the distance value (in cells) at the hole's saddle must reach this. The
  /// paper's fronts cannot tell a gap of one cell from the sampling itself.
  float min_saddle_cells = 2.0f;
  /// A membrane is a hole only when its rim points cover at least this fraction of the 36
  /// angular sectors around its centre (a rim all around the gap, not a tip or a crease).
  /// Measured (docs/detect.md): the membranes of the complete models cover ≤ 0.39, a false one
  /// on the Kinect frame 0.50; a sparse rim of n points fills at most n sectors, and the noisy
  /// rocker arm's hole 3 (44 points) covers 0.56, which 0.6 missed.
  float min_rim_coverage = 0.55f;
  /// The same for a rim curve (no membrane: a curve has less evidence of a gap than a
  /// membrane the fronts stopped at, and rings of 0.53 occur on the complete models).
  float min_curve_coverage = 0.6f;
  /// Or a rim curve goes around when its points cover at least this fraction of its length in
  /// their own loop order (the polygon through them by angle about the centre; its sides
  /// longer than `curve_loop_step` rim spacings are uncovered); 0 disables it. A rim of n
  /// points fills at most n of the 36 sectors. Measured (docs/detect.md, session 6): 0.95
  /// and 0.85 find 4 more of detect_eval's punched holes (bunny_closed and armadillo, 12 / 12
  /// each) and change nothing else; 0.75 adds 2 holes of unknown truth on the Kinect frame and
  /// 2 on the dragon.
  float min_curve_loop_coverage = 0.95f;
  float curve_loop_step = 2.5f;  ///< see min_curve_loop_coverage
  /// A rim curve is not a hole when more than this fraction of its points pass the boundary
  /// test by the narrow-gap probe alone (fan_narrow_probe_spacings).
  float max_curve_narrow_fraction = 1.0f / 3.0f;
  /// A membrane hole's boundary: its rim points plus the boundary points within this many
  /// spacings of them. The membrane cells' nearest samples are only part of a sparse first row;
  /// the open-fan test flags the rest of the rim a spacing or two behind. 2.5 measured better
  /// than 1.5 (docs/detect.md: armadillo's sparse hole 3 found, punched boundary recall
  /// 0.861 / 0.884 → 0.940 / 0.920 clean / noisy), 2.0 in between without that hole.
  float hole_rim_grow_spacings = 2.5f;
  /// A membrane hole's centre (the inner rim's centroid) must be at least this fraction of its
  /// mean rim radius from every sample (the gap is empty); 0 disables the test. Measured
  /// (docs/detect.md): true holes 0.46–0.92, the membranes rejected by it 0.20–0.38.
  float min_empty_ratio = 0.42f;
  /// Let the fronts run through the space beyond the band (one plateau at +inf, the paper's
  /// "outer bounding space"). Off, the fronts stay in the band, so the two sides of an open
  /// sheet stay apart and a hole in it separates two fronts like a hole in a closed surface.
  bool connect_far_space = false;
  /// A hole's membrane must separate two different fronts (inside and outside, or the two sides
  /// of an open sheet). A membrane with the same front on both sides spans no gap of the sheet:
  /// it runs out into the air from a crease or a thin tip.
  bool require_two_sides = false;
  /// Classify the §5.4 boundary curves no membrane hole claimed (docs/detect.md, "Rim curves"):
  /// a curve is a hole when its rim coverage, empty centre, in-plane tangents, inward-facing
  /// fans, width and rim density say so. It finds the holes whose membranes are too shallow or
  /// run into a border's (measured: punched recall 0.667 → 0.778 without noise, bunny_scan 2 →
  /// 3 of 5), with no false hole on the complete models.
  bool rim_curve_holes = true;
  /// §5.4 tolerance of the rim-curve pass in local spacings: boundary points closer than
  /// max(global r, this × the mean of their 6th-neighbour distances) are one curve. 3 measured
  /// best (docs/detect.md): 0 (global r only) splits the coarse rims of the rocker arm, 2–2.5
  /// joined false boundary points into false holes.
  float curve_link_spacings = 3.0f;
  /// A rim curve is a hole only when at least this fraction of its points have their widest
  /// open-fan gap facing the curve's centre (an outer border's gaps face away from it); a far
  /// membrane is a border when fewer than this fraction of its rim points do.
  float min_inward_fraction = 0.65f;
  /// A scan on which the inside/outside labels of the fronts decide at least this share of the
  /// points' orientations encloses a volume: a closed surface, which has no border. Its far
  /// membranes go through the hole tests instead (the ones facing away from their centre are
  /// the sparse sampling of thin parts: a stick, a tail). Measured shares: the complete closed
  /// models 0.93–1.0, the chameleon point set 0.52; open scans and fragments 0–0.026 (a
  /// leaky closed model can score low too: the dragon 0.03, bunny_scan 0.09). 1 or more: off.
  float closed_label_fraction = 0.25f;
  /// A rim curve is a hole only when its points' tangent planes agree with the curve's plane:
  /// mean |point normal · curve normal| at least this (a ring of false boundary points around a
  /// limb has them across, ≈ 0). A hole across a fold of angle β has about cos(β / 2), so 0.5
  /// admits folds up to 120°: measured 0.68 at 105°, 0.52–0.67 at 110–118° (without spurs),
  /// 0.58 on the Kinect frame's round hole, whose rim runs over a depth step; 0.7 (until
  /// session 5) missed them. No other rim curve of the benchmark or of detect_eval's cases is
  /// accepted down to 0.2 (docs/detect.md, session 5).
  float min_rim_parallel = 0.5f;
  /// A rim curve that bounds an empty, wide gap but fails the sheet tests (inward fans,
  /// parallelism, coverage) is tried once more without its spurs: only its points within this
  /// many rim spacings behind its inner rim, sector by sector (0: no second try). A crease of
  /// boundary points ending at a hole (a sharp fold, a depth step) joins its curve. Measured
  /// (docs/detect.md, session 5): 1.0 and 1.5 find the Kinect frame's round hole, 2.5 keeps
  /// too much of the crease; no other case changes at 0–2.5.
  float curve_spur_spacings = 1.5f;
  /// min_empty_ratio for rim curves (irregular holes: the centroid may come near the rim).
  float min_curve_empty_ratio = 0.2f;
  /// A rim curve is a hole only when at most this many samples (other than its own points) lie
  /// 1.5 rim spacings or more inside its inner rim, near its plane: a hole is empty, a sparsely
  /// sampled region is not.
  std::size_t max_interior_samples = 2;
  /// A rim curve is a hole only when its points are sampled about as densely as the surface
  /// next to them: median 6th-neighbour distance of the curve ÷ that of its non-boundary kNN
  /// neighbours at most this. At a gap's edge the ratio is that of a half disc (measured
  /// 1.19–1.52); a density fall-off (a mesh's sparsely tessellated cap) gives 1.74–2.47.
  float max_rim_spacing_ratio = 1.6f;
  /// A rim curve is a hole only when its mean radius is at least this many rim spacings (the
  /// median 6th-neighbour distance of its points).
  float min_gap_spacings = 2.0f;
  /// Depth frames (docs/detect.md, "Session 8: depth frames"): when the points are one view
  /// seen from the origin on a pixel lattice (recover_range_image), the lattice's enclosed gaps
  /// at least two pixels wide are holes too, unless their rim has fewer than min_hole_points
  /// points or is mostly depth jumps (an occlusion shadow, `max_image_jump_share`); a hole
  /// found above whose centre lies behind a nearer surface of the frame is dropped, and the
  /// border becomes the frame's outline and its occlusions' rims. It finds the small holes of
  /// RGB-D frames the field's cells cannot resolve (Kinect frame: 1 → 4 of its 4 scored holes,
  /// border recall 0.606 → 0.998).
  bool range_image_holes = true;
  /// A gap whose rim polygon has at least this share of its length in depth jumps is an
  /// occlusion, not a hole. Measured on the Kinect frame: its surface holes 0.00–0.48, its
  /// occlusion shadows 0.72–1.00.
  float max_image_jump_share = 0.6f;
  /// A depth jump: consecutive rim points farther apart than this many median
  /// nearest-neighbour distances.
  float depth_jump_spacings = 6.0f;
  /// Report the outer border of open scans as a hole too (it is always in `border`).
  bool include_border = false;
  /// Statistical outlier removal (k = 16, 3 σ) before anything else; removed points are never
  /// boundary points.
  bool remove_outliers = true;
  /// An outlier must also score more than this many times the mean score of its own 16
  /// neighbours (0: no such test). The samples of a sparsely tessellated region score high
  /// against the cloud but not against each other; dropping them made point-set gaps that
  /// swallowed punched holes nearby and made false ones. 2 measured best on the benchmark
  /// (docs/detect.md: punched recall 0.583 / 0.667 → 0.833 / 0.833); it keeps the Kinect frame's
  /// flying pixels, which come in streaks.
  float outlier_neighbor_ratio = 2.0f;
  /// With remove_outliers and an automatic cell, also drop clusters detached from the scan when
  /// the points' box is wider than max_grid_cells cells: connected components of the kNN graph
  /// outside the largest ones (which hold 99 % of the points) whose bounding box lies farther
  /// from theirs than their box's longest side. Too many points for the statistical test, they
  /// would stretch the field's box and coarsen its cell for every hole (docs/detect.md, step 1).
  bool remove_detached_clusters = true;
  ProgressCallback progress;  ///< stages "spacing", "boundary test", "distance field", "flood"
};

/// One detected hole. Indices refer to the input cloud (cloud.source_index_of maps them to
/// file order).
struct Hole {
  int id = 0;
  std::vector<Index> boundary;    ///< boundary points ∂Υ, increasing
  std::vector<Index> loop_order;  ///< the same points ordered around the hole (see `closed`)
  bool closed = false;            ///< loop_order goes once around the hole
  Vec3f center = Vec3f::Zero();   ///< area centroid of the inner rim (docs/detect.md, step 8)
  Vec3f normal = Vec3f::UnitZ();  ///< unit normal of the boundary's best-fit plane, outward
  float radius = 0;  ///< inner radius: 10th percentile of the boundary's distances to the centre
  float area = 0;    ///< area enclosed by loop_order (vector area of the polygon)
  /// In [0, 1]: rim coverage × agreement of the rim normals with the hole normal × whether the
  /// contours met here from two different sides of the surface.
  float confidence = 0;
  float saddle_distance = 0;  ///< distance field value at the hole's saddle (world units)
};

struct DetectDiagnostics {
  std::size_t points_used = 0;         ///< points after outlier removal
  std::size_t outliers = 0;            ///< points removed as outliers
  std::size_t boundary_points = 0;     ///< points passing the open-fan test anywhere
  int grid_dims[3] = {0, 0, 0};        ///< grid size in cells
  std::size_t stored_blocks = 0;       ///< 8³ blocks held (the sparse grid)
  std::size_t total_blocks = 0;        ///< blocks a dense grid would hold
  std::size_t stored_cells = 0;        ///< cells held
  std::size_t occupied_cells = 0;      ///< cells holding points
  int band_cells = 0;                  ///< band half-width in cells
  std::size_t maxima = 0;              ///< fronts launched: local maxima and far regions
  std::size_t passages = 0;            ///< front collisions at d ≥ min_saddle_cells (merged)
  std::size_t leaks = 0;               ///< collisions below min_saddle_cells (not merged)
  std::size_t membrane_cells = 0;      ///< cells of the membranes spanning surface gaps
  std::size_t membranes = 0;           ///< membrane components
  std::size_t rejected_membranes = 0;  ///< membranes too shallow (saddle < min_saddle_cells)
  std::size_t rejected_small = 0;      ///< gaps with fewer than min_hole_points rim points
  std::size_t rejected_coverage = 0;   ///< gaps whose rim does not go around them
  std::size_t rejected_one_sided = 0;  ///< gaps with the same front on both sides
  std::size_t rejected_empty = 0;      ///< gaps with samples near their centre
  std::size_t border_membranes = 0;    ///< gaps running out to the far space (borders)
  /// gaps running out to the far space whose rim faces their centre: holes, not borders
  std::size_t far_holes = 0;
  std::size_t curve_holes = 0;         ///< holes found as rim curves, not by a membrane
  std::size_t rejected_curves = 0;     ///< rim curves examined and found not to bound a hole
  std::size_t oriented_by_labels = 0;  ///< normals oriented directly by inside/outside labels
  bool range_image = false;            ///< the points were recognised as one depth frame
  int image_size[2] = {0, 0};          ///< its lattice, width × height pixels
  std::size_t image_holes = 0;         ///< holes found as gaps of the frame's lattice
  /// gaps of the lattice rejected as occlusion shadows, and holes found behind a nearer surface
  std::size_t image_occlusions = 0;
  double seconds_spacing = 0, seconds_boundary = 0, seconds_field = 0, seconds_flood = 0,
         seconds_holes = 0, seconds_total = 0;
};

struct HoleDetectionResult {
  std::vector<Hole> holes;  ///< by decreasing radius; ids 0.. in that order
  /// Outer border points of an open scan, increasing (not holes); of a depth frame, also the
  /// rims of its occlusion shadows.
  std::vector<Index> border;
  float spacing = 0;    ///< sampling spacing used (median 6th-neighbour distance)
  float mean_nn = 0;    ///< mean nearest-neighbour distance (the benchmark's s)
  float cell_size = 0;  ///< grid cell size used
  /// #P unit normals consistently oriented outward by the inside/outside labelling of the flood
  /// (propagated along neighbours where the labels do not decide); outliers get (0, 0, 0).
  std::vector<Vec3f> oriented_normals;
  std::vector<char> boundary_flags;  ///< #P 1 for points passing the open-fan test
  DetectDiagnostics diagnostics;
  /// One line each, for the CLI to print: e.g. a field coarsened by the scan's extent.
  std::vector<std::string> warnings;
};

/// Detects the holes of `cloud` (positions only are read; #P ≥ 1).
HoleDetectionResult detect_holes(const PointCloud& cloud, const DetectOptions& options = {});

}  // namespace scanmend
