#include "scanmend/detect/detect_holes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "scanmend/core/error.h"
#include "scanmend/detect/boundary_curves.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"
#include "sparse_grid.h"

namespace scanmend {
namespace {

using detail::kNoPoint;
using detail::kOutside;
using detail::kUnstored;
using detail::SparseGrid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
};

constexpr int kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// The flood's nodes: stored cells, then one node per unstored block (those are all "far"), then
// the space past the grid's bounding box.
struct FloodNodes {
  const SparseGrid& grid;
  std::uint32_t outside() const { return std::uint32_t(grid.cell_count() + grid.block_count()); }
  // Node of the cell at (x, y, z): a stored cell, its unstored block, or the outside.
  std::uint32_t node(int x, int y, int z) const {
    const std::int64_t c = grid.cell(x, y, z);
    if (c >= 0) return std::uint32_t(c);
    if (c == kOutside) return outside();
    return std::uint32_t(grid.cell_count() +
                         std::size_t(grid.block_linear(x >> 3, y >> 3, z >> 3)));
  }
};

struct PlaneFit {
  Vec3f center;
  Vec3f normal;
  Vec3f u, v;
};

PlaneFit fit_plane(std::span<const Vec3f> pts, std::span<const Index> ids) {
  Vec3d mean = Vec3d::Zero();
  for (const Index i : ids)
    mean += pts[i].cast<double>();
  mean /= double(std::max<std::size_t>(1, ids.size()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Index i : ids) {
    const Vec3d d = pts[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  PlaneFit fit;
  fit.center = mean.cast<float>();
  fit.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  fit.u = solver.eigenvectors().col(2).cast<float>().normalized();
  fit.v = fit.normal.cross(fit.u);
  return fit;
}

// Fraction of 36 angular sectors around `fit.center` in the fitted plane holding a point.
float angular_coverage(std::span<const Vec3f> pts, std::span<const Index> ids,
                       const PlaneFit& fit) {
  constexpr int sectors = 36;
  char hit[sectors] = {};
  for (const Index i : ids) {
    const Vec3f d = pts[i] - fit.center;
    const float a = std::atan2(d.dot(fit.v), d.dot(fit.u));
    const int s = int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors);
    hit[std::clamp(s, 0, sectors - 1)] = 1;
  }
  return float(std::count(hit, hit + sectors, 1)) / float(sectors);
}

// The one of 36 angular sectors holding angle `a` (radians, −π..π).
int sector_of(float a) {
  return std::clamp(int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*36), 0,
                    35);
}

// The inner rim of a boundary curve around a centre in its plane: in each of 36 angular sectors
// the point nearest the centre (the open-fan test also keeps second rows behind the rim).
struct InnerRim {
  float radius[36] = {};  // per sector; 0 where no point falls
  int filled = 0;
  Vec3f centroid = Vec3f::Zero();  // area centroid of the polygon through the inner points
};

InnerRim inner_rim(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit,
                   const Vec3f& center) {
  constexpr int sectors = 36;
  InnerRim rim;
  int best[sectors];
  std::fill(best, best + sectors, -1);
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const Vec3f d = pts[ids[j]] - center;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    const float a = std::atan2(y, x);
    const int s =
        std::clamp(int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors),
                   0, sectors - 1);
    const float rho = std::hypot(x, y);
    if (best[s] < 0 || rho < rim.radius[s]) {
      best[s] = int(j);
      rim.radius[s] = rho;
    }
  }
  std::vector<Vec3f> poly;
  for (int s = 0; s < sectors; ++s)
    if (best[s] >= 0) poly.push_back(pts[ids[std::size_t(best[s])]]);
  rim.filled = int(poly.size());
  if (poly.size() < 3) {
    rim.centroid = center;
    return rim;
  }
  // Area centroid of the polygon in the plane (a plain mean would lean towards dense sides);
  // the height above the plane is the polygon points' mean.
  double area = 0, cx = 0, cy = 0, hz = 0;
  for (std::size_t j = 0; j < poly.size(); ++j) {
    const Vec3f a = poly[j] - center, b = poly[(j + 1) % poly.size()] - center;
    const double ax = a.dot(fit.u), ay = a.dot(fit.v), bx = b.dot(fit.u), by = b.dot(fit.v);
    const double cross = ax * by - bx * ay;
    area += cross;
    cx += (ax + bx) * cross;
    cy += (ay + by) * cross;
    hz += a.dot(fit.normal);
  }
  if (std::abs(area) < 1e-20) {
    rim.centroid = center;
    return rim;
  }
  cx /= 3 * area;
  cy /= 3 * area;
  hz /= double(poly.size());
  rim.centroid = center + float(cx) * fit.u + float(cy) * fit.v + float(hz) * fit.normal;
  return rim;
}

// Height above the rim's plane of the surface missing from a hole, at `center` (in that plane):
// the paraboloid z = k ρ² continuing the rim's tangent planes across the gap. A rim point at
// distance ρ whose surface rises towards the centre with slope m implies k = m / (2ρ), i.e. a
// height m ρ / 2 at the centre; the median over the rim is robust to stray points. On a curved
// surface the rim's plane cuts the missing cap's chord, 0.25–0.45 radii from the cap itself
// (measured on the benchmark's punched holes, whose centres lie on the removed surface).
float cap_height(std::span<const Vec3f> pts, std::span<const Vec3f> normals,
                 std::span<const Index> ids, const PlaneFit& fit, const Vec3f& center) {
  std::vector<float> heights;
  heights.reserve(ids.size());
  for (const Index p : ids) {
    Vec3f ni = normals[p];
    const float up = ni.dot(fit.normal);
    if (up < 0) ni = -ni;
    Vec3f radial = center - pts[p];
    radial -= radial.dot(fit.normal) * fit.normal;
    const float rho = radial.norm();
    if (!(rho > 0)) continue;
    // dz/dρ towards the centre; steep tangents (|n_i · n| < 0.3) are capped there.
    const float slope = -ni.dot(radial / rho) / std::max(std::abs(up), 0.3f);
    heights.push_back(0.5f * slope * rho);
  }
  if (heights.empty()) return 0.0f;
  std::nth_element(heights.begin(), heights.begin() + long(heights.size() / 2), heights.end());
  return heights[heights.size() / 2];
}

// A point's local sampling spacing: the distance to its 6th neighbour (the k-th when the graph
// holds fewer), the same rank as the global spacing s6.
float local_spacing(const KnnGraph& graph, Index p) {
  const auto d2 = graph.sq_distances_of(p);
  return d2.empty() ? 0.0f : std::sqrt(d2[std::min<std::size_t>(5, d2.size() - 1)]);
}

// What a §5.4 curve of boundary points says about the gap it may bound (its plane `fit`).
struct RimCurveEvidence {
  Vec3f centre = Vec3f::Zero();  // area centroid of the inner rim
  float coverage = 0;            // angular sectors around the centre holding rim points
  float centre_gap = 0;          // distance from the centre to the nearest sample
  std::size_t interior = 0;      // samples well inside the inner rim, near its plane
  float rim_spacing = 0;         // median 6th-neighbour distance of the rim points
  float spacing_ratio = 0;       // rim_spacing ÷ that of the ordinary samples next to the rim
};

RimCurveEvidence rim_curve_evidence(std::span<const Vec3f> pts, const KdTree& tree,
                                    const KnnGraph& graph, const OpenFanResult& fan,
                                    const std::vector<Index>& rim, const PlaneFit& fit,
                                    float spacing, std::vector<Neighbor>& found) {
  RimCurveEvidence ev;
  // The centre: the area centroid of the inner rim, refined once around itself (the mean of
  // the points leans towards the rim's densely flagged side).
  InnerRim inner = inner_rim(pts, rim, fit, fit.center);
  inner = inner_rim(pts, rim, fit, inner.centroid);
  ev.centre = inner.centroid;
  PlaneFit cfit = fit;
  cfit.center = ev.centre;
  ev.coverage = angular_coverage(pts, rim, cfit);
  ev.centre_gap = std::sqrt(tree.nearest(ev.centre).sq_distance);
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<float> local, around;
  for (const Index p : rim) {
    local.push_back(local_spacing(graph, p));
    for (const Index q : graph.neighbors(p))
      if (!fan.boundary[q]) around.push_back(local_spacing(graph, q));
  }
  ev.rim_spacing = median(local);
  if (!around.empty()) ev.spacing_ratio = ev.rim_spacing / median(around);
  // Samples well inside the inner rim (1.5 rim spacings in from it), within a slab around the
  // rim's plane so that the far side of a curved or thin part, which projects inside, does not
  // count.
  float rmax = 0;
  for (const float r : inner.radius)
    rmax = std::max(rmax, r);
  tree.radius(ev.centre, rmax, found);
  for (const Neighbor& nb : found) {
    if (std::binary_search(rim.begin(), rim.end(), nb.index)) continue;
    const Vec3f d = pts[nb.index] - ev.centre;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    const float r = inner.radius[sector_of(std::atan2(y, x))];
    if (r > 0 && std::hypot(x, y) < r - 1.5f * ev.rim_spacing &&
        std::abs(d.dot(fit.normal)) < std::max(3.0f * spacing, 0.25f * r))
      ++ev.interior;
  }
  return ev;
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
                     options.max_band_cells >= 4 && options.boundary_k >= 3,
                 "detect_holes: bad options");
  HoleDetectionResult result;
  DetectDiagnostics& diag = result.diagnostics;
  const std::size_t n_input = cloud.size();

  // --- Outliers, spacing -------------------------------------------------------------------
  auto t0 = Clock::now();
  if (options.progress) options.progress("spacing", 0.0);
  std::vector<Index> kept;  // working point j is input point kept[j]
  // One kNN graph serves the outlier scores, the open-fan test and the orientation: on the
  // dragon the separate queries of the first version cost as much as the distance field.
  const std::size_t graph_k = std::max<std::size_t>(16, options.boundary_k);
  std::vector<Vec3f> pts = cloud.positions;
  auto tree_ptr = std::make_unique<KdTree>(pts);
  KnnGraph graph = build_knn_graph(*tree_ptr, graph_k);
  if (options.remove_outliers && n_input > 32 && graph.k >= 16) {
    // Statistical outlier removal (k = 16, 3 σ, as remove_statistical_outliers computes it, from
    // the shared graph). On evenly sampled surfaces σ is tiny, and the points of a hole's rim
    // (neighbours on one side only, score ~1.3× the mean) exceed mean + 3σ: they must stay. An
    // outlier must also score more than twice the mean neighbour distance.
    std::vector<float> score(n_input);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(n_input); ++t) {
      const auto d2 = graph.sq_distances_of(Index(t));
      double sum = 0;
      for (std::size_t j = 0; j < 16; ++j)
        sum += std::sqrt(double(d2[j]));
      score[std::size_t(t)] = float(sum / 16.0);
    }
    double sum = 0;  // serial, in index order: thread-count independent
    for (const float v : score)
      sum += v;
    const double mean = sum / double(n_input);
    double var = 0;
    for (const float v : score)
      var += (v - mean) * (v - mean);
    const double threshold = mean + 3.0 * std::sqrt(var / double(n_input - 1));
    // With outlier_neighbor_ratio > 0 it must also stand out from its own neighbours: the
    // samples of a sparsely tessellated region (the dragon's base, triangles 5–7× the median
    // edge) score high against the cloud but not against each other, and dropping them makes
    // point-set gaps (docs/detect.md: off by default, not a net gain on the benchmark).
    for (Index i = 0; i < n_input; ++i) {
      bool outlier = score[i] > threshold && score[i] > 2.0 * mean;
      if (outlier && options.outlier_neighbor_ratio > 0) {
        double around = 0;
        for (const Index q : graph.neighbors(i).first(16))
          around += score[q];
        outlier = score[i] > double(options.outlier_neighbor_ratio) * around / 16.0;
      }
      if (!outlier) kept.push_back(i);
    }
  } else {
    kept.resize(n_input);
    std::iota(kept.begin(), kept.end(), Index(0));
  }
  diag.outliers = n_input - kept.size();
  diag.points_used = kept.size();
  if (kept.size() < n_input) {
    // Rebuild the tree on the kept points, but keep the graph: a row none of whose neighbours
    // was dropped is the same row among the kept points (renumbered: the renumbering keeps the
    // order, so ties stay broken by index); only the rows next to an outlier are queried again.
    // On the dragon (1925 outliers) that is ~4 % of the rows instead of a second graph (1.0 s).
    for (std::size_t j = 0; j < kept.size(); ++j)
      pts[j] = cloud.positions[kept[j]];
    pts.resize(kept.size());
    tree_ptr = std::make_unique<KdTree>(pts);
    std::vector<Index> new_index(n_input, kNoPoint);
    for (std::size_t j = 0; j < kept.size(); ++j)
      new_index[kept[j]] = Index(j);
    KnnGraph renumbered;
    renumbered.k = std::min(graph.k, kept.size() > 0 ? kept.size() - 1 : 0);
    const std::size_t kk = renumbered.k;
    renumbered.indices.resize(kept.size() * kk);
    renumbered.sq_distances.resize(kept.size() * kk);
#pragma omp parallel
    {
      std::vector<Index> idx(kk + 1);
      std::vector<float> d2(kk + 1);
#pragma omp for schedule(dynamic, 1024)
      for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(kept.size()); ++t) {
        const std::size_t j = std::size_t(t);
        Index* out_i = renumbered.indices.data() + j * kk;
        float* out_d = renumbered.sq_distances.data() + j * kk;
        const auto row = graph.neighbors(kept[j]);
        const auto row_d = graph.sq_distances_of(kept[j]);
        bool intact = kk == graph.k;
        for (std::size_t m = 0; m < kk && intact; ++m)
          intact = new_index[row[m]] != kNoPoint;
        if (intact) {
          for (std::size_t m = 0; m < kk; ++m) {
            out_i[m] = new_index[row[m]];
            out_d[m] = row_d[m];
          }
          continue;
        }
        // As build_knn_graph does: k + 1 results, the point itself left out.
        const std::size_t found = tree_ptr->knn(pts[j], kk + 1, idx.data(), d2.data());
        std::size_t m = 0;
        for (std::size_t q = 0; q < found && m < kk; ++q) {
          if (idx[q] == Index(j)) continue;
          out_i[m] = idx[q];
          out_d[m] = d2[q];
          ++m;
        }
        for (; m < kk; ++m) {
          out_i[m] = out_i[m > 0 ? m - 1 : 0];
          out_d[m] = out_d[m > 0 ? m - 1 : 0];
        }
      }
    }
    graph = std::move(renumbered);
  }
  const std::size_t n = pts.size();
  const KdTree& tree = *tree_ptr;
  const SpacingStats spacing = estimate_spacing(tree);
  result.spacing = spacing.median_kth;
  result.mean_nn = spacing.mean_nn;
  result.oriented_normals.assign(n_input, Vec3f::Zero());
  result.boundary_flags.assign(n_input, 0);
  diag.seconds_spacing = seconds_since(t0);
  if (n < 4 || !(spacing.median_kth > 0)) {
    diag.seconds_total = seconds_since(t_start);
    return result;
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
  const OpenFanResult fan = open_fan_test(pts, tree, graph, {}, fan_options);
  diag.boundary_points = fan.boundary_points.size();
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
  if (options.cell_size <= 0) h = std::max(h, (hi - lo).maxCoeff() / float(options.max_grid_cells));
  int band = options.max_band_cells;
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
    if (grid.occupied[c] || grid.src[c] == kNoPoint || !fan.boundary[grid.src[c]]) continue;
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
  const FloodNodes nodes{grid};
  UnionFind uf(std::size_t(nodes.outside()) + 1);
  std::vector<char> reached(cells, 0);
  // Far space: unstored blocks, cells beyond the band, and the outside are one plateau at +inf.
  if (options.connect_far_space) {
    const std::int64_t bx = grid.bdims[0], by = grid.bdims[1], bz = grid.bdims[2];
    for (std::int64_t b = 0; b < std::int64_t(grid.block_count()); ++b) {
      if (grid.slot_of_block[std::size_t(b)] >= 0) continue;
      const std::int64_t x = b % bx, y = b / bx % by, z = b / (bx * by);
      const std::uint32_t me = std::uint32_t(cells + std::size_t(b));
      if (x == 0 || y == 0 || z == 0 || x == bx - 1 || y == by - 1 || z == bz - 1)
        uf.unite(me, nodes.outside());
      const std::int64_t next[3] = {b + 1, b + bx, b + bx * by};
      const bool ok[3] = {x + 1 < bx, y + 1 < by, z + 1 < bz};
      for (int a = 0; a < 3; ++a)
        if (ok[a] && grid.slot_of_block[std::size_t(next[a])] < 0)
          uf.unite(me, std::uint32_t(cells + std::size_t(next[a])));
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (grid.occupied[c] || membrane[c] || std::isfinite(grid.dist[c])) continue;
      reached[c] = 1;
      int x, y, z;
      grid.coords(c, x, y, z);
      for (const auto& f : kFace) {
        const std::uint32_t nb = nodes.node(x + f[0], y + f[1], z + f[2]);
        if (nb < cells && (grid.occupied[nb] || membrane[nb] || std::isfinite(grid.dist[nb])))
          continue;
        uf.unite(std::uint32_t(c), nb);
      }
    }
  }
  const float quantum = h / 8.0f;
  const std::size_t nbuckets = std::size_t(float(band) * 8.0f) + 2;
  std::vector<std::vector<std::uint32_t>> order(nbuckets);
  for (std::size_t c = 0; c < cells; ++c)
    if (!grid.occupied[c] && !membrane[c] && std::isfinite(grid.dist[c]))
      order[std::min(nbuckets - 1, std::size_t(grid.dist[c] / quantum))].push_back(
          std::uint32_t(c));
  {
    std::vector<std::uint32_t> roots;
    for (std::size_t b = nbuckets; b-- > 0;) {
      for (const std::uint32_t c : order[b]) {
        int x, y, z;
        grid.coords(c, x, y, z);
        roots.clear();
        for (const auto& f : kFace) {
          const std::int64_t fast = grid.neighbor(c, x, y, z, f[0], f[1], f[2]);
          const std::uint32_t nb =
              fast >= 0 ? std::uint32_t(fast) : nodes.node(x + f[0], y + f[1], z + f[2]);
          if (nb < cells ? !reached[nb] : !options.connect_far_space) continue;
          roots.push_back(uf.find(nb));
        }
        reached[c] = 1;
        std::sort(roots.begin(), roots.end());
        roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
        if (roots.empty()) {
          ++diag.maxima;
          continue;
        }
        if (roots.size() == 1) {
          uf.unite(c, roots[0]);
          continue;
        }
        // Collision. Fronts meeting at d ≥ min_saddle away from any rim pass through a neck (or
        // a concavity, or a handle's opening) and merge; below that they met through the
        // sampling itself, and at a rim they met through a hole: neither merges.
        const bool deep = grid.dist[c] >= options.min_saddle_cells * h;
        if (deep && !fan.boundary[grid.src[c]]) {
          ++diag.passages;
          for (const std::uint32_t r : roots)
            uf.unite(c, r);
        } else {
          if (!deep) ++diag.leaks;
          uf.unite(c, roots[0]);
        }
      }
      std::vector<std::uint32_t>().swap(order[b]);
    }
  }
  if (options.connect_far_space) {
    // Count the far plateau's separate parts as fronts too.
    std::vector<std::uint32_t> far_roots;
    for (std::size_t b = 0; b < grid.block_count(); ++b)
      if (grid.slot_of_block[b] < 0) far_roots.push_back(uf.find(std::uint32_t(cells + b)));
    far_roots.push_back(uf.find(nodes.outside()));
    std::sort(far_roots.begin(), far_roots.end());
    diag.maxima += std::size_t(std::unique(far_roots.begin(), far_roots.end()) - far_roots.begin());
  }
  // Flatten so that later parallel reads need no path compression.
  std::vector<std::uint32_t> root(uf.parent.size());
  for (std::size_t i = 0; i < root.size(); ++i)
    root[i] = uf.find(std::uint32_t(i));
  // The outside: the far plateau when it takes part, else every region reaching the grid's
  // bounding box (its 3-cell margin lies in the band).
  std::vector<char> is_outer(root.size(), 0);
  is_outer[root[nodes.outside()]] = 1;
  if (!options.connect_far_space)
    for (std::size_t c = 0; c < cells; ++c) {
      if (!reached[c]) continue;
      int x, y, z;
      grid.coords(c, x, y, z);
      if (x == 0 || y == 0 || z == 0 || x == grid.dims[0] - 1 || y == grid.dims[1] - 1 ||
          z == grid.dims[2] - 1)
        is_outer[root[c]] = 1;
    }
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

  // --- Membranes: holes and borders ------------------------------------------------------
  std::vector<Membrane> membranes;
  {
    std::vector<std::int32_t> comp(cells, -1);
    std::vector<std::uint32_t> stack;
    for (std::size_t c0 = 0; c0 < cells; ++c0) {
      if (!membrane[c0] || comp[c0] >= 0) continue;
      const std::int32_t id = std::int32_t(membranes.size());
      Membrane m;
      comp[c0] = id;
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
                if (comp[u] < 0 && (face || options.membrane_26_connected)) {
                  comp[u] = id;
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
  UnionFind groups(membranes.size());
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
  // Boundary points this close to a rim point join it (one spacing: the next point along the rim).
  const float r_grow = 1.5f * spacing.median_kth;
  // The hole record of an accepted rim: orientation, loop, area, confidence, centre, radius.
  auto finish_hole = [&](Hole& hole, const std::vector<Index>& boundary, const PlaneFit& fit,
                         float coverage, float saddle, bool two_sides) {
    double parallel = 0;
    Vec3f mean_normal = Vec3f::Zero();
    for (const Index p : boundary) {
      parallel += std::abs(fan.normals[p].dot(fit.normal));
      mean_normal += oriented[p];
    }
    if (mean_normal.dot(hole.normal) < 0) hole.normal = -hole.normal;
    const LoopOrder loop = order_boundary_loop(pts, boundary);
    hole.closed = loop.closed;
    // Area enclosed by the inner rim: the polygon through the point nearest the centre in each
    // of 36 angular sectors (the loop itself zig-zags between the rim's rows).
    {
      constexpr int sectors = 36;
      std::vector<int> inner(sectors, -1);
      std::vector<float> inner_d(sectors, 0.0f);
      for (std::size_t j = 0; j < boundary.size(); ++j) {
        const Vec3f d = pts[boundary[j]] - fit.center;
        const float a = std::atan2(d.dot(fit.v), d.dot(fit.u));
        const int sct = std::clamp(
            int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors), 0,
            sectors - 1);
        const float dn = d.norm();
        if (inner[std::size_t(sct)] < 0 || dn < inner_d[std::size_t(sct)]) {
          inner[std::size_t(sct)] = int(j);
          inner_d[std::size_t(sct)] = dn;
        }
      }
      std::vector<Vec3f> poly;
      for (const int j : inner)
        if (j >= 0) poly.push_back(pts[boundary[std::size_t(j)]] - fit.center);
      Vec3f area = Vec3f::Zero();
      for (std::size_t j = 0; j < poly.size(); ++j)
        area += 0.5f * poly[j].cross(poly[(j + 1) % poly.size()]);
      hole.area = area.norm();
    }
    hole.saddle_distance = saddle;
    hole.confidence =
        coverage * float(parallel / double(boundary.size())) * (two_sides ? 1.0f : 0.75f);
    hole.boundary = boundary;  // working indices; mapped to the input's at the end
    hole.loop_order = loop.order;
    // The hole's centre: the area centroid of its inner rim (refined once around itself). The
    // saddle, where the fronts stopped furthest from the samples, is the paper's centre, but on
    // a lattice of cells 1.5 spacings wide it lands up to half a cell off, which on holes of 3–5
    // cells is 0.4–0.5 of their radius (measured: one armadillo hole missed at 0.53).
    {
      InnerRim ir = inner_rim(pts, boundary, fit, hole.center);
      ir = inner_rim(pts, boundary, fit, ir.centroid);
      hole.center =
          ir.centroid + cap_height(pts, fan.normals, boundary, fit, ir.centroid) * fit.normal;
    }
    // The radius is the gap's inner radius: the 10th percentile of the boundary's distances to
    // the centre (the open-fan test also keeps a second row of points behind the rim).
    {
      std::vector<float> dists;
      for (const Index p : boundary)
        dists.push_back((pts[p] - hole.center).norm());
      std::nth_element(dists.begin(), dists.begin() + long(dists.size() / 10), dists.end());
      hole.radius = dists[dists.size() / 10];
    }
  };
  // Fraction of a rim's points whose widest open-fan gap faces `centre`.
  auto inward_fraction = [&](const std::vector<Index>& rim, const Vec3f& centre) {
    std::size_t inward = 0;
    for (const Index p : rim)
      if (fan.gap_direction[p].dot(centre - pts[p]) > 0) ++inward;
    return rim.empty() ? 0.0f : float(inward) / float(rim.size());
  };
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
    // The rim's boundary points plus the boundary points next to them (the membrane's cells
    // need not reach every rim point's Voronoi region), then the §5.4 curve separation: only
    // curves of real size are kept, which drops isolated noise points.
    std::vector<Index> boundary = rim;
    for (const Index p : rim) {
      tree.radius(pts[p], r_grow, found);
      for (const Neighbor& nb : found)
        if (fan.boundary[nb.index]) boundary.push_back(nb.index);
    }
    std::sort(boundary.begin(), boundary.end());
    boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
    auto curves = separate_boundary_curves(pts, boundary, r_curve);
    std::size_t largest = 0;
    for (const auto& cv : curves)
      largest = std::max(largest, cv.size());
    boundary.clear();
    for (const auto& cv : curves)
      if (cv.size() >= std::max<std::size_t>(3, largest / 10))
        boundary.insert(boundary.end(), cv.begin(), cv.end());
    std::sort(boundary.begin(), boundary.end());
    if (boundary.size() < options.min_hole_points) {
      ++diag.rejected_small;
      continue;
    }
    const PlaneFit fit = fit_plane(pts, boundary);
    // A membrane that runs out of the band is a border only when its rim faces away from the
    // rim's centre, as an open scan's outer border does; a hole's rim faces its centre however
    // far its membrane runs (a large hole, or one next to a sharp edge whose tangent wedge
    // reaches into the air). A closed surface has no border at all.
    if (far && inward_fraction(boundary, fit.center) < options.min_inward_fraction) {
      ++diag.border_membranes;
      for (const Index p : boundary)
        in_border[p] = 1;
      if (!options.include_border) continue;
    } else {
      far = false;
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
    const float empty = std::sqrt(tree.nearest(fit.center).sq_distance) / mean_radius;
    if (!far && empty < options.min_empty_ratio) {
      ++diag.rejected_empty;
      continue;
    }
    finish_hole(hole, boundary, fit, coverage, saddle, two_sides);
    holes.push_back(std::move(hole));
  }
  // Rim curves (§5.4 first, then classified): every EMST curve of boundary points that no
  // membrane hole claimed is a hole by itself when it goes around an empty centre and its points'
  // open fans face that centre. This finds the holes whose membranes were rejected or merged
  // into a border's (large irregular holes reaching beyond the band; an open scan's interior
  // holes whose membranes join the border's), and it tells a hole from the border by the fans:
  // a hole's rim faces inward, an open scan's outer border faces outward.
  if (options.rim_curve_holes) {
    std::vector<char> in_hole(n, 0);
    for (const Hole& hole : holes)
      for (const Index p : hole.boundary)
        in_hole[p] = 1;
    // The §5.4 tolerance follows the local sampling (curve_link_spacings × a point's
    // 6th-neighbour distance, at least the global r): the punched holes of the rocker arm lie
    // in its coarsely tessellated parts, where one rim's points are several global spacings
    // apart and the global r breaks the rim into pieces of 8–10 points.
    std::vector<float> link(fan.boundary_points.size());
    for (std::size_t j = 0; j < link.size(); ++j)
      link[j] = options.curve_link_spacings * local_spacing(graph, fan.boundary_points[j]);
    for (const auto& curve : separate_boundary_curves(pts, fan.boundary_points, r_curve, link)) {
      if (curve.size() < options.min_hole_points) continue;
      std::size_t claimed = 0;
      for (const Index p : curve)
        claimed += in_hole[p] ? 1 : 0;
      if (2 * claimed >= curve.size()) continue;
      std::vector<Index> boundary;
      for (const Index p : curve)
        if (!in_hole[p]) boundary.push_back(p);
      if (boundary.size() < options.min_hole_points) continue;
      const PlaneFit fit = fit_plane(pts, boundary);
      double radius = 0;
      double parallel = 0;
      std::size_t inward = 0;
      for (const Index p : boundary) {
        const Vec3f to_center = fit.center - pts[p];
        radius += to_center.norm();
        parallel += std::abs(fan.normals[p].dot(fit.normal));
        if (fan.gap_direction[p].dot(to_center) > 0) ++inward;
      }
      parallel /= double(boundary.size());
      const float mean_radius = float(radius / double(boundary.size()));
      if (!(mean_radius > 0) || mean_radius > options.max_hole_radius) continue;
      const RimCurveEvidence ev =
          rim_curve_evidence(pts, tree, graph, fan, boundary, fit, spacing.median_kth, found);
      // The tests, each a property of a gap in one sheet of the surface:
      // - its rim's open fans face the centre (an open scan's outer border faces away);
      // - its rim lies in the sheet (tangent planes agree with the curve's plane; a ring of
      //   false boundary points around a limb or a crease around a tube has them across);
      // - the rim goes around (angular sectors covered);
      // - it is empty: the centre is far from every sample and nothing lies well inside;
      // - it is wide for the sampling there: radius ≥ min_gap_spacings rim spacings (rings of
      //   9–11 flagged points around locally sparse spots of bunny_closed are 1.3–1.8 wide,
      //   the punched holes ≥ 2.26);
      // - its rim is sampled like the surface next to it (the vertex-poor bottom cap of
      //   bunny_closed, a density fall-off, has sparser rim points: ratio 1.7–2.5 vs 1.2–1.5).
      const bool accept = double(inward) >= options.min_inward_fraction * double(boundary.size()) &&
                          parallel >= options.min_rim_parallel &&
                          ev.coverage >= options.min_rim_coverage &&
                          ev.centre_gap >= options.min_curve_empty_ratio * mean_radius &&
                          ev.interior <= options.max_interior_samples &&
                          mean_radius >= options.min_gap_spacings * ev.rim_spacing &&
                          ev.spacing_ratio <= options.max_rim_spacing_ratio;
      if (!accept) {
        ++diag.rejected_curves;
        continue;
      }
      PlaneFit cfit = fit;
      cfit.center = ev.centre;
      Hole hole;
      hole.center = ev.centre;
      hole.normal = fit.normal;
      hole.radius = mean_radius;
      // No saddle from the fronts: the centre's distance to the samples is the field's value.
      finish_hole(hole, boundary, cfit, ev.coverage, ev.centre_gap, false);
      for (const Index p : boundary) {
        in_hole[p] = 1;
        in_border[p] = 0;
      }
      holes.push_back(std::move(hole));
      ++diag.curve_holes;
    }
  }
  // The border's membranes need not reach every point of it: complete it with the whole §5.4
  // curves (EMST cut at r_curve) of the boundary points it touches, less the holes' points.
  if (std::find(in_border.begin(), in_border.end(), 1) != in_border.end()) {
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
