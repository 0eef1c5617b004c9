// Automatic patch selection (§5.2) on synthetic scenes with a known best source patch.
#include "scanmend/select/rank_candidates.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/LU>

#include "scanmend/core/error.h"
#include "select/select_fixtures.h"
#include "support/relief.h"

namespace scanmend {
namespace {

using test::ContextHolder;
using test::Scene;

using test::kPeriod;
using test::relief;

struct Outcome {
  float offset = 0, angle = 0;
  bool ok = false;
};

Outcome judge_relief(const CandidateRanking& r, const HoleRegion& hole) {
  Outcome o;
  if (r.geometry.empty()) return o;
  const Candidate& best = r.geometry.front();
  o.offset = test::lattice_offset(best.center, hole.center, kPeriod);
  o.angle = test::map_angle_error(test::world_map(best, r.hole_frame), Eigen::Matrix2f::Identity());
  o.ok = o.offset <= 2.5f && o.angle <= 12.f;
  return o;
}

CandidateRanking rank_relief(float cx, float cy, bool dense, HoleRegion* hole_out = nullptr,
                             std::size_t max_patch_points = CandidateOptions{}.max_patch_points,
                             float spacing = 1.f,
                             std::size_t max_centers = CandidateOptions{}.max_centers) {
  const int n = int(std::lround(100 / spacing));
  Scene s = test::make_scene(n, n, spacing, relief);
  HoleRegion hole = test::punch_hole(s, cx, cy, 5.f, 1.5f, relief);
  ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
  h.ctx.spacing = spacing;
  CandidateOptions opt;
  opt.dense_rerank = dense;
  opt.max_patch_points = max_patch_points;
  opt.max_centers = max_centers;
  CandidateRanking r = rank_candidates(s.cloud, h.ctx, hole, opt);
  if (hole_out) *hole_out = hole;
  return r;
}

// The relief must be continued from a lattice-equivalent place with the right rotation; the
// paper's whole-patch signatures alone cannot tell where in the lattice cell or at which
// rotation, the dense re-ranking can (the measurement behind docs/select.md).
TEST(RankCandidates, RepeatedReliefPicksLatticeEquivalentPatchAndRotation) {
  const float holes[4][2] = {{47, 52}, {52, 64}, {28, 61}, {55, 30}};
  int dense_ok = 0, signature_ok = 0;
  for (const auto& c : holes) {
    HoleRegion hole;
    const CandidateRanking dense = rank_relief(c[0], c[1], true, &hole);
    const CandidateRanking sig = rank_relief(c[0], c[1], false);
    const Outcome d = judge_relief(dense, hole), g = judge_relief(sig, hole);
    std::cout << "hole (" << c[0] << ", " << c[1] << "): dense offset " << d.offset << " angle "
              << d.angle << " | signature-only offset " << g.offset << " angle " << g.angle
              << " | candidates " << dense.evaluated << "/" << dense.centers << "\n";
    dense_ok += d.ok, signature_ok += g.ok;
    EXPECT_TRUE(d.ok) << "dense choice at lattice offset " << d.offset << ", angle error "
                      << d.angle;
    ASSERT_FALSE(dense.geometry.empty());
    EXPECT_FALSE(dense.geometry.front().mirrored);
    EXPECT_GT(dense.rejected_excluded, 0u);  // the border ring is excluded
  }
  std::cout << "relief: dense re-ranking right in " << dense_ok << "/4, signatures alone in "
            << signature_ok << "/4\n";
  EXPECT_EQ(dense_ok, 4);
  EXPECT_LT(signature_ok, dense_ok);
}

// A hole large against the spacing is ranked on a coarse copy of the cloud (coarse_cloud.h).
// Forced here on the relief sampled at spacing 0.5 (40,000 points) with 500 points per patch: a
// coarse cell of 0.79 (1.6 spacings). The choice must still be lattice-equivalent and turned.
TEST(RankCandidates, CoarseRankingOfALargeHoleStillFindsTheRelief) {
  const float holes[2][2] = {{47, 52}, {55, 30}};
  for (const auto& c : holes) {
    HoleRegion hole;
    const CandidateRanking r = rank_relief(c[0], c[1], true, &hole, 500, 0.5f);
    EXPECT_GT(r.coarse_cell, 0.7f);
    const Outcome o = judge_relief(r, hole);
    std::cout << "coarse ranking, hole (" << c[0] << ", " << c[1] << "): offset " << o.offset
              << " angle " << o.angle << " (cell " << r.coarse_cell << ", " << r.centers
              << " centres)\n";
    EXPECT_TRUE(o.ok) << "offset " << o.offset << ", angle " << o.angle;
  }
  EXPECT_EQ(rank_relief(47, 52, false, nullptr, 0).coarse_cell, 0.f);
}

// A hole small against the surface: the cover is coarsened to max_centers (here 300 of the
// relief's ~2900 centres) and the refinement searches each coarse cell at the fine pitch, so
// the choice must still be lattice-equivalent and turned.
TEST(RankCandidates, CoverCappedAtMaxCentersStillFindsTheRelief) {
  const float holes[4][2] = {{47, 52}, {52, 64}, {28, 61}, {55, 30}};
  for (const auto& c : holes) {
    HoleRegion hole;
    const CandidateRanking full = rank_relief(c[0], c[1], true, nullptr, 1000, 1.f, 0);
    const CandidateRanking r = rank_relief(c[0], c[1], true, &hole, 1000, 1.f, 300);
    EXPECT_GT(full.centers, 2000u);
    EXPECT_LE(r.centers, 300u);
    EXPECT_GT(r.centers, 150u);
    const Outcome o = judge_relief(r, hole);
    std::cout << "capped cover, hole (" << c[0] << ", " << c[1] << "): offset " << o.offset
              << " angle " << o.angle << " (" << r.centers << " of " << full.centers
              << " centres)\n";
    EXPECT_TRUE(o.ok) << "offset " << o.offset << ", angle " << o.angle;
  }
}

// One source only: the relief motif, windowed, at (30, 50) and again at (70, 50) on a flat plane;
// the hole sits in the first copy, so the right source is the same place in the second. With
// the cover capped at 700 of its ~2900 centres (cells 3.5 units across, twice the fine pitch)
// the nearest coarse centre can lie beyond the fine refinement's reach (1.75 units); the
// search of the coarse cells at the fine pitch must bring the choice onto it exactly (without
// it: 1, 1 and 1.4 units off). Far coarser covers lose the source (at 300 centres, 2 of these
// 3 holes): docs/select.md, "Small holes on large scans".
float two_motifs(float x, float y) {
  auto motif = [](float u, float v) {
    return relief(u + 30.f, v + 50.f) * std::exp(-(u * u + v * v) / (2 * 10.f * 10.f));
  };
  return motif(x - 30.f, y - 50.f) + motif(x - 70.f, y - 50.f);
}

TEST(RankCandidates, CappedCoverRefinesToTheOneTrueSource) {
  const float holes[3][2] = {{33, 52}, {28, 47}, {31, 55}};
  for (const auto& c : holes) {
    Scene s = test::make_scene(100, 100, 1.f, two_motifs);
    const HoleRegion hole = test::punch_hole(s, c[0], c[1], 5.f, 1.5f, two_motifs);
    ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
    h.ctx.spacing = 1.f;
    CandidateOptions opt;
    opt.max_centers = 700;
    const CandidateRanking r = rank_candidates(s.cloud, h.ctx, hole, opt);
    ASSERT_FALSE(r.geometry.empty());
    EXPECT_LE(r.centers, 700u);
    const Candidate& best = r.geometry.front();
    const float off = std::hypot(best.center.x() - (c[0] + 40.f), best.center.y() - c[1]);
    const float angle =
        test::map_angle_error(test::world_map(best, r.hole_frame), Eigen::Matrix2f::Identity());
    std::cout << "one true source, hole (" << c[0] << ", " << c[1] << "): offset " << off
              << " angle " << angle << " (" << r.centers << " centres)\n";
    EXPECT_LE(off, 0.5f);
    EXPECT_LE(angle, 12.f);
  }
}

// Stripes with an asymmetric profile, at 20°: the chosen colour patch, mapped onto the hole,
// must continue them (same gradient direction, same phase).
TEST(RankCandidates, StripedColourContinuesTheStripes) {
  const float period = 12.f, theta = 20.f * float(std::numbers::pi) / 180.f;
  const Eigen::Vector2f g(std::cos(theta), std::sin(theta));
  auto phase = [&](float x, float y) { return g.dot(Eigen::Vector2f(x, y)); };
  auto color = [&](float x, float y) {
    const float t = 2 * float(std::numbers::pi) * phase(x, y) / period;
    return Vec3f(0.5f + 0.3f * std::sin(t) + 0.15f * std::sin(2 * t + 0.7f),
                 0.4f + 0.2f * std::sin(t + 2.f), 0.5f);
  };
  auto flat = [](float, float) { return 0.f; };
  Scene s = test::make_scene(80, 80, 1.f, flat, color);
  const HoleRegion hole = test::punch_hole(s, 40.f, 40.f, 5.f, 1.5f, flat);
  ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
  const CandidateRanking r = rank_candidates(s.cloud, h.ctx, hole);
  ASSERT_FALSE(r.color.empty());
  const Candidate& best = r.color.front();
  const Eigen::Vector2f mg = test::world_map(best, r.hole_frame) * g;
  const float angle =
      std::acos(std::clamp(mg.normalized().dot(g), -1.f, 1.f)) * 180.f / float(std::numbers::pi);
  const float dphase = std::remainder(
      phase(best.center.x(), best.center.y()) - phase(hole.center.x(), hole.center.y()), period);
  std::cout << "stripes: gradient angle error " << angle << " deg, phase error " << dphase
            << ", rotation " << best.rotation << (best.mirrored ? " mirrored" : "")
            << ", dense distance " << best.dense_distance << "\n";
  EXPECT_LE(angle, 10.f);
  EXPECT_LE(std::abs(dphase), 2.f);
  // Separate rankings: on this flat plane the geometry ranking exists but says nothing of colour.
  EXPECT_FALSE(r.geometry.empty());
}

// A chiral motif around the hole whose only copy is its mirror image elsewhere: only the mirrored
// comparison finds it.
TEST(RankCandidates, MirrorOnlyMatchIsFoundMirrored) {
  const Vec3f a(25, 30, 0), b(75, 30, 0);
  auto motif = [](float dx, float dy) {
    const float rho = std::hypot(dx, dy), phi = std::atan2(dy, dx);
    const float win =
        rho < 13.f ? 0.5f + 0.5f * std::cos(float(std::numbers::pi) * rho / 13.f) : 0.f;
    const float two_pi = 2 * float(std::numbers::pi);
    return Vec3f(0.5f + 0.35f * win * std::sin(3 * phi + two_pi * rho / 6.f),
                 0.5f + 0.3f * win * std::cos(phi + two_pi * rho / 8.f), 0.5f);
  };
  auto color = [&](float x, float y) {
    if (std::hypot(x - a.x(), y - a.y()) < 14.f) return motif(x - a.x(), y - a.y());
    if (std::hypot(x - b.x(), y - b.y()) < 14.f) return motif(x - b.x(), -(y - b.y()));
    return Vec3f(0.5f, 0.5f, 0.5f);
  };
  auto flat = [](float, float) { return 0.f; };
  Scene s = test::make_scene(100, 60, 1.f, flat, color);
  const HoleRegion hole = test::punch_hole(s, a.x(), a.y(), 5.f, 1.5f, flat);
  ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
  const CandidateRanking r = rank_candidates(s.cloud, h.ctx, hole);
  ASSERT_FALSE(r.color.empty());
  const Candidate& best = r.color.front();
  Eigen::Matrix2f reflect;
  reflect << 1, 0, 0, -1;
  const float angle = test::map_angle_error(test::world_map(best, r.hole_frame), reflect);
  const float off = std::hypot(best.center.x() - b.x(), best.center.y() - b.y());
  CandidateOptions no_mirror;
  no_mirror.allow_mirror = false;
  const CandidateRanking rn = rank_candidates(s.cloud, h.ctx, hole, no_mirror);
  ASSERT_FALSE(rn.color.empty());
  std::cout << "mirror: best at " << off << " from the mirror copy, angle error " << angle
            << ", distance " << best.dense_distance << " (best without mirrors "
            << rn.color.front().dense_distance << ")\n";
  EXPECT_TRUE(best.mirrored);
  EXPECT_LE(off, 2.5f);
  EXPECT_LE(angle, 12.f);
  EXPECT_LT(best.dense_distance, 0.5f * rn.color.front().dense_distance);
}

// Tall egg-crate relief on the right half (amplitude 6, period 16, against R = 8): its patches
// fit no plane, they are rejected as folds; the flat left half gives the candidates.
TEST(RankCandidates, RejectsFoldsAndBorders) {
  auto ridge = [](float x, float y) {
    const float blend = std::clamp((x - 45.f) / 10.f, 0.f, 1.f);
    const float k = 2 * float(std::numbers::pi) / 16.f;
    return blend * 6.f * std::sin(k * x) * std::sin(k * y);
  };
  Scene s = test::make_scene(100, 60, 1.f, ridge);
  const HoleRegion hole = test::punch_hole(s, 30.f, 30.f, 5.f, 1.5f, ridge);
  ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
  const CandidateRanking r = rank_candidates(s.cloud, h.ctx, hole);
  EXPECT_GT(r.rejected_fold, 0u) << "sparse " << r.rejected_sparse << " excluded "
                                 << r.rejected_excluded << " of " << r.centers;
  EXPECT_GT(r.rejected_excluded, 0u);
  ASSERT_FALSE(r.geometry.empty());
  for (const Candidate& c : r.geometry) {
    EXPECT_LT(c.center.x(), 50.f) << "a candidate on the egg crate";
    EXPECT_GE((c.center - hole.center).norm(), 2 * r.context_radius - 1e-3f);
  }
}

TEST(RankCandidates, DeterministicWhateverTheThreadCount) {
  Scene s = test::make_scene(80, 80, 1.f, relief);
  const HoleRegion hole = test::punch_hole(s, 40.f, 41.f, 5.f, 1.5f, relief);
  ContextHolder h(s, test::exclusion_mask(s.cloud, hole, 1.5f, 1.5f));
  const int threads = omp_get_max_threads();
  // The full cover, and one capped to a coarser cover (its two-stage refinement).
  for (const std::size_t max_centers : {CandidateOptions{}.max_centers, std::size_t(300)}) {
    CandidateOptions opt;
    opt.max_centers = max_centers;
    omp_set_num_threads(1);
    const CandidateRanking one = rank_candidates(s.cloud, h.ctx, hole, opt);
    omp_set_num_threads(std::max(2, threads));
    const CandidateRanking many = rank_candidates(s.cloud, h.ctx, hole, opt);
    omp_set_num_threads(threads);
    ASSERT_EQ(one.centers, many.centers);
    ASSERT_EQ(one.geometry.size(), many.geometry.size());
    ASSERT_FALSE(one.geometry.empty());
    for (std::size_t i = 0; i < one.geometry.size(); ++i) {
      EXPECT_EQ(one.geometry[i].center_index, many.geometry[i].center_index);
      EXPECT_EQ(one.geometry[i].rotation, many.geometry[i].rotation);
      EXPECT_EQ(one.geometry[i].dense_distance, many.geometry[i].dense_distance);
      EXPECT_EQ(one.geometry[i].signature_similarity, many.geometry[i].signature_similarity);
    }
  }
}

TEST(RankCandidates, CandidateToHoleRotatesThenMirrors) {
  const Vec3f p = candidate_to_hole(Vec3f(1, 0, 2), 6, false);  // 90°
  EXPECT_NEAR(p.x(), 0, 1e-6);
  EXPECT_NEAR(p.y(), 1, 1e-6);
  EXPECT_EQ(p.z(), 2);
  const Vec3f q = candidate_to_hole(Vec3f(0, 1, 0), 0, true);
  EXPECT_NEAR(q.y(), -1, 1e-6);
  // The world transform: candidate frame turned 90° about z against the hole frame, rotation 6
  // (90°) undoes it; origins map onto each other; mirroring flips the determinant.
  Candidate c;
  c.frame.origin = Vec3f(10, 0, 1);
  c.frame.u = Vec3f::UnitY(), c.frame.v = -Vec3f::UnitX(), c.frame.w = Vec3f::UnitZ();
  c.rotation = 6;
  LocalFrame hole;
  hole.origin = Vec3f(0, 5, 0);
  const Eigen::Matrix4f t = candidate_transform(c, hole);
  const Vec3f moved = (t * Eigen::Vector4f(11, 2, 1.5f, 1)).head<3>();
  EXPECT_LT((moved - Vec3f(1, 7, 0.5f)).norm(), 1e-5f);  // a pure translation here
  c.mirrored = true;
  const Eigen::Matrix3f mirrored = candidate_transform(c, hole).topLeftCorner<3, 3>();
  EXPECT_NEAR(mirrored.determinant(), -1.f, 1e-5f);
  EXPECT_THROW(rank_candidates(PointCloud{}, SelectContext{}, HoleRegion{}), PreconditionError);
}

}  // namespace
}  // namespace scanmend
