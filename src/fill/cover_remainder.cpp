// What one height field leaves open (docs/fill.md, "Covering the remainder"): after a hole's
// first fill, the boundary test is run again on the hole's rim and its new points, with the new
// points counted as surface; what is still open is filled as new holes, each in its own plane.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fill_internal.h"
#include "scanmend/core/disjoint_sets.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/select/local_frame.h"

namespace scanmend::fill_detail {
namespace {

// A first-fill point is covered by a remainder point within kCoveredReach (× the rim spacing)
// that lies less than kCoveredTangential from its normal's line and more than kCoveredNormal
// along it: over or under it, not beside it in the same sheet.
constexpr float kCoveredReach = 2.0f, kCoveredTangential = 0.7f, kCoveredNormal = 0.3f;

/// The existing surface near the hole: input points of its ball, then the new points so far.
struct Pool {
  std::vector<Vec3f> pos, nrm, col;
  std::size_t inputs = 0;  // pos[0, inputs) are input points
  std::unique_ptr<KdTree> tree;
};

Pool make_pool(const FillPreparation::Impl& s, std::span<const Index> ball, const HoleOutput& out) {
  Pool p;
  const bool colored = s.cloud.has_colors();
  for (Index i : ball) {
    p.pos.push_back(s.cloud.positions[i]);
    p.nrm.push_back(s.cloud.normals[i]);
    if (colored) p.col.push_back(s.cloud.colors[i]);
  }
  p.inputs = p.pos.size();
  p.pos.insert(p.pos.end(), out.positions.begin(), out.positions.end());
  p.nrm.insert(p.nrm.end(), out.normals.begin(), out.normals.end());
  if (colored) p.col.insert(p.col.end(), out.colors.begin(), out.colors.end());
  p.tree = std::make_unique<KdTree>(p.pos);
  return p;
}

/// Whether the surface through `c` with normal `n` is open there: the pool's points within
/// `radius` (but `self`), projected on its tangent plane, leave an angular gap wider than
/// `max_gap` (radians), or are fewer than 4. A new point whose normal turns more than 60° from
/// `n` does not count: where the surface folds over at the rim, a height field runs on flat
/// across the fold (normals along the plane's) and would otherwise seem to close the rim there.
bool is_open(const Pool& p, const Vec3f& c, const Vec3f& n, std::size_t self, float radius,
             float max_gap, bool fold_rule, std::vector<Neighbor>& nb, std::vector<Vec3f>& fan) {
  p.tree->radius(c, radius, nb);
  fan.clear();
  for (const Neighbor& q : nb) {
    if (std::size_t(q.index) == self) continue;
    if (fold_rule && std::size_t(q.index) >= p.inputs && p.nrm[q.index].dot(n) < 0.5f) continue;
    // A point on top of c (in projection) has no direction; the fan test ignores it too.
    const Vec3f d = p.pos[q.index] - c;
    if ((d - d.dot(n) * n).squaredNorm() <= 1e-12f * radius * radius) continue;
    fan.push_back(p.pos[q.index]);
  }
  return fan.size() < 4 || largest_angular_gap(c, n, fan) > max_gap;
}

/// Groups `open` (pool indices, increasing) by single linkage at `link` between points whose
/// normals agree within 60°: the open boundary of one face of what remains (over an edge, the
/// rim on the top face and the rim on the side are two groups, each filled in its own plane).
/// Groups in order of their smallest index.
std::vector<std::vector<std::size_t>> link_groups(const Pool& p, std::span<const std::size_t> open,
                                                  float link) {
  std::vector<Vec3f> pts;
  for (std::size_t i : open)
    pts.push_back(p.pos[i]);
  const KdTree tree(pts);
  DisjointSets sets(open.size());
  std::vector<Neighbor> nb;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    tree.radius(pts[k], link, nb);
    for (const Neighbor& q : nb)
      if (p.nrm[open[k]].dot(p.nrm[open[q.index]]) >= 0.5f) sets.unite(Index(k), q.index);
  }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::ptrdiff_t> slot(open.size(), -1);
  for (std::size_t k = 0; k < open.size(); ++k) {
    const std::size_t r = sets.find(Index(k));
    if (slot[r] < 0) slot[r] = std::ptrdiff_t(groups.size()), groups.emplace_back();
    groups[std::size_t(slot[r])].push_back(open[k]);
  }
  return groups;
}

/// A smooth patch over one remaining hole (boundary = pool points `loop`), in the plane normal
/// to the mean normal of the loop's input points: the thin-plate spline of the input points within
/// `reach` of the loop that face that plane, sampled on a hexagonal lattice inside the outline of
/// the loop and of `limits` (the open points of other groups beside it, which close the outline
/// where the remaining hole meets another face). Samples on existing points, over or under existing
/// surface, or outside the first hole's ball (`ball_center`, `ball_radius`) are dropped. Returns
/// the points added.
std::size_t fill_loop(const Pool& p, std::span<const std::size_t> loop,
                      std::span<const std::size_t> limits, float a, float reach,
                      const Vec3f& ball_center, float ball_radius, float max_gap,
                      const FillOptions& options, bool colored, HoleOutput& out) {
  // The plane faces the scan's own open rim in the loop: the earlier patch's edge points carry
  // the normals of a fill that stopped there, wrong where it stopped at a crease (noisy rocker
  // arm: remainder points 2.3 → 1.2 spacings off; docs/fill.md, session 10).
  Vec3f center = Vec3f::Zero(), up = Vec3f::Zero(), all_up = Vec3f::Zero();
  for (std::size_t i : loop) {
    center += p.pos[i], all_up += p.nrm[i];
    if (i < p.inputs) up += p.nrm[i];
  }
  if (up.norm() < 1e-6f * float(loop.size())) up = all_up;
  center /= float(loop.size());
  if (up.norm() < 1e-6f * float(loop.size())) return 0;  // normals cancel: no plane faces it
  up.normalize();
  LocalFrame f;
  f.origin = center;
  f.w = up;
  f.u = up.unitOrthogonal();
  f.v = up.cross(f.u).normalized();
  float r = 2 * a;
  std::vector<Eigen::Vector2f> rim_xy;
  for (std::size_t i : loop) {
    r = std::max(r, (p.pos[i] - center).norm());
    const Vec3f l = f.to_local(p.pos[i]);
    rim_xy.emplace_back(l.x(), l.y());
  }
  for (std::size_t i : limits) {
    const Vec3f l = f.to_local(p.pos[i]);
    rim_xy.emplace_back(l.x(), l.y());
  }
  if (rim_xy.size() < 3) return 0;
  const RimOutline outline(rim_xy, r);
  // The spline's points: the surface facing the plane within `reach` of the loop, in pool order.
  std::vector<char> near(p.pos.size(), 0);
  std::vector<Neighbor> nb;
  for (std::size_t i : loop) {
    p.tree->radius(p.pos[i], reach, nb);
    for (const Neighbor& q : nb)
      if (p.nrm[q.index].dot(up) > 0.2f) near[q.index] = 1;
  }
  // Input points only: a patch continues the scan beyond its open rim, not an earlier patch
  // that may already be off the surface (rocker arm with noise: 2-3 spacings off when the new
  // points were fitted too, docs/fill.md).
  std::vector<Vec3f> local, fixed_pos, fixed_col;
  for (std::size_t i = 0; i < p.inputs; ++i) {
    if (!near[i]) continue;
    local.push_back(f.to_local(p.pos[i]));
    fixed_pos.push_back(p.pos[i]);
    if (colored) fixed_col.push_back(p.col[i]);
  }
  if (local.size() < 6) return 0;
  const ThinPlateSpline spline = fit_spline(local, options.max_spline_points, r + reach, false);
  std::vector<Vec3f> pos, nrm, fan;
  for (const Eigen::Vector2f& xy : hex_samples(outline, a, 0.25f * a)) {
    if (xy.norm() >= r) continue;
    const Vec3f world = f.to_world(Vec3f(xy.x(), xy.y(), spline.height(xy.x(), xy.y())));
    if ((world - ball_center).norm() > ball_radius) continue;
    if (std::sqrt(p.tree->nearest(world).sq_distance) < options.min_existing_distance * a) continue;
    const Eigen::Vector2f g = spline.gradient(xy.x(), xy.y());
    const Vec3f n = (-g.x() * f.u - g.y() * f.v + f.w).normalized();
    // Only where the surface is still open: a sample with existing surface all around it lies
    // over (or under) what is already there, not in the remaining hole.
    if (!is_open(p, world, n, p.pos.size(), options.open_sample_spacings * a, max_gap, false, nb,
                 fan))
      continue;
    pos.push_back(world);
    nrm.push_back(n);
  }
  if (pos.empty()) return 0;
  out.positions.insert(out.positions.end(), pos.begin(), pos.end());
  out.normals.insert(out.normals.end(), nrm.begin(), nrm.end());
  if (colored) {
    const HarmonicColors hc = harmonic_colors(fixed_pos, fixed_col, pos);
    out.colors.insert(out.colors.end(), hc.colors.begin(), hc.colors.end());
  }
  return pos.size();
}

struct KeptPatches {
  std::size_t points = 0;   ///< points appended
  std::size_t patches = 0;  ///< patches that kept at least one point
};

/// Appends the round's `patches` to `out` in order, dropping each point nearer than `min_gap` to
/// a kept point of an earlier patch (one tree over the whole round).
KeptPatches keep_apart(std::span<const HoleOutput> patches, float min_gap, bool colored,
                       HoleOutput& out) {
  std::vector<Vec3f> all;
  std::vector<std::uint32_t> patch_of;
  for (std::size_t g = 0; g < patches.size(); ++g)
    for (const Vec3f& q : patches[g].positions)
      all.push_back(q), patch_of.push_back(std::uint32_t(g));
  KeptPatches result;
  if (all.empty()) return result;
  const KdTree tree(all);
  std::vector<char> kept(all.size(), 0);
  std::vector<Neighbor> nb;
  std::size_t k = 0;
  for (std::size_t g = 0; g < patches.size(); ++g) {
    const HoleOutput& patch = patches[g];
    const std::size_t count_before = result.points;
    for (std::size_t j = 0; j < patch.positions.size(); ++j, ++k) {
      tree.radius(all[k], min_gap, nb);
      const bool clash = std::any_of(nb.begin(), nb.end(), [&](const Neighbor& q) {
        return kept[q.index] && patch_of[q.index] < g && q.sq_distance < min_gap * min_gap;
      });
      if (clash) continue;
      kept[k] = 1;
      ++result.points;
      out.positions.push_back(patch.positions[j]);
      out.normals.push_back(patch.normals[j]);
      if (colored) out.colors.push_back(patch.colors[j]);
    }
    result.patches += result.points > count_before;
  }
  return result;
}

/// Drops the points of `out` before `first_later` that a later point lies over or under (within
/// `reach` of it, less than `tangential` from its normal's line and more than `normal` along it),
/// keeping the order of the rest; returns how many it dropped. The later patch was fitted in a
/// plane facing its own part of the rim; the earlier point there is where a height field ran on
/// past a crease or over a fold (docs/fill.md, "Session 11: one layer where patches overlap").
std::size_t drop_covered(std::size_t first_later, float reach, float tangential, float normal,
                         bool colored, HoleOutput& out) {
  const std::size_t n = out.positions.size();
  if (first_later == 0 || first_later >= n) return 0;
  const std::vector<Vec3f> later(out.positions.begin() + std::ptrdiff_t(first_later),
                                 out.positions.end());
  const KdTree tree(later);
  std::vector<Neighbor> nb;
  std::vector<char> drop(first_later, 0);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < first_later; ++i) {
    const Vec3f& p = out.positions[i];
    const Vec3f& m = out.normals[i];
    tree.radius(p, reach, nb);
    drop[i] = std::any_of(nb.begin(), nb.end(), [&](const Neighbor& q) {
      const Vec3f d = later[q.index] - p;
      const float along = d.dot(m);
      return std::abs(along) > normal && (d - along * m).squaredNorm() < tangential * tangential;
    });
    dropped += drop[i];
  }
  if (dropped == 0) return 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i < first_later && drop[i]) continue;
    out.positions[k] = out.positions[i];
    out.normals[k] = out.normals[i];
    if (colored) out.colors[k] = out.colors[i];
    ++k;
  }
  out.positions.resize(k);
  out.normals.resize(k);
  if (colored) out.colors.resize(k);
  return dropped;
}

}  // namespace

void cover_remainder(const FillPreparation::Impl& s, const HoleSetup& h, const FillOptions& options,
                     HoleOutput& out) {
  HoleFillReport& rep = out.report;
  rep.rounds = out.positions.empty() ? 0 : 1;
  if (options.cover_rounds <= 1 || out.positions.empty()) return;
  const Hole& hole = *h.hole;
  const float a = h.sample_spacing;
  const bool colored = s.cloud.has_colors();
  // The removed surface lies within the hole's ball (its largest centre–rim distance): nothing
  // is added beyond it, so a remainder patch cannot run away over the scan.
  const float ball_radius = h.r_max + a;
  const float test_radius = options.open_test_spacings * a;
  const float max_gap = options.open_gap_degrees * std::numbers::pi_v<float> / 180;
  std::vector<Neighbor> nb;
  std::vector<Vec3f> fan;
  s.tree->radius(hole.center, ball_radius + test_radius + options.spline_band_spacings * a, nb);
  std::vector<Index> ball;
  for (const Neighbor& q : nb)
    ball.push_back(q.index);
  std::sort(ball.begin(), ball.end());
  // The candidates of round 2: the rim points and every new point.
  std::vector<std::size_t> test;
  for (Index i : hole.boundary) {
    const auto it = std::lower_bound(ball.begin(), ball.end(), i);
    if (it != ball.end() && *it == i) test.push_back(std::size_t(it - ball.begin()));
  }
  for (std::size_t i = 0; i < out.positions.size(); ++i)
    test.push_back(ball.size() + i);
  std::sort(test.begin(), test.end());
  const std::size_t first_round = out.positions.size();
  for (int round = 2; round <= options.cover_rounds; ++round) {
    const Pool pool = make_pool(s, ball, out);
    std::vector<std::size_t> open;
    for (std::size_t i : test)
      if (is_open(pool, pool.pos[i], pool.nrm[i], i, test_radius, max_gap, true, nb, fan))
        open.push_back(i);
    if (open.size() < options.min_open_points) break;
    const std::size_t before = out.positions.size();
    const std::vector<std::vector<std::size_t>> groups =
        link_groups(pool, open, options.open_link_spacings * a);
    std::vector<std::size_t> group_of(pool.pos.size(), groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (std::size_t i : groups[g])
        group_of[i] = g;
    // Each group's patch keeps off the pool (everything before this round); the patches of one
    // round are then kept off each other in group order.
    std::vector<HoleOutput> patches;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::vector<std::size_t>& loop = groups[g];
      // A remaining hole is bounded by the scan's own open rim: a group of new points alone is
      // only the edge of an earlier patch, with nothing to close.
      const auto rim_points =
          std::count_if(loop.begin(), loop.end(), [&](std::size_t i) { return i < pool.inputs; });
      if (loop.size() < options.min_open_points || rim_points < 3) continue;
      std::vector<std::size_t> limits;
      for (std::size_t i : loop) {
        pool.tree->radius(pool.pos[i], options.open_link_spacings * a, nb);
        for (const Neighbor& q : nb)
          if (group_of[q.index] < groups.size() && group_of[q.index] != g)
            limits.push_back(q.index);
      }
      std::sort(limits.begin(), limits.end());
      limits.erase(std::unique(limits.begin(), limits.end()), limits.end());
      HoleOutput patch;
      if (fill_loop(pool, loop, limits, a, options.spline_band_spacings * a, hole.center,
                    ball_radius, max_gap, options, colored, patch) > 0)
        patches.push_back(std::move(patch));
    }
    const KeptPatches kept = keep_apart(patches, options.min_existing_distance * a, colored, out);
    rep.remainder_patches += kept.patches;
    if (kept.points == 0) break;
    // New points only add neighbours, so a closed point stays closed: the next round tests the
    // points open in this one and the points this round added (pool indices are stable).
    test = open;
    for (std::size_t i = before; i < out.positions.size(); ++i)
      test.push_back(ball.size() + i);
    rep.rounds = round;
    rep.remainder_points += kept.points;
  }
  // One layer where a later patch overlaps the first fill's edge: the first fill's points under
  // it go.
  rep.replaced_points =
      drop_covered(first_round, kCoveredReach * a, kCoveredTangential * a, kCoveredNormal * a,
                   colored && out.colors.size() == out.positions.size(), out);
}

}  // namespace scanmend::fill_detail
