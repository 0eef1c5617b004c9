#include "scanmend/detect/detect_holes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>

#include "fronts.h"
#include "hole_record.h"
#include "image_holes.h"
#include "outliers.h"
#include "rim_curves.h"
#include "rim_geometry.h"
#include "scanmend/core/disjoint_sets.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/boundary_curves.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/detect/range_image.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"
#include "sparse_grid.h"

namespace scanmend {
namespace {

using detail::angular_coverage;
using detail::fit_plane;
using detail::inner_rim;
using detail::kNoPoint;
using detail::OutlierOptions;
using detail::PlaneFit;
using detail::rim_curve_evidence;
using detail::RimCurveEvidence;
using detail::SparseGrid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One connected set of membrane cells: where the fronts stopped in a gap of the surface.
struct Membrane {
  std::vector<Index> rim;  // distinct nearest samples of its cells (all boundary points)
  float saddle = 0;        // largest distance value inside it
  bool touches_far = false;
  std::vector<std::uint32_t> sides;  // distinct flood regions touching it
};

}  // namespace

HoleDetectionResult detect_holes(const PointCloud& cloud, const DetectOptions& options) {
  const auto t_start = Clock::now();
  SCANMEND_CHECK(!cloud.empty(), "detect_holes: empty cloud");
  SCANMEND_CHECK(options.cell_factor > 0 && options.max_grid_cells >= 8 &&
                     options.max_band_cells >= 4 && options.frame_band_cells >= 4 &&
                     options.boundary_k >= 3,
                 "detect_holes: bad options");
  HoleDetectionResult result;
  DetectDiagnostics& diag = result.diagnostics;
  const std::size_t n_input = cloud.size();

  // --- Outliers, spacing -------------------------------------------------------------------
  auto t0 = Clock::now();
  if (options.progress) options.progress("spacing", 0.0);
  std::vector<Index> kept;  // working point j is input point kept[j]
  std::vector<Vec3f> pts;   // filled, with its tree and graph, by the outlier step
  std::unique_ptr<KdTree> tree_ptr;
  KnnGraph graph;
  {
    OutlierOptions oo;
    oo.graph_k = std::max<std::size_t>(16, options.boundary_k);
    oo.remove = options.remove_outliers;
    oo.neighbor_ratio = options.outlier_neighbor_ratio;
    // A detached cluster harms the field only by widening its box past max_grid_cells cells.
    if (options.remove_detached_clusters && options.cell_size <= 0)
      oo.detached_extent_spacings = float(options.max_grid_cells) * options.cell_factor;
    detail::remove_outliers_keeping_graph(cloud.positions, oo, pts, tree_ptr, graph, kept);
  }
  diag.outliers = n_input - kept.size();
  diag.points_used = kept.size();
  const std::size_t n = pts.size();
  const KdTree& tree = *tree_ptr;
  // From the graph's rows: the same figures as estimate_spacing(tree), without its 100k queries.
  const SpacingStats spacing = estimate_spacing(graph);
  result.spacing = spacing.median_kth;
  result.mean_nn = spacing.mean_nn;
  result.oriented_normals.assign(n_input, Vec3f::Zero());
  result.boundary_flags.assign(n_input, 0);
  diag.seconds_spacing = seconds_since(t0);
  if (n < 4 || !(spacing.median_kth > 0)) {
    diag.seconds_total = seconds_since(t_start);
    return result;
  }

  // Step 11's depth frame, recognised first: it narrows the field's band.
  std::optional<RangeImage> image;
  if (options.range_image_holes) image = recover_range_image(pts, graph);
  if (image) {
    diag.range_image = true;
    diag.image_size[0] = image->width;
    diag.image_size[1] = image->height;
  }

  // --- Open-fan test on every point (§4): the rims the membranes will be made of -----------
  t0 = Clock::now();
  if (options.progress) options.progress("boundary test", 0.0);
  OpenFanOptions fan_options;
  fan_options.k = options.boundary_k;
  fan_options.gap_angle_deg = options.fan_angle_deg;
  fan_options.min_centroid_shift = options.fan_centroid_shift;
  fan_options.probe_distance = options.fan_probe_spacings * spacing.median_kth;
  fan_options.probe_clearance = options.fan_probe_clearance;
  fan_options.narrow_probe_distance = options.fan_narrow_probe_spacings * spacing.median_kth;
  fan_options.narrow_probe_clearance = options.fan_narrow_probe_clearance;
  fan_options.narrow_facing_deg = options.fan_narrow_facing_deg;
  const OpenFanResult fan = open_fan_test(pts, tree, graph, {}, fan_options);
  diag.boundary_points = fan.boundary_points.size();
  // The boundary points the membranes, the fronts and a membrane hole's boundary are made of:
  // all but those flagged by the narrow-gap probe alone, whose gaps are narrower than the field
  // resolves (saddle < min_saddle_cells); on the dragon their membrane cells joined a true
  // hole's membrane to others (it then failed the coverage test), and next to a wide hole's
  // coarse rim they are the far sides of small notches, 2–3 spacings behind it
  // (rocker_arm_holes' boundary precision 0.951 → 0.918 when the boundary took them in). They
  // serve the rim-curve pass (step 9) and the border (docs/detect.md, session 6).
  std::vector<char> long_probe_boundary = fan.boundary;
  for (std::size_t i = 0; i < n; ++i)
    if (fan.narrow[i]) long_probe_boundary[i] = 0;
  // The graph's distances are needed from here on only as each point's local spacing: keep
  // that and release them (#P·k floats, 256 MB on 4 M points, held through the field and the
  // flood otherwise).
  const std::vector<float> local6 = detail::local_spacings(graph);
  std::vector<float>().swap(graph.sq_distances);
  diag.seconds_boundary = seconds_since(t0);

  // --- Sparse distance field ------------------------------------------------------------
  t0 = Clock::now();
  if (options.progress) options.progress("distance field", 0.0);
  Vec3f lo = pts[0], hi = pts[0];
  for (const Vec3f& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  float h = options.cell_size > 0 ? options.cell_size : options.cell_factor * spacing.median_kth;
  if (options.cell_size > 0) {
    // An explicit cell must resolve the scan: not finer than the grid's 2^20 cells a side, and
    // not coarser than the scan itself (the field would be one cell, and its distances, of the
    // cell's order, overflow single precision from about 1e19 on).
    const float extent = (hi - lo).maxCoeff();
    char line[200];
    if (!(extent < 1048000.f * h)) {
      std::snprintf(line, sizeof line,
                    "detect_holes: cell size %.3g is too small for the scan's extent %.3g (at "
                    "most about 1e6 cells a side)",
                    double(h), double(extent));
      throw PreconditionError(line);
    }
    if (!(h <= extent)) {
      std::snprintf(line, sizeof line,
                    "detect_holes: cell size %.3g is larger than the scan's extent %.3g", double(h),
                    double(extent));
      throw PreconditionError(line);
    }
  }
  if (options.cell_size <= 0) {
    const float capped = (hi - lo).maxCoeff() / float(options.max_grid_cells);
    // A far-away cluster (a reflection, another object) or a very wide scene coarsens the
    // field for every hole: say so rather than miss the narrow ones silently.
    if (capped > 1.1f * h) {
      char line[320];
      std::snprintf(line, sizeof line,
                    "the scan spans %.3g spacings, so the distance field's cell is %.3g times the "
                    "sampling's (at most %d cells a side): holes narrower than a few cells may be "
                    "missed; crop far-away points or pass --cell-size",
                    double((hi - lo).maxCoeff() / spacing.median_kth), double(capped / h),
                    options.max_grid_cells);
      result.warnings.emplace_back(line);
    }
    h = std::max(h, capped);
  }
  int band = options.max_band_cells;
  // A depth frame's enclosed holes are all found on its lattice (step 11), whatever their size:
  // the field need not reach the middle of its large ones (DetectOptions::frame_band_cells).
  if (image) band = std::min(band, options.frame_band_cells);
  if (std::isfinite(options.max_hole_radius) && options.max_hole_radius > 0)
    band = std::min(band, int(std::ceil(1.6f * options.max_hole_radius / h)) + 3);
  band = std::max(band, int(std::ceil(options.min_saddle_cells)) + 3);
  const SparseGrid grid(pts, h, band);
  result.cell_size = h;
  for (int a = 0; a < 3; ++a)
    diag.grid_dims[a] = grid.dims[a];
  diag.stored_blocks = grid.block_of_slot.size();
  diag.total_blocks = grid.block_count();
  diag.stored_cells = grid.cell_count();
  diag.occupied_cells = grid.occupied_count;
  diag.band_cells = band;
  const std::size_t cells = grid.cell_count();

  // Membrane cells: empty cells whose nearest sample is a boundary point and which lie near that
  // point's tangent plane, i.e. in the continuation of the surface sheet across its gap. The
  // fronts may not cross them; they are the design notes' "membrane" of a hole or a border.
  const float sin_wedge = std::sin(options.membrane_angle_deg * std::numbers::pi_v<float> / 180.0f);
  std::vector<char> membrane(cells, 0);
#pragma omp parallel for schedule(static, 4096)
  for (std::ptrdiff_t ci = 0; ci < std::ptrdiff_t(cells); ++ci) {
    const std::size_t c = std::size_t(ci);
    if (grid.occupied[c] || grid.src[c] == kNoPoint || !long_probe_boundary[grid.src[c]]) continue;
    int x, y, z;
    grid.coords(c, x, y, z);
    const Vec3f d = grid.center(x, y, z) - pts[grid.src[c]];
    const float off = std::abs(d.dot(fan.normals[grid.src[c]]));
    if (off <= std::max(0.75f * h, d.norm() * sin_wedge)) membrane[c] = 1;
  }
  diag.membrane_cells = std::size_t(std::count(membrane.begin(), membrane.end(), 1));
  diag.seconds_field = seconds_since(t0);

  // --- Active contours (§4, after Xie et al.): fronts from every maximum of the field and from
  // the far space, grown furthest-first. A bucket queue (h/8 wide) over all empty cells in
  // decreasing distance stands for the heap: a cell with no reached neighbour is a maximum and
  // launches a front; a cell reached by several fronts is a collision, kept with its distance.
  t0 = Clock::now();
  if (options.progress) options.progress("flood", 0.0);
  const detail::FloodNodes nodes{grid};
  const detail::Fronts fronts =
      detail::grow_fronts(grid, membrane, long_probe_boundary, band, options, diag);
  const std::vector<char>& reached = fronts.reached;
  const std::vector<std::uint32_t>& root = fronts.root;
  const std::vector<char>& is_outer = fronts.is_outer;
  constexpr std::uint32_t kNone = ~std::uint32_t(0);
  auto region_at = [&](const Vec3f& p) -> std::uint32_t {
    const Vec3f q = (p - grid.origin) / h;
    const int x = int(std::floor(q.x())), y = int(std::floor(q.y())), z = int(std::floor(q.z()));
    const std::uint32_t nd = nodes.node(x, y, z);
    if (nd < cells ? !reached[nd] : !options.connect_far_space) return kNone;
    return root[nd];
  };
  diag.seconds_flood = seconds_since(t0);

  // --- Orientation from the inside/outside labels ---------------------------------------
  t0 = Clock::now();
  std::vector<Vec3f> oriented(n, Vec3f::Zero());
  std::vector<char> decided(n, 0);
#pragma omp parallel for schedule(static, 4096)
  for (std::ptrdiff_t ji = 0; ji < std::ptrdiff_t(n); ++ji) {
    const std::size_t j = std::size_t(ji);
    const Vec3f& nrm = fan.normals[j];
    int vote = 0;
    for (const float t : {1.5f, 2.5f, 3.5f}) {
      const std::uint32_t plus = region_at(pts[j] + t * h * nrm);
      const std::uint32_t minus = region_at(pts[j] - t * h * nrm);
      if (plus == kNone || minus == kNone || plus == minus) continue;
      if (is_outer[plus] && !is_outer[minus]) ++vote;
      if (is_outer[minus] && !is_outer[plus]) --vote;
    }
    if (vote != 0) {
      oriented[j] = vote > 0 ? nrm : Vec3f(-nrm);
      decided[j] = 1;
    }
  }
  {
    // Points the labels do not decide (open scans, thin parts) take the sign of a decided
    // neighbour, breadth first from the decided ones in index order.
    std::vector<Index> queue;
    for (std::size_t j = 0; j < n; ++j)
      if (decided[j]) queue.push_back(Index(j));
    diag.oriented_by_labels = queue.size();
    for (std::size_t seed = 0;; ++seed) {
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const Index u = queue[head];
        for (const Index v : graph.neighbors(u)) {
          if (decided[v]) continue;
          decided[v] = 1;
          const Vec3f& nv = fan.normals[v];
          oriented[v] = nv.dot(oriented[u]) >= 0 ? nv : Vec3f(-nv);
          queue.push_back(v);
        }
      }
      while (seed < n && decided[seed])
        ++seed;
      if (seed >= n) break;
      decided[seed] = 1;
      oriented[seed] = fan.normals[seed];
      queue.assign(1, Index(seed));
    }
  }
  // A depth frame's points are what its camera, at the origin, sees: each faces it. Exact where
  // the labels, which a frame's open sheet rarely decides, and the spreading from them are not.
  if (image) face_the_camera(pts, oriented);

  // --- Membranes: holes and borders ------------------------------------------------------
  std::vector<Membrane> membranes;
  {
    // membrane[c] becomes 2 once its component is taken (no per-cell component array: 4 bytes
    // per cell, 240 MB on 4 M points).
    std::vector<std::uint32_t> stack;
    for (std::size_t c0 = 0; c0 < cells; ++c0) {
      if (membrane[c0] != 1) continue;
      Membrane m;
      membrane[c0] = 2;
      stack.assign(1, std::uint32_t(c0));
      while (!stack.empty()) {
        const std::uint32_t c = stack.back();
        stack.pop_back();
        m.rim.push_back(grid.src[c]);
        int x, y, z;
        grid.coords(c, x, y, z);
        m.saddle = std::max(m.saddle, grid.dist[c]);
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (!(dx | dy | dz)) continue;
              const std::int64_t nc = grid.cell(x + dx, y + dy, z + dz);
              if (nc < 0) {
                m.touches_far = true;
                continue;
              }
              const std::size_t u = std::size_t(nc);
              if (!std::isfinite(grid.dist[u])) m.touches_far = true;
              const bool face = (std::abs(dx) + std::abs(dy) + std::abs(dz)) == 1;
              if (membrane[u]) {
                if (membrane[u] == 1 && (face || options.membrane_26_connected)) {
                  membrane[u] = 2;
                  stack.push_back(std::uint32_t(u));
                }
              } else if (reached[u] && face) {
                m.sides.push_back(root[u]);
              }
            }
      }
      std::sort(m.rim.begin(), m.rim.end());
      m.rim.erase(std::unique(m.rim.begin(), m.rim.end()), m.rim.end());
      std::sort(m.sides.begin(), m.sides.end());
      m.sides.erase(std::unique(m.sides.begin(), m.sides.end()), m.sides.end());
      membranes.push_back(std::move(m));
    }
  }
  diag.membranes = membranes.size();

  // Candidates: membranes deep enough to be a gap the fronts could not cross (saddle ≥
  // min_saddle cells) with enough rim points. Membranes sharing rim points are one gap.
  const float min_saddle = options.min_saddle_cells * h;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < membranes.size(); ++i) {
    if (membranes[i].saddle >= min_saddle && membranes[i].rim.size() >= options.min_hole_points)
      candidates.push_back(i);
    else if (membranes[i].saddle >= min_saddle)
      ++diag.rejected_small;
    else
      ++diag.rejected_membranes;
  }
  DisjointSets groups(membranes.size());
  {
    std::vector<std::int32_t> owner(n, -1);
    for (const std::size_t i : candidates)
      for (const Index p : membranes[i].rim) {
        if (owner[p] >= 0)
          groups.unite(std::uint32_t(owner[p]), std::uint32_t(i));
        else
          owner[p] = std::int32_t(i);
      }
  }
  // Rim tolerance of §5.4: neighbouring boundary points closer than this belong to one curve.
  const float r_curve = std::max(2.5f * spacing.median_kth, 1.5f * h);
  // Boundary points this close to a rim point join it: one spacing (the next point along the
  // rim) for the border decision; `hole_rim_grow_spacings` for a hole's boundary (the border
  // decisions stay those of 1.5 spacings: 2.5 changed them on the Kinect frame).
  const float r_grow_border = 1.5f * spacing.median_kth;
  const float r_grow_hole = options.hole_rim_grow_spacings * spacing.median_kth;
  // Fraction of a rim's points whose widest open-fan gap faces `centre`.
  auto inward_fraction = [&](const std::vector<Index>& rim, const Vec3f& centre) {
    std::size_t inward = 0;
    for (const Index p : rim)
      if (fan.gap_direction[p].dot(centre - pts[p]) > 0) ++inward;
    return rim.empty() ? 0.0f : float(inward) / float(rim.size());
  };
  // A closed surface has no border (DetectOptions::closed_label_fraction).
  const bool closed =
      n > 0 && double(diag.oriented_by_labels) >= options.closed_label_fraction * double(n);
  std::vector<char> in_border(n, 0);
  std::vector<Hole> holes;
  std::vector<Neighbor> found;
  for (const std::size_t lead : candidates) {
    if (groups.find(std::uint32_t(lead)) != lead) continue;
    std::vector<Index> rim;
    float saddle = 0;
    bool far = false;
    bool two_sides = false;
    for (const std::size_t i : candidates)
      if (groups.find(std::uint32_t(i)) == lead) {
        rim.insert(rim.end(), membranes[i].rim.begin(), membranes[i].rim.end());
        saddle = std::max(saddle, membranes[i].saddle);
        far = far || membranes[i].touches_far;
        two_sides = two_sides || membranes[i].sides.size() >= 2;
      }
    // The rim's boundary points plus the boundary points within `r_grow` of them (the
    // membrane's cells need not reach every rim point's Voronoi region), then the §5.4 curve
    // separation: only curves of real size are kept, which drops isolated noise points.
    auto grown = [&](float r_grow) {
      std::vector<Index> out = rim;
      for (const Index p : rim) {
        tree.radius(pts[p], r_grow, found);
        for (const Neighbor& nb : found)
          if (long_probe_boundary[nb.index]) out.push_back(nb.index);
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      const auto curves = separate_boundary_curves(pts, out, r_curve);
      std::size_t largest = 0;
      for (const auto& cv : curves)
        largest = std::max(largest, cv.size());
      out.clear();
      for (const auto& cv : curves)
        if (cv.size() >= std::max<std::size_t>(3, largest / 10))
          out.insert(out.end(), cv.begin(), cv.end());
      std::sort(out.begin(), out.end());
      return out;
    };
    std::vector<Index> boundary = grown(r_grow_border);
    if (boundary.size() < options.min_hole_points) {
      ++diag.rejected_small;
      continue;
    }
    PlaneFit fit = fit_plane(pts, boundary);
    // A membrane that runs out of the band is a border only when its rim faces away from the
    // rim's centre, as an open scan's outer border does; a hole's rim faces its centre however
    // far its membrane runs (a large hole, or one next to a sharp edge whose tangent wedge
    // reaches into the air). A closed surface has no border at all.
    if (far && !closed && inward_fraction(boundary, fit.center) < options.min_inward_fraction) {
      ++diag.border_membranes;
      for (const Index p : boundary)
        in_border[p] = 1;
      if (!options.include_border) continue;
    } else {
      if (far) ++diag.far_holes;
      far = false;
    }
    if (!far) {
      boundary = grown(r_grow_hole);
      fit = fit_plane(pts, boundary);
    }
    const float coverage = angular_coverage(pts, boundary, fit);
    if (!far && options.require_two_sides && !two_sides) {
      ++diag.rejected_one_sided;
      continue;
    }
    if (!far && coverage < options.min_rim_coverage) {
      ++diag.rejected_coverage;
      continue;
    }
    Hole hole;
    hole.center = fit.center;
    hole.normal = fit.normal;
    double radius = 0;
    for (const Index p : boundary)
      radius += (pts[p] - fit.center).norm();
    hole.radius = float(radius / double(boundary.size()));
    const float mean_radius = hole.radius;
    if (mean_radius > options.max_hole_radius) {
      ++diag.rejected_membranes;
      continue;
    }
    // A rim encloses empty space: the gap's centre is far from every sample. A chain of
    // boundary points along a crease or an anisotropic sampling has samples at its centroid.
    // The centre is the inner rim's area centroid (the hole's centre before its lift, step 8),
    // not the mean of the points, which leans towards a rim's densely flagged side.
    float empty;
    {
      detail::InnerRim ir = inner_rim(pts, boundary, fit, fit.center);
      ir = inner_rim(pts, boundary, fit, ir.centroid);
      double r = 0;
      for (const Index p : boundary)
        r += (pts[p] - ir.centroid).norm();
      empty = std::sqrt(tree.nearest(ir.centroid).sq_distance) / float(r / double(boundary.size()));
    }
    if (!far && empty < options.min_empty_ratio) {
      ++diag.rejected_empty;
      continue;
    }
    detail::finish_hole(hole, pts, fan, oriented, boundary, fit, coverage, saddle, two_sides);
    holes.push_back(std::move(hole));
  }
  // Rim curves (§5.4 first, then classified): every EMST curve of boundary points that no
  // membrane hole claimed is a hole by itself when it goes around an empty centre and its points'
  // open fans face that centre. This finds the holes whose membranes were rejected or merged
  // into a border's (large irregular holes reaching beyond the band; an open scan's interior
  // holes whose membranes join the border's), and it tells a hole from the border by the fans:
  // a hole's rim faces inward, an open scan's outer border faces outward.
  if (options.rim_curve_holes)
    detail::add_rim_curve_holes(pts, tree, graph, local6, fan, oriented, spacing.median_kth,
                                r_curve, options, holes, in_border, diag);
  // Depth frames: the gaps of the pixel lattice, down to two pixels wide; the holes above that
  // lie behind a nearer surface dropped; the outline and the occlusions' rims as the border.
  const bool frame = image.has_value();
  if (frame)
    detail::add_image_holes(*image, pts, fan, oriented, spacing.median_nn, options, holes,
                            in_border, diag);
  // The border's membranes need not reach every point of it: complete it with the whole §5.4
  // curves (EMST cut at r_curve) of the boundary points it touches, less the holes' points (a
  // depth frame's outline is complete).
  if (!frame && std::find(in_border.begin(), in_border.end(), 1) != in_border.end()) {
    std::vector<char> in_hole(n, 0);
    for (const Hole& hole : holes)
      for (const Index p : hole.boundary)
        in_hole[p] = 1;
    for (const auto& curve : separate_boundary_curves(pts, fan.boundary_points, r_curve)) {
      bool touches = false;
      for (const Index p : curve)
        touches = touches || in_border[p];
      if (touches)
        for (const Index p : curve)
          if (!in_hole[p]) in_border[p] = 1;
    }
  }
  std::stable_sort(holes.begin(), holes.end(),
                   [](const Hole& a, const Hole& b) { return a.radius > b.radius; });
  for (std::size_t i = 0; i < holes.size(); ++i) {
    holes[i].id = int(i);
    for (Index& p : holes[i].boundary)
      p = kept[p];
    for (Index& p : holes[i].loop_order)
      p = kept[p];
  }
  result.holes = std::move(holes);
  for (std::size_t j = 0; j < n; ++j) {
    if (in_border[j]) result.border.push_back(kept[j]);
    result.oriented_normals[kept[j]] = oriented[j];
    result.boundary_flags[kept[j]] = fan.boundary[j];
  }
  diag.seconds_holes = seconds_since(t0);
  diag.seconds_total = seconds_since(t_start);
  return result;
}

}  // namespace scanmend
