#include "scanmend/select/rank_candidates.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <ranges>
#include <unordered_map>

#include <Eigen/Geometry>

#include "scanmend/core/error.h"
#include "scanmend/select/coarse_cloud.h"
#include "scanmend/select/region_grow.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend {
namespace {

constexpr int kRotations = 24;
constexpr double kStep = 2 * std::numbers::pi / kRotations;

int sector_of(float x, float y) {
  double phi = std::atan2(double(y), double(x));
  if (phi < 0) phi += 2 * std::numbers::pi;
  return std::min(kRotations - 1, int(phi / kStep));
}

// The hole region in its frame as a star-shaped polar profile: per 15° sector, the smallest
// in-plane distance of a rim point (a detector's rim may be a band several points deep; its
// innermost points mark the edge of the void). Sectors without rim points are interpolated around
// the circle.
std::array<float, kRotations> hole_profile(std::span<const Vec3f> positions, const HoleRegion& hole,
                                           const LocalFrame& frame) {
  std::array<float, kRotations> rho;
  rho.fill(-1.f);
  for (Index b : hole.boundary) {
    const Vec3f l = frame.to_local(positions[b]);
    const int s = sector_of(l.x(), l.y());
    const float d = std::hypot(l.x(), l.y());
    rho[s] = rho[s] < 0 ? d : std::min(rho[s], d);
  }
  std::vector<int> known;
  for (int s = 0; s < kRotations; ++s)
    if (rho[s] >= 0) known.push_back(s);
  if (known.empty()) {
    rho.fill(hole.radius);
    return rho;
  }
  std::array<float, kRotations> out = rho;
  for (int s = 0; s < kRotations; ++s) {
    if (rho[s] >= 0) continue;
    int prev = s, next = s, dp = 0, dn = 0;
    while (rho[prev] < 0)
      prev = (prev + kRotations - 1) % kRotations, ++dp;
    while (rho[next] < 0)
      next = (next + 1) % kRotations, ++dn;
    out[s] = (rho[prev] * dn + rho[next] * dp) / float(dp + dn);
  }
  return out;
}

// Per-rotation whole-patch statistics of κ1, κ2, R, G, B over the candidate points that fall
// outside the hole region once rotated by i × 15°.
struct RotatedStats {
  std::array<std::array<float, 15>, kRotations> geometry_color{};  // f1..f6 then g1..g9
  std::array<std::size_t, kRotations> count{};
};

struct SectorItem {
  float rho;
  std::array<float, 5> v;  // κ1, κ2, R, G, B
};

struct Evaluated {
  bool ok = false;
  int reject = 0;  // 1 excluded, 2 sparse, 3 fold
  LocalFrame frame;
  std::size_t points = 0;
  // Only for the centres that pass (often a minority: the Kinect frame's small holes keep 25 k
  // of 86 k), so that the ranking's memory follows the evaluated patches.
  std::unique_ptr<RotatedStats> stats;
};

// The cloud as the candidate patches read it, renumbered in the kd-tree's leaf order so that a
// patch's points lie nearly contiguous in memory (the patches of one ranking visit ~70 M points
// on the dragon; in the scan's own order each visit was a cache miss). The same points are
// visited in the same order and summed in it, so every figure is the original's; indices
// outside the patches (centres) stay the cloud's.
struct PatchCloud {
  BallGraph graph;  // graph.positions, renumbered
  std::vector<Vec3f> normals, colors;
  std::vector<float> k1, k2;
  std::vector<std::uint8_t> excluded;

  std::span<const Vec3f> positions() const { return graph.positions; }
};

PatchCloud make_patch_cloud(const PointCloud& cloud, const SelectContext& ctx) {
  PatchCloud p;
  p.graph = make_ball_graph(*ctx.graph, cloud.positions, ctx.tree->leaf_order());
  const std::vector<Index>& from = p.graph.original;
  auto gather = [&](auto src, auto& dst) {
    if (src.empty()) return;
    dst.resize(from.size());
    for (std::size_t j = 0; j < from.size(); ++j)
      dst[j] = src[from[j]];
  };
  gather(std::span<const Vec3f>(cloud.normals), p.normals);
  gather(std::span<const Vec3f>(cloud.colors), p.colors);
  gather(ctx.k1, p.k1);
  gather(ctx.k2, p.k2);
  gather(ctx.excluded, p.excluded);
  return p;
}

// One thread's buffers for building candidate patches.
struct PatchScratch {
  explicit PatchScratch(std::size_t n) : grower(n) {}
  RegionGrower grower;
  std::vector<Index> ball, disc, annulus;
  std::vector<Eigen::Vector2f> xy;  // the disc's in-plane coordinates
};

// The graph-connected points within `radius` of the centre point (a cloud index), in
// breadth-first order from it (a fixed order: sums over them do not depend on which thread grew
// them), as PatchCloud indices.
void grow_ball(const PatchCloud& pc, const PointCloud& cloud, RegionGrower& grower, Index center,
               float radius, std::vector<Index>& out) {
  out.clear();
  grower.grow_ball(pc.graph, pc.graph.renumbered[center], cloud.positions[center], radius, out);
}

// The compared disc: the points of `ball` within `radius` of the frame's origin in the plane and
// within `radius` of it in height (a cylinder, so that relief does not thin the outer rings as a
// 3-D ball would). `xy`, when given, receives the kept points' in-plane coordinates.
void keep_disc(std::span<const Vec3f> pos, const LocalFrame& f, float radius,
               std::span<const Index> ball, std::vector<Index>& out,
               std::vector<Eigen::Vector2f>* xy = nullptr) {
  out.clear();
  if (xy) xy->clear();
  for (Index i : ball) {
    const Vec3f l = f.to_local(pos[i]);
    if (l.x() * l.x() + l.y() * l.y() <= radius * radius && std::abs(l.z()) <= radius) {
      out.push_back(i);
      if (xy) xy->emplace_back(l.x(), l.y());
    }
  }
}

}  // namespace

Vec3f candidate_to_hole(const Vec3f& local, int rotation, bool mirrored) {
  const double t = double(((rotation % 24) + 24) % 24) * kStep;
  const double x = local.x(), y = mirrored ? -local.y() : local.y();
  return {float(std::cos(t) * x - std::sin(t) * y), float(std::sin(t) * x + std::cos(t) * y),
          local.z()};
}

Eigen::Matrix4f candidate_transform(const Candidate& candidate, const LocalFrame& hole_frame) {
  Eigen::Matrix3f from, to, d;
  from << candidate.frame.u, candidate.frame.v, candidate.frame.w;  // columns: local → world
  to << hole_frame.u, hole_frame.v, hole_frame.w;
  for (int c = 0; c < 3; ++c)
    d.col(c) = candidate_to_hole(Vec3f::Unit(c), candidate.rotation, candidate.mirrored);
  const Eigen::Matrix3f r = to * d * from.transpose();
  Eigen::Matrix4f t = Eigen::Matrix4f::Identity();
  t.topLeftCorner<3, 3>() = r;
  t.topRightCorner<3, 1>() = hole_frame.origin - r * candidate.frame.origin;
  return t;
}

namespace {

CandidateRanking rank_on(const PointCloud& cloud, const SelectContext& ctx, const HoleRegion& hole,
                         const CandidateOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = cloud.size();
  SCANMEND_CHECK(cloud.has_normals(), "rank_candidates needs normals");
  SCANMEND_CHECK(ctx.tree && ctx.tree->size() == n, "rank_candidates needs a kd-tree of the cloud");
  SCANMEND_CHECK(ctx.graph && ctx.graph->size() == n && ctx.graph->k >= 3,
                 "rank_candidates needs the cloud's kNN graph");
  SCANMEND_CHECK(ctx.k1.size() == ctx.k2.size() && (ctx.k1.empty() || ctx.k1.size() == n),
                 "curvatures must be empty or one per point");
  SCANMEND_CHECK(ctx.excluded.empty() || ctx.excluded.size() == n,
                 "exclusion mask must be empty or one per point");
  SCANMEND_CHECK(hole.radius > 0, "hole radius must be positive");
  const auto report = [&](double f) {
    if (options.progress) options.progress("select candidates", f);
  };
  report(0);
  const std::span<const Vec3f> pos = cloud.positions;
  const std::span<const Vec3f> colors = cloud.colors;
  const bool has_color = cloud.has_colors();
  CandidateRanking out;
  out.spacing = ctx.spacing > 0 ? ctx.spacing : estimate_spacing(*ctx.tree).median_kth;
  const float r = hole.radius;
  const float big_r = options.context_factor * r;
  out.context_radius = big_r;
  // Patches are grown as graph-connected balls a little larger than R, then cut to the cylinder
  // of radius R over their fitted plane.
  const float grow_r = 1.25f * big_r;

  // The hole's context: its own sheet within R of the centre, grown from the rim.
  const Vec3f hn = hole.normal.normalized();
  auto on_hole_sheet = [&](Index i) {
    const Vec3f d = pos[i] - hole.center;
    return d.squaredNorm() <= grow_r * grow_r && std::abs(d.dot(hn)) <= 0.5f * grow_r;
  };
  std::vector<Index> seeds = hole.boundary;
  if (seeds.empty()) {
    std::vector<Neighbor> nb;
    ctx.tree->radius(hole.center, grow_r, nb);
    for (const Neighbor& q : nb)
      seeds.push_back(q.index);
  }
  RegionGrower grower(n);
  std::vector<Index> ball, context;
  grower.grow(*ctx.graph, seeds, on_hole_sheet, ball);
  std::sort(ball.begin(), ball.end());  // order-independent sums
  if (ball.size() >= 10) {
    Vec3f up = mean_normal(cloud.normals, ball);
    if (up.squaredNorm() == 0) up = hn;
    const LocalFrame first = recenter_frame(fit_local_frame(pos, ball, up), hole.center);
    keep_disc(pos, first, big_r, ball, context);
    if (context.size() >= 10)
      out.hole_frame = recenter_frame(fit_local_frame(pos, context, up), hole.center);
  }
  out.hole_context_points = context.size();
  if (context.size() < 10) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  const LocalFrame& hf = out.hole_frame;
  const std::array<float, kRotations> profile = hole_profile(pos, hole, hf);
  out.hole_signature = compute_patch_signature(ctx.k1, ctx.k2, colors, context);
  const float min_profile = *std::min_element(profile.begin(), profile.end());
  double hole_area = 0;
  for (float p : profile)
    hole_area += 0.5 * double(std::min(p, big_r)) * std::min(p, big_r) * kStep;
  const double context_area = std::max(1e-12, std::numbers::pi * big_r * big_r - hole_area);
  const double density = double(context.size()) / context_area;
  const double expected = density * std::numbers::pi * big_r * big_r;

  PolarDescriptorOptions dopt;
  dopt.rings = options.rings;
  dopt.inner_radius = std::clamp(0.9f * min_profile, 0.f, 0.9f * big_r);
  dopt.outer_radius = big_r;
  dopt.min_weight = options.compare.min_weight;
  const PolarDescriptor hole_desc =
      compute_polar_descriptor(pos, ctx.k1, ctx.k2, colors, context, hf, dopt);
  PolarCompareOptions copt = options.compare;
  copt.height_floor = std::max(copt.height_floor, 0.02f * out.spacing);
  const PolarReference hole_ref = prepare_polar_reference(hole_desc, copt);

  // Candidate centres: a voxel cover at cover_factor × r; in each voxel the eligible point
  // nearest the voxel's centre (ties by index), far enough from the hole. On a surface many
  // times the hole's size the cover is made coarser until at most max_centers remain: the cost
  // of the cover is centres × patch points, and a small hole on a large scan had hundreds of
  // thousands of centres (docs/select.md, "Small holes on large scans"); the refinement below
  // then searches each coarse cell at the fine cover's pitch first.
  const float fine_cell = std::max(1e-12f, options.cover_factor * r);
  const Eigen::AlignedBox3f box = bounding_box(cloud);
  const float min_dist = options.min_center_distance * big_r;
  auto eligible = [&](Index i) {
    return (ctx.excluded.empty() || !ctx.excluded[i]) &&
           (pos[i] - hole.center).squaredNorm() >= min_dist * min_dist;
  };
  // One point per voxel of side `c` among `points` (eligible ones), increasing.
  auto voxel_cover = [&](float c, auto&& points) {
    struct Best {
      float d2;
      Index i;
    };
    std::unordered_map<std::uint64_t, Best> voxels;
    for (Index i : points) {
      if (!eligible(i)) continue;
      const Eigen::Array3f g = (pos[i] - box.min()).array() / c;
      const Eigen::Array3i gi = g.floor().cast<int>();
      const std::uint64_t key =
          (std::uint64_t(gi.x()) << 42) ^ (std::uint64_t(gi.y()) << 21) ^ std::uint64_t(gi.z());
      const float d2 = (g - gi.cast<float>() - 0.5f).matrix().squaredNorm();
      auto [it, inserted] = voxels.try_emplace(key, Best{d2, i});
      if (!inserted && d2 < it->second.d2) it->second = {d2, i};
    }
    std::vector<Index> kept;
    kept.reserve(voxels.size());
    for (const auto& kv : voxels)
      kept.push_back(kv.second.i);
    std::sort(kept.begin(), kept.end());
    return kept;
  };
  const auto all_points = std::views::iota(Index(0), Index(n));
  float cell = fine_cell;
  std::vector<Index> centers = voxel_cover(cell, all_points);
  while (options.max_centers > 0 && centers.size() > options.max_centers) {
    cell *= 1.05f * float(std::sqrt(double(centers.size()) / double(options.max_centers)));
    centers = voxel_cover(cell, all_points);
  }
  out.centers = centers.size();
  report(0.1);

  const PatchCloud pc = make_patch_cloud(cloud, ctx);
  const std::span<const Vec3f> ppos = pc.positions();

  // A candidate patch at centre c: the graph-connected ball, its frame, the disc; rejected when
  // it holds an excluded point, is sparse (border, thin part, an undetected hole) or folds.
  // Ball and disc are PatchCloud indices.
  auto build_patch = [&](Index c, PatchScratch& sc, LocalFrame& f) -> int {
    std::vector<Index>&ball = sc.ball, &disc = sc.disc, &annulus = sc.annulus;
    std::vector<Eigen::Vector2f>& xy = sc.xy;
    grow_ball(pc, cloud, sc.grower, c, grow_r, ball);
    if (ball.size() < 10) return 2;
    Vec3f nrm;
    f = recenter_frame(fit_local_frame(ppos, pc.normals, ball, nrm), pos[c]);
    keep_disc(ppos, f, big_r, ball, disc, &xy);
    if (!pc.excluded.empty())
      for (Index i : disc)
        if (pc.excluded[i]) return 1;
    if (double(disc.size()) < options.min_fill_fraction * expected || disc.size() < 10) return 2;
    // Refit on the annulus outside the hole-sized disc, like the hole's frame.
    annulus.clear();
    for (std::size_t j = 0; j < disc.size(); ++j)
      if (std::hypot(xy[j].x(), xy[j].y()) > min_profile) annulus.push_back(disc[j]);
    if (annulus.size() >= 10) f = recenter_frame(fit_local_frame(ppos, annulus, nrm), pos[c]);
    float min_dot = 1;
    for (Index i : disc)
      min_dot = std::min(min_dot, pc.normals[i].dot(f.w));
    if (f.rms_height / big_r > options.max_relative_rms_height || min_dot < options.min_normal_dot)
      return 3;
    return 0;
  };

  // Evaluate each centre: its disc, fold test, per-rotation signatures.
  std::vector<Evaluated> eval(centers.size());
#pragma omp parallel
  {
    PatchScratch sc(n);
    const std::vector<Index>& disc = sc.disc;
    std::array<std::vector<SectorItem>, kRotations> by_sector;
    std::vector<double> psum;
    std::vector<float> pmax, pmin;
    RotatedStats stats;
#pragma omp for schedule(dynamic, 8)
    for (std::ptrdiff_t ci = 0; ci < std::ptrdiff_t(centers.size()); ++ci) {
      Evaluated& e = eval[ci];
      stats = RotatedStats{};
      LocalFrame f;
      e.reject = build_patch(centers[ci], sc, f);
      e.points = disc.size();
      if (e.reject) continue;
      e.frame = f;
      // Stats per rotation: a point in candidate sector s lands in hole sector s + i and counts
      // when it lies beyond the hole's profile there. Per sector, the points sorted by radius
      // (descending) and prefix statistics give each rotation's share by one binary search.
      std::array<std::array<double, 5>, kRotations> sum{};
      std::array<std::array<float, 5>, kRotations> mx, mn;
      for (auto& a : mx)
        a.fill(-std::numeric_limits<float>::max());
      for (auto& a : mn)
        a.fill(std::numeric_limits<float>::max());
      for (auto& sec : by_sector)
        sec.clear();
      for (Index i : disc) {
        const Vec3f l = f.to_local(ppos[i]);
        SectorItem item;
        item.rho = std::hypot(l.x(), l.y());
        item.v = {pc.k1.empty() ? 0.f : pc.k1[i], pc.k2.empty() ? 0.f : pc.k2[i], 0, 0, 0};
        if (has_color)
          item.v[2] = pc.colors[i][0], item.v[3] = pc.colors[i][1], item.v[4] = pc.colors[i][2];
        by_sector[sector_of(l.x(), l.y())].push_back(item);
      }
      for (int sec = 0; sec < kRotations; ++sec) {
        auto& items = by_sector[sec];
        std::stable_sort(items.begin(), items.end(),
                         [](const SectorItem& a, const SectorItem& b) { return a.rho > b.rho; });
        const std::size_t m = items.size();
        psum.assign((m + 1) * 5, 0.0);
        pmax.assign((m + 1) * 5, -std::numeric_limits<float>::max());
        pmin.assign((m + 1) * 5, std::numeric_limits<float>::max());
        for (std::size_t k = 0; k < m; ++k)
          for (int q = 0; q < 5; ++q) {
            psum[(k + 1) * 5 + q] = psum[k * 5 + q] + items[k].v[q];
            pmax[(k + 1) * 5 + q] = std::max(pmax[k * 5 + q], items[k].v[q]);
            pmin[(k + 1) * 5 + q] = std::min(pmin[k * 5 + q], items[k].v[q]);
          }
        for (int rot = 0; rot < kRotations; ++rot) {
          const float limit = profile[(sec + rot) % kRotations];
          const std::size_t k = std::size_t(
              std::partition_point(items.begin(), items.end(),
                                   [&](const SectorItem& it) { return it.rho > limit; }) -
              items.begin());
          if (k == 0) continue;
          stats.count[rot] += k;
          for (int q = 0; q < 5; ++q) {
            sum[rot][q] += psum[k * 5 + q];
            mx[rot][q] = std::max(mx[rot][q], pmax[k * 5 + q]);
            mn[rot][q] = std::min(mn[rot][q], pmin[k * 5 + q]);
          }
        }
      }
      for (int rot = 0; rot < kRotations; ++rot) {
        const std::size_t cnt = stats.count[rot];
        auto& sig = stats.geometry_color[rot];
        if (cnt == 0) continue;
        for (int q = 0; q < 5; ++q) {
          sig[3 * q] = float(sum[rot][q] / double(cnt));
          sig[3 * q + 1] = mx[rot][q];
          sig[3 * q + 2] = mn[rot][q];
        }
      }
      e.stats = std::make_unique<RotatedStats>(stats);
      e.ok = true;
    }
  }
  std::vector<std::size_t> valid;
  for (std::size_t ci = 0; ci < eval.size(); ++ci) {
    if (eval[ci].ok) valid.push_back(ci);
    out.rejected_excluded += eval[ci].reject == 1;
    out.rejected_sparse += eval[ci].reject == 2;
    out.rejected_fold += eval[ci].reject == 3;
  }
  out.evaluated = valid.size();
  report(0.6);
  if (valid.empty()) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report(1);
    return out;
  }

  // Eq. 8–9 over every (candidate, rotation) pair: d_max spans them all.
  auto signature_rank = [&](int offset, int m, std::span<const float> ref,
                            std::span<const float> weights) {
    std::vector<float> rows;
    rows.reserve(valid.size() * kRotations * m);
    for (std::size_t ci : valid)
      for (int rot = 0; rot < kRotations; ++rot)
        for (int j = 0; j < m; ++j)
          rows.push_back(eval[ci].stats->geometry_color[rot][offset + j]);
    const std::vector<float> sim = signature_similarity(ref, rows, weights, options.sensitivity);
    std::vector<Candidate> list;
    list.reserve(valid.size());
    for (std::size_t a = 0; a < valid.size(); ++a) {
      const Evaluated& e = eval[valid[a]];
      Candidate cand;
      cand.center_index = centers[valid[a]];
      cand.center = pos[cand.center_index];
      cand.frame = e.frame;
      cand.patch_points = e.points;
      cand.signature_similarity = -1;
      for (int rot = 0; rot < kRotations; ++rot) {
        const float s = e.stats->count[rot] ? sim[a * kRotations + rot] : 0.f;
        if (s > cand.signature_similarity)
          cand.signature_similarity = s, cand.signature_rotation = rot;
      }
      cand.rotation = cand.signature_rotation;
      cand.score = cand.signature_similarity;
      cand.dense_distance = std::numeric_limits<float>::infinity();
      list.push_back(cand);
    }
    std::stable_sort(list.begin(), list.end(), [](const Candidate& a, const Candidate& b) {
      return a.signature_similarity > b.signature_similarity;
    });
    return list;
  };
  const auto& hs = out.hole_signature;
  out.geometry = signature_rank(0, 6, hs.geometry, options.geometry_weights);
  if (has_color) out.color = signature_rank(6, 9, hs.color, options.color_weights);

  if (options.dense_rerank) {
    // The dense comparison of one patch: its polar grid in `angle_steps` frames turned by
    // 15° / angle_steps, each at 24 rotations × (1 or 2) mirrors; the best turn is kept in the
    // candidate's frame so that (rotation, mirrored) keep their 15° meaning.
    const int steps = std::max(1, options.angle_steps);
    auto dense = [&](Candidate& cand, std::span<const Index> disc, bool color) {
      const LocalFrame base = cand.frame;
      float best = std::numeric_limits<float>::infinity();
      for (int k = 0; k < steps; ++k) {
        LocalFrame f = base;
        const float t = float(kStep) * float(k) / float(steps);
        f.u = (std::cos(t) * base.u + std::sin(t) * base.v).normalized();
        f.v = base.w.cross(f.u).normalized();
        const PolarDescriptor d =
            compute_polar_descriptor(ppos, pc.k1, pc.k2, pc.colors, disc, f, dopt);
        for (int m = 0; m < (options.allow_mirror ? 2 : 1); ++m)
          for (int rot = 0; rot < kRotations; ++rot) {
            const PolarDistance pd = compare_polar(hole_ref, d, rot, m == 1);
            const float v = color ? pd.color : pd.geometry;
            if (v < best) best = v, cand.rotation = rot, cand.mirrored = m == 1, cand.frame = f;
          }
      }
      cand.dense_distance = best;
      cand.score = std::isfinite(best) ? 1.f / (1.f + best) : 0.f;
    };
    auto by_distance = [](const Candidate& a, const Candidate& b) {
      return a.dense_distance < b.dense_distance;
    };
    auto rerank = [&](std::vector<Candidate>& list, bool color) {
      if (list.size() > options.rerank_count) list.resize(options.rerank_count);
#pragma omp parallel
      {
        PatchScratch sc(n);
#pragma omp for schedule(dynamic, 1)
        for (std::ptrdiff_t a = 0; a < std::ptrdiff_t(list.size()); ++a) {
          grow_ball(pc, cloud, sc.grower, list[a].center_index, grow_r, sc.ball);
          keep_disc(ppos, list[a].frame, big_r, sc.ball, sc.disc);
          dense(list[a], sc.disc, color);
        }
      }
      std::stable_sort(list.begin(), list.end(), by_distance);
      // Translation refinement of the best few: the cover is only cover_factor × r fine, so
      // try every eligible point within one cover cell of each and keep the best centre. A
      // trial's outcome depends on its centre alone, and neighbouring candidates share most of
      // their cells, so each distinct centre is evaluated once (dragon: 35–45 % of the trials
      // were repeats) and centres the cover already rejected are not grown again; the choices
      // are then replayed in the original order. A coarsened cover (max_centers) is first
      // searched within its own cell at the fine cover's pitch (`pitch`), then as before.
      auto refine_within = [&](float radius, float pitch) {
        const std::size_t refine = std::min(options.refine_count, list.size());
        std::vector<std::vector<Index>> around(refine);
        std::vector<Index> trials;
        std::vector<Neighbor> nb;
        for (std::size_t a = 0; a < refine; ++a) {
          ctx.tree->radius(list[a].center, radius, nb);
          for (const Neighbor& q : nb)
            around[a].push_back(q.index);
          if (pitch > 0) {
            std::sort(around[a].begin(), around[a].end());
            around[a] = voxel_cover(pitch, around[a]);
          }
          trials.insert(trials.end(), around[a].begin(), around[a].end());
        }
        std::sort(trials.begin(), trials.end());
        trials.erase(std::unique(trials.begin(), trials.end()), trials.end());
        std::vector<Candidate> trial(trials.size());
        std::vector<std::uint8_t> ok(trials.size(), 0);
#pragma omp parallel
        {
          PatchScratch sc(n);
#pragma omp for schedule(dynamic, 1)
          for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(trials.size()); ++q) {
            const Index c = trials[q];
            if (!eligible(c)) continue;
            const auto known = std::lower_bound(centers.begin(), centers.end(), c);
            if (known != centers.end() && *known == c && eval[known - centers.begin()].reject)
              continue;
            Candidate& t = trial[q];
            if (build_patch(c, sc, t.frame) != 0) continue;
            t.center_index = c, t.center = pos[c], t.patch_points = sc.disc.size();
            dense(t, sc.disc, color);
            ok[q] = 1;
          }
        }
        for (std::size_t a = 0; a < refine; ++a) {
          const Index own = list[a].center_index;
          for (const Index c : around[a]) {
            if (c == own) continue;
            const std::size_t q =
                std::size_t(std::lower_bound(trials.begin(), trials.end(), c) - trials.begin());
            if (!ok[q] || !(trial[q].dense_distance < list[a].dense_distance)) continue;
            const float sim = list[a].signature_similarity;
            const int srot = list[a].signature_rotation;
            list[a] = trial[q];
            list[a].signature_similarity = sim, list[a].signature_rotation = srot;
          }
        }
        std::stable_sort(list.begin(), list.end(), by_distance);
        // Two candidates may have been refined onto the same centre: keep the first.
        std::vector<Candidate> unique;
        for (const Candidate& c : list) {
          bool seen = false;
          for (const Candidate& u : unique)
            seen |= u.center_index == c.center_index;
          if (!seen) unique.push_back(c);
        }
        list = std::move(unique);
      };
      if (cell > fine_cell) refine_within(cell, fine_cell);
      refine_within(fine_cell, 0);
    };
    rerank(out.geometry, false);
    report(0.8);
    if (has_color) rerank(out.color, true);
  }
  if (out.geometry.size() > options.top) out.geometry.resize(options.top);
  if (out.color.size() > options.top) out.color.resize(options.top);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1);
  return out;
}

}  // namespace

CandidateRanking rank_candidates(const PointCloud& cloud, const SelectContext& ctx,
                                 const HoleRegion& hole, const CandidateOptions& options) {
  SCANMEND_CHECK(ctx.tree && ctx.tree->size() == cloud.size(),
                 "rank_candidates needs a kd-tree of the cloud");
  SCANMEND_CHECK(hole.radius > 0, "hole radius must be positive");
  const float spacing = ctx.spacing > 0 ? ctx.spacing : estimate_spacing(*ctx.tree).median_kth;
  const double grow_r = 1.25 * options.context_factor * hole.radius;
  const double per_patch = std::numbers::pi * grow_r * grow_r / (double(spacing) * spacing);
  if (options.max_patch_points == 0 || !(spacing > 0) || per_patch <= options.max_patch_points)
    return rank_on(cloud, ctx, hole, options);
  // A large hole: rank on one representative per cell of about max_patch_points per patch, and
  // report input points as centres (the fill copies the full-resolution surface around them).
  const auto t0 = std::chrono::steady_clock::now();
  const float cell = float(grow_r * std::sqrt(std::numbers::pi / double(options.max_patch_points)));
  SCANMEND_CHECK(cloud.has_normals(), "rank_candidates needs normals");
  const CoarseCloud coarse = coarsen_for_selection(cloud, ctx, cell);
  HoleRegion ch = hole;
  ch.boundary.clear();
  for (Index b : hole.boundary)
    ch.boundary.push_back(coarse.rep_of[b]);
  std::sort(ch.boundary.begin(), ch.boundary.end());
  ch.boundary.erase(std::unique(ch.boundary.begin(), ch.boundary.end()), ch.boundary.end());
  CandidateRanking out = rank_on(coarse.cloud, coarse.context(), ch, options);
  for (auto* list : {&out.geometry, &out.color})
    for (Candidate& c : *list)
      c.center_index = coarse.source[c.center_index];
  out.spacing = spacing;
  out.coarse_cell = cell;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace scanmend
