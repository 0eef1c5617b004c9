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

#include "candidate_patches.h"
#include "voxel.h"

#include "scanmend/core/error.h"
#include "scanmend/select/coarse_cloud.h"
#include "scanmend/select/patch_signature.h"
#include "scanmend/select/polar_descriptor.h"
#include "scanmend/select/region_grow.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend {

using select_detail::Evaluated;
using select_detail::grow_ball;
using select_detail::hole_profile;
using select_detail::keep_disc;
using select_detail::kRotations;
using select_detail::kStep;
using select_detail::make_patch_cloud;
using select_detail::PatchCloud;
using select_detail::PatchScratch;
using select_detail::rotated_stats;
using select_detail::RotatedStats;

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

// The hole's side of a ranking: what every candidate is compared with.
struct HoleSide {
  float big_r = 0;   // the context radius R
  float grow_r = 0;  // patches are grown as balls a little larger than R, then cut to R
  std::array<float, kRotations> profile{};
  float min_profile = 0;
  double expected_points = 0;  // a full disc of radius R at the context's density
  PolarDescriptorOptions descriptor;
  PolarReference reference;
};

// The candidates' side of one ranking (§5.2): the cover of centres, each centre's patch and
// statistics, the signature ranking and the dense re-ranking with its translation refinement.
// Every step reads the same cloud, hole and options, so they are members, called in order by
// rank_on.
class CandidateSearch {
 public:
  CandidateSearch(const PointCloud& cloud, const SelectContext& ctx, const HoleRegion& hole,
                  const HoleSide& side, const CandidateOptions& options)
      : cloud_(cloud),
        ctx_(ctx),
        hole_(hole),
        side_(side),
        options_(options),
        pos_(cloud.positions),
        has_color_(cloud.has_colors()),
        fine_cell_(std::max(1e-12f, options.cover_factor * hole.radius)),
        box_(bounding_box(cloud)),
        min_dist_(options.min_center_distance * side.big_r) {}

  // Candidate centres: a voxel cover at cover_factor × r; in each voxel the eligible point
  // nearest the voxel's centre (ties by index), far enough from the hole. On a surface many
  // times the hole's size the cover is made coarser until at most max_centers remain: the cost
  // of the cover is centres × patch points, and a small hole on a large scan had hundreds of
  // thousands of centres (docs/select.md, "Small holes on large scans"); the refinement then
  // searches each coarse cell at the fine cover's pitch first.
  std::size_t cover() {
    const auto all_points = std::views::iota(Index(0), Index(cloud_.size()));
    cell_ = fine_cell_;
    centers_ = voxel_cover(cell_, all_points);
    while (options_.max_centers > 0 && centers_.size() > options_.max_centers) {
      cell_ *= 1.05f * float(std::sqrt(double(centers_.size()) / double(options_.max_centers)));
      centers_ = voxel_cover(cell_, all_points);
    }
    return centers_.size();
  }

  // Evaluates each centre: its disc, fold test, per-rotation signatures. Returns how many pass.
  std::size_t evaluate(CandidateRanking& out) {
    pc_ = make_patch_cloud(cloud_, ctx_);
    eval_ = std::vector<Evaluated>(centers_.size());
#pragma omp parallel
    {
      PatchScratch sc(cloud_.size());
#pragma omp for schedule(dynamic, 8)
      for (std::ptrdiff_t ci = 0; ci < std::ptrdiff_t(centers_.size()); ++ci) {
        Evaluated& e = eval_[ci];
        LocalFrame f;
        e.reject = build_patch(centers_[ci], sc, f);
        e.points = sc.disc.size();
        if (e.reject) continue;
        e.frame = f;
        e.stats = std::make_unique<RotatedStats>(
            rotated_stats(pc_, sc.disc, f, side_.profile, has_color_, sc));
        e.ok = true;
      }
    }
    valid_.clear();
    for (std::size_t ci = 0; ci < eval_.size(); ++ci) {
      if (eval_[ci].ok) valid_.push_back(ci);
      out.rejected_excluded += eval_[ci].reject == 1;
      out.rejected_sparse += eval_[ci].reject == 2;
      out.rejected_fold += eval_[ci].reject == 3;
    }
    return valid_.size();
  }

  // Eq. 8–9 over every (candidate, rotation) pair: d_max spans them all. `offset`, `m`: the
  // signature entries compared (geometry f1–f6 or colour g1–g9).
  std::vector<Candidate> signature_rank(int offset, int m, std::span<const float> ref,
                                        std::span<const float> weights) const {
    std::vector<float> rows;
    rows.reserve(valid_.size() * kRotations * m);
    for (std::size_t ci : valid_)
      for (int rot = 0; rot < kRotations; ++rot)
        for (int j = 0; j < m; ++j)
          rows.push_back(eval_[ci].stats->geometry_color[rot][offset + j]);
    const std::vector<float> sim = signature_similarity(ref, rows, weights, options_.sensitivity);
    std::vector<Candidate> list;
    list.reserve(valid_.size());
    for (std::size_t a = 0; a < valid_.size(); ++a) {
      const Evaluated& e = eval_[valid_[a]];
      Candidate cand;
      cand.center_index = centers_[valid_[a]];
      cand.center = pos_[cand.center_index];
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
  }

  // The dense re-ranking of the best rerank_count by signature, then the translation
  // refinement of the best refine_count (coarse cells first when the cover was coarsened).
  void rerank(std::vector<Candidate>& list, bool color) const {
    if (list.size() > options_.rerank_count) list.resize(options_.rerank_count);
    const std::span<const Vec3f> ppos = pc_.positions();
#pragma omp parallel
    {
      PatchScratch sc(cloud_.size());
#pragma omp for schedule(dynamic, 1)
      for (std::ptrdiff_t a = 0; a < std::ptrdiff_t(list.size()); ++a) {
        grow_ball(pc_, cloud_, sc.grower, list[a].center_index, side_.grow_r, sc.ball);
        keep_disc(ppos, list[a].frame, side_.big_r, sc.ball, sc.disc);
        dense(list[a], sc.disc, color);
      }
    }
    std::stable_sort(list.begin(), list.end(), by_distance);
    if (cell_ > fine_cell_) refine_within(list, cell_, fine_cell_, color);
    refine_within(list, fine_cell_, 0, color);
  }

 private:
  static bool by_distance(const Candidate& a, const Candidate& b) {
    return a.dense_distance < b.dense_distance;
  }

  bool eligible(Index i) const {
    return (ctx_.excluded.empty() || !ctx_.excluded[i]) &&
           (pos_[i] - hole_.center).squaredNorm() >= min_dist_ * min_dist_;
  }

  // One eligible point per voxel of side `c` among `points`, increasing.
  template <class Points>
  std::vector<Index> voxel_cover(float c, Points&& points) const {
    struct Best {
      float d2;
      Index i;
    };
    std::unordered_map<std::uint64_t, Best> voxels;
    for (Index i : points) {
      if (!eligible(i)) continue;
      const select_detail::Voxel v = select_detail::voxel_of(pos_[i], box_.min(), c);
      const std::uint64_t key = (std::uint64_t(v.cell.x()) << 42) ^
                                (std::uint64_t(v.cell.y()) << 21) ^ std::uint64_t(v.cell.z());
      auto [it, inserted] = voxels.try_emplace(key, Best{v.d2, i});
      if (!inserted && v.d2 < it->second.d2) it->second = {v.d2, i};
    }
    std::vector<Index> kept;
    kept.reserve(voxels.size());
    for (const auto& kv : voxels)
      kept.push_back(kv.second.i);
    std::sort(kept.begin(), kept.end());
    return kept;
  }

  // A candidate patch at centre c: the graph-connected ball, its frame, the disc (in
  // sc.disc, PatchCloud indices); 0, or why it is rejected: 1 it holds an excluded point, 2 it
  // is sparse (border, thin part, an undetected hole), 3 it folds.
  int build_patch(Index c, PatchScratch& sc, LocalFrame& f) const {
    const std::span<const Vec3f> ppos = pc_.positions();
    grow_ball(pc_, cloud_, sc.grower, c, side_.grow_r, sc.ball);
    if (sc.ball.size() < 10) return 2;
    Vec3f nrm;
    f = recenter_frame(fit_local_frame(ppos, pc_.normals, sc.ball, nrm), pos_[c]);
    keep_disc(ppos, f, side_.big_r, sc.ball, sc.disc, &sc.xy);
    const std::vector<Index>& disc = sc.disc;
    if (!pc_.excluded.empty())
      for (Index i : disc)
        if (pc_.excluded[i]) return 1;
    if (double(disc.size()) < options_.min_fill_fraction * side_.expected_points ||
        disc.size() < 10)
      return 2;
    // Refit on the annulus outside the hole-sized disc, like the hole's frame.
    sc.annulus.clear();
    for (std::size_t j = 0; j < disc.size(); ++j)
      if (std::hypot(sc.xy[j].x(), sc.xy[j].y()) > side_.min_profile) sc.annulus.push_back(disc[j]);
    if (sc.annulus.size() >= 10)
      f = recenter_frame(fit_local_frame(ppos, sc.annulus, nrm), pos_[c]);
    float min_dot = 1;
    for (Index i : disc)
      min_dot = std::min(min_dot, pc_.normals[i].dot(f.w));
    if (f.rms_height / side_.big_r > options_.max_relative_rms_height ||
        min_dot < options_.min_normal_dot)
      return 3;
    return 0;
  }

  // The dense comparison of one patch: its polar grid in `angle_steps` frames turned by
  // 15° / angle_steps, each at 24 rotations × (1 or 2) mirrors; the best turn is kept in the
  // candidate's frame so that (rotation, mirrored) keep their 15° meaning.
  void dense(Candidate& cand, std::span<const Index> disc, bool color) const {
    const int steps = std::max(1, options_.angle_steps);
    const LocalFrame base = cand.frame;
    float best = std::numeric_limits<float>::infinity();
    for (int k = 0; k < steps; ++k) {
      LocalFrame f = base;
      const float t = float(kStep) * float(k) / float(steps);
      f.u = (std::cos(t) * base.u + std::sin(t) * base.v).normalized();
      f.v = base.w.cross(f.u).normalized();
      const PolarDescriptor d = compute_polar_descriptor(pc_.positions(), pc_.k1, pc_.k2,
                                                         pc_.colors, disc, f, side_.descriptor);
      for (int m = 0; m < (options_.allow_mirror ? 2 : 1); ++m)
        for (int rot = 0; rot < kRotations; ++rot) {
          const PolarDistance pd = compare_polar(side_.reference, d, rot, m == 1);
          const float v = color ? pd.color : pd.geometry;
          if (v < best) best = v, cand.rotation = rot, cand.mirrored = m == 1, cand.frame = f;
        }
    }
    cand.dense_distance = best;
    cand.score = std::isfinite(best) ? 1.f / (1.f + best) : 0.f;
  }

  // Translation refinement of the best few: the cover is only cover_factor × r fine, so try
  // every eligible point within `radius` of each (a voxel cover of pitch `pitch` of them when
  // > 0: a coarsened cover's cells) and keep the best centre. A trial's outcome depends on its
  // centre alone, and neighbouring candidates share most of their cells, so each distinct
  // centre is evaluated once (dragon: 35–45 % of the trials were repeats) and centres the cover
  // already rejected are not grown again; the choices are then replayed in the original order.
  void refine_within(std::vector<Candidate>& list, float radius, float pitch, bool color) const {
    const std::size_t refine = std::min(options_.refine_count, list.size());
    std::vector<std::vector<Index>> around(refine);
    std::vector<Index> trials;
    std::vector<Neighbor> nb;
    for (std::size_t a = 0; a < refine; ++a) {
      ctx_.tree->radius(list[a].center, radius, nb);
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
      PatchScratch sc(cloud_.size());
#pragma omp for schedule(dynamic, 1)
      for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(trials.size()); ++q) {
        const Index c = trials[q];
        if (!eligible(c)) continue;
        const auto known = std::lower_bound(centers_.begin(), centers_.end(), c);
        if (known != centers_.end() && *known == c && eval_[known - centers_.begin()].reject)
          continue;
        Candidate& t = trial[q];
        if (build_patch(c, sc, t.frame) != 0) continue;
        t.center_index = c, t.center = pos_[c], t.patch_points = sc.disc.size();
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
  }

  const PointCloud& cloud_;
  const SelectContext& ctx_;
  const HoleRegion& hole_;
  const HoleSide& side_;
  const CandidateOptions& options_;
  const std::span<const Vec3f> pos_;
  const bool has_color_;
  const float fine_cell_;
  const Eigen::AlignedBox3f box_;
  const float min_dist_;
  float cell_ = 0;              // the cover's pitch (fine_cell_, or coarser for max_centers)
  std::vector<Index> centers_;  // cloud indices, increasing
  PatchCloud pc_;
  std::vector<Evaluated> eval_;  // per centre
  std::vector<std::size_t> valid_;
};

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
  const auto finish = [&](CandidateRanking& out) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  report(0);
  const std::span<const Vec3f> pos = cloud.positions;
  CandidateRanking out;
  out.spacing = ctx.spacing > 0 ? ctx.spacing : estimate_spacing(*ctx.tree).median_kth;
  HoleSide side;
  side.big_r = options.context_factor * hole.radius;
  side.grow_r = 1.25f * side.big_r;
  out.context_radius = side.big_r;

  // The hole's context: its own sheet within R of the centre, grown from the rim.
  const Vec3f hn = hole.normal.normalized();
  auto on_hole_sheet = [&](Index i) {
    const Vec3f d = pos[i] - hole.center;
    return d.squaredNorm() <= side.grow_r * side.grow_r &&
           std::abs(d.dot(hn)) <= 0.5f * side.grow_r;
  };
  std::vector<Index> seeds = hole.boundary;
  if (seeds.empty()) {
    std::vector<Neighbor> nb;
    ctx.tree->radius(hole.center, side.grow_r, nb);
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
    keep_disc(pos, first, side.big_r, ball, context);
    if (context.size() >= 10)
      out.hole_frame = recenter_frame(fit_local_frame(pos, context, up), hole.center);
  }
  out.hole_context_points = context.size();
  if (context.size() < 10) {
    finish(out);
    return out;
  }
  const LocalFrame& hf = out.hole_frame;
  side.profile = hole_profile(pos, hole, hf);
  out.hole_signature = compute_patch_signature(ctx.k1, ctx.k2, cloud.colors, context);
  side.min_profile = *std::min_element(side.profile.begin(), side.profile.end());
  double hole_area = 0;
  for (float p : side.profile)
    hole_area += 0.5 * double(std::min(p, side.big_r)) * std::min(p, side.big_r) * kStep;
  const double full_area = std::numbers::pi * side.big_r * side.big_r;
  const double context_area = std::max(1e-12, full_area - hole_area);
  side.expected_points = double(context.size()) / context_area * full_area;

  side.descriptor.rings = options.rings;
  side.descriptor.inner_radius = std::clamp(0.9f * side.min_profile, 0.f, 0.9f * side.big_r);
  side.descriptor.outer_radius = side.big_r;
  side.descriptor.min_weight = options.compare.min_weight;
  const PolarDescriptor hole_desc =
      compute_polar_descriptor(pos, ctx.k1, ctx.k2, cloud.colors, context, hf, side.descriptor);
  PolarCompareOptions copt = options.compare;
  copt.height_floor = std::max(copt.height_floor, 0.02f * out.spacing);
  side.reference = prepare_polar_reference(hole_desc, copt);

  CandidateSearch search(cloud, ctx, hole, side, options);
  out.centers = search.cover();
  report(0.1);
  out.evaluated = search.evaluate(out);
  report(0.6);
  if (out.evaluated == 0) {
    finish(out);
    report(1);
    return out;
  }
  const auto& hs = out.hole_signature;
  out.geometry = search.signature_rank(0, 6, hs.geometry, options.geometry_weights);
  if (cloud.has_colors()) out.color = search.signature_rank(6, 9, hs.color, options.color_weights);
  if (options.dense_rerank) {
    search.rerank(out.geometry, false);
    report(0.8);
    if (cloud.has_colors()) search.rerank(out.color, true);
  }
  if (out.geometry.size() > options.top) out.geometry.resize(options.top);
  if (out.color.size() > options.top) out.color.resize(options.top);
  finish(out);
  report(1);
  return out;
}

}  // namespace

CandidateRanking rank_candidates(const PointCloud& cloud, const SelectContext& ctx,
                                 const HoleRegion& hole, const CandidateOptions& options) {
  cloud.validate();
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
