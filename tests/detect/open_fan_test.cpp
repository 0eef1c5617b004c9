// The open-fan boundary test and the §5.4 EMST curve separation on shapes with a known answer.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/detect/boundary_curves.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

// A flat disc of radius 1 sampled on a 0.05 grid.
std::vector<Vec3f> flat_disc() {
  std::vector<Vec3f> pts;
  for (int j = -20; j <= 20; ++j)
    for (int i = -20; i <= 20; ++i) {
      const Vec3f p(0.05f * float(i), 0.05f * float(j), 0.0f);
      if (p.norm() <= 1.0f) pts.push_back(p);
    }
  return pts;
}

TEST(OpenFan, RimPointsOfADiscAreBoundaryInteriorPointsAreNot) {
  const auto pts = flat_disc();
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const OpenFanResult fan = open_fan_test(pts, graph);
  std::size_t rim = 0, rim_hit = 0, interior_hit = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float r = pts[i].norm();
    if (r > 0.96f) {
      ++rim;
      rim_hit += fan.boundary[i];
    }
    if (r < 0.85f) {
      interior_hit += fan.boundary[i];
      EXPECT_NEAR(std::abs(fan.normals[i].z()), 1.0f, 1e-4f);
    }
  }
  EXPECT_GT(rim, 40u);
  EXPECT_GE(double(rim_hit) / double(rim), 0.9);  // grid corners of the rim have ~100° gaps
  EXPECT_EQ(interior_hit, 0u);
}

// Anisotropic sampling (rows 10× further apart than the points along them, like scan lines or a
// stretched mesh): each point's 16 neighbours lie almost on its own row, leaving two ~180° gaps.
// The plain angle test flags the interior; the half-disc criterion keeps only the true border.
TEST(OpenFan, AnisotropicRowsAreNotBoundaryButTheirEndsAre) {
  std::vector<Vec3f> pts;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 200; ++i)
      pts.emplace_back(0.01f * float(i), 0.1f * float(j), 0.0f);
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  OpenFanOptions plain;
  plain.min_centroid_shift = 0.0f;
  const OpenFanResult a = open_fan_test(pts, graph, {}, plain);
  const OpenFanResult b = open_fan_test(pts, graph);
  std::size_t interior = 0, plain_hit = 0, hit = 0, ends = 0, ends_hit = 0;
  for (std::size_t t = 0; t < pts.size(); ++t) {
    const int i = int(t % 200);
    if (i >= 20 && i < 180) {
      ++interior;
      plain_hit += a.boundary[t];
      hit += b.boundary[t];
    } else if (i == 0 || i == 199) {
      ++ends;
      ends_hit += b.boundary[t];
    }
  }
  EXPECT_GT(double(plain_hit) / double(interior), 0.9);  // the failure being fixed
  EXPECT_EQ(hit, 0u);
  EXPECT_EQ(ends_hit, ends);
}

// A plane sampled 3× more finely for x ≤ 0 than for x ≥ 0.03 (spacings 0.01 and 0.03).
std::vector<Vec3f> uneven_plane() {
  std::vector<Vec3f> pts;
  for (int j = 0; j <= 100; ++j)
    for (int i = 0; i <= 50; ++i)
      pts.emplace_back(-0.5f + 0.01f * float(i), -0.5f + 0.01f * float(j), 0.0f);
  for (int j = 0; j <= 33; ++j)
    for (int i = 0; i <= 15; ++i)
      pts.emplace_back(0.03f + 0.03f * float(i), -0.495f + 0.03f * float(j), 0.0f);
  return pts;
}

// Uneven sampling: a plane sampled 3× more finely for x ≤ 0 than for x ≥ 0.03. Along the
// interface each side's 16 neighbours lie on the fine side, leaving a half-turn gap with a
// shifted centroid: the angle and half-disc criteria both fire. The empty-gap probe looks past
// the neighbours (0.04 along the gap) and finds the coarse samples there; the patch's true
// outer edges stay boundary points.
TEST(OpenFan, EmptyGapProbeIgnoresDensityStepsKeepsTrueEdges) {
  const std::vector<Vec3f> pts = uneven_plane();
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  OpenFanOptions probe;
  probe.probe_distance = 0.04f;
  const OpenFanResult a = open_fan_test(pts, graph);  // no tree: no probe
  const OpenFanResult b = open_fan_test(pts, tree, graph, {}, probe);
  std::size_t step_plain = 0, step_probe = 0, edges = 0, edges_hit = 0;
  for (std::size_t t = 0; t < pts.size(); ++t) {
    const Vec3f& p = pts[t];
    if (std::abs(p.y()) > 0.4f) continue;  // away from the top and bottom edges
    if (std::abs(p.x()) < 0.05f) {
      step_plain += a.boundary[t];
      step_probe += b.boundary[t];
    } else if (p.x() < -0.495f || p.x() > 0.475f) {
      ++edges;
      edges_hit += b.boundary[t];
    }
  }
  EXPECT_GT(step_plain, 40u);  // the failure being fixed
  EXPECT_EQ(step_probe, 0u);
  EXPECT_GT(edges, 100u);
  EXPECT_EQ(edges_hit, edges);
}

// A slit narrow one way only (session 6): a plane on a 0.01 grid (s6 = 0.0141) with the rows
// |y| ≤ 0.02, |x| ≤ 0.08 removed, so the long sides' rims (y = ±0.03) are 0.06 apart: a
// half-width of 2.1 s6, below the 2.4 s6 the long probe (3 s6, clearance 0.6) needs and above
// the 1.6 s6 of the narrow one (2 s6, 0.6). The long probe lands 0.018 from the far rim; the
// narrow-gap probe finds the far rim point facing back and the slit empty across.
TEST(OpenFan, NarrowGapProbeFlagsTheLongSidesOfASlit) {
  std::vector<Vec3f> pts;
  for (int j = -25; j <= 25; ++j)
    for (int i = -25; i <= 25; ++i)
      if (std::abs(j) > 2 || std::abs(i) > 8)
        pts.emplace_back(0.01f * float(i), 0.01f * float(j), 0.0f);
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const float s6 = std::sqrt(2.0f) * 0.01f;
  OpenFanOptions long_only;
  long_only.probe_distance = 3 * s6;
  OpenFanOptions narrow = long_only;
  narrow.narrow_probe_distance = 2 * s6;
  const OpenFanResult a = open_fan_test(pts, tree, graph, {}, long_only);
  const OpenFanResult b = open_fan_test(pts, tree, graph, {}, narrow);
  std::size_t sides = 0, sides_long = 0, sides_narrow = 0, inner = 0, inner_hit = 0;
  for (std::size_t t = 0; t < pts.size(); ++t) {
    const Vec3f& p = pts[t];
    if (std::abs(std::abs(p.y()) - 0.03f) < 1e-4f && std::abs(p.x()) < 0.065f) {
      ++sides;
      sides_long += a.boundary[t];
      sides_narrow += b.boundary[t];
      EXPECT_EQ(b.narrow[t], b.boundary[t] && !a.boundary[t]);
    } else if ((std::abs(p.y()) > 0.05f || std::abs(p.x()) > 0.11f) && std::abs(p.x()) < 0.22f &&
               std::abs(p.y()) < 0.22f) {
      ++inner;  // neither on the slit's rim nor on the patch's edge
      inner_hit += b.boundary[t];
    }
  }
  EXPECT_EQ(sides, 26u);
  EXPECT_EQ(sides_long, 0u);  // the miss being fixed
  EXPECT_EQ(sides_narrow, sides);
  EXPECT_GT(inner, 1000u);
  EXPECT_EQ(inner_hit, 0u);
}

// The narrow-gap probe keeps ignoring density steps: the fine side's blocking samples are not
// open towards it (the same uneven plane as EmptyGapProbeIgnoresDensityStepsKeepsTrueEdges).
TEST(OpenFan, NarrowGapProbeIgnoresDensitySteps) {
  const std::vector<Vec3f> pts = uneven_plane();
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  OpenFanOptions probe;
  probe.probe_distance = 0.04f;
  probe.narrow_probe_distance = 0.027f;
  const OpenFanResult b = open_fan_test(pts, tree, graph, {}, probe);
  std::size_t step = 0;
  for (std::size_t t = 0; t < pts.size(); ++t)
    if (std::abs(pts[t].y()) <= 0.4f && std::abs(pts[t].x()) < 0.05f) step += b.boundary[t];
  EXPECT_EQ(step, 0u);
}

TEST(OpenFan, CentroidShiftOfAHalfDiscIsLargeOfAFullDiscNone) {
  std::vector<Vec3f> full, half;
  for (int j = -10; j <= 10; ++j)
    for (int i = -10; i <= 10; ++i) {
      const Vec3f p(0.1f * float(i), 0.1f * float(j), 0.0f);
      if (p.norm() > 1.0f || (i == 0 && j == 0)) continue;
      full.push_back(p);
      if (i >= 0) half.push_back(p);
    }
  const Vec3f o = Vec3f::Zero(), z = Vec3f::UnitZ();
  EXPECT_NEAR(projected_centroid_shift(o, z, full), 0.0f, 1e-5f);
  EXPECT_NEAR(projected_centroid_shift(o, z, half), 0.64f, 0.08f);  // 4/(3π) ÷ 2/3
}

TEST(OpenFan, SubsetTestsOnlyTheGivenPoints) {
  const auto pts = flat_disc();
  const KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const auto all = open_fan_boundary_points(pts, graph);
  const std::vector<Index> subset(all.begin(), all.begin() + long(all.size() / 2));
  EXPECT_EQ(open_fan_boundary_points(pts, graph, subset), subset);
}

TEST(OpenFan, LargestGapOfAHalfFanIsHalfATurn) {
  std::vector<Vec3f> nb;
  for (int k = 0; k <= 8; ++k) {
    const float a = std::numbers::pi_v<float> * float(k) / 8.0f;
    nb.emplace_back(std::cos(a), std::sin(a), 0.0f);
  }
  EXPECT_NEAR(largest_angular_gap(Vec3f::Zero(), Vec3f::UnitZ(), nb), std::numbers::pi_v<float>,
              1e-5f);
}

// Points along a circle of radius 0.3 around `c` in the plane z = 0, 0.01 apart.
std::vector<Vec3f> circle(const Vec3f& c) {
  std::vector<Vec3f> pts;
  const int n = int(2 * std::numbers::pi * 0.3 / 0.01);
  for (int k = 0; k < n; ++k) {
    const float a = 2 * std::numbers::pi_v<float> * float(k) / float(n);
    pts.push_back(c + 0.3f * Vec3f(std::cos(a), std::sin(a), 0.0f));
  }
  return pts;
}

TEST(BoundaryCurves, EmstCutSeparatesTwoNearbyRims) {
  // Two rims 0.05 apart at their closest, five times the point spacing.
  auto pts = circle(Vec3f::Zero());
  const std::size_t first = pts.size();
  const auto second = circle(Vec3f(0.65f, 0.0f, 0.0f));
  pts.insert(pts.end(), second.begin(), second.end());
  std::vector<Index> all(pts.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = Index(pts.size() - 1 - i);  // any order
  const auto curves = separate_boundary_curves(pts, all, 0.025f);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].size(), first);
  EXPECT_EQ(curves[0].front(), 0u);
  EXPECT_EQ(curves[1].front(), Index(first));
  // With a tolerance above their distance the two rims are one curve.
  EXPECT_EQ(separate_boundary_curves(pts, all, 0.08f).size(), 1u);
  // The EMST restricted to r has m − 2 edges (two trees).
  EXPECT_EQ(euclidean_mst(pts, all, 0.025f).size(), pts.size() - 2);
}

// A rim sampled finely on one half (0.01 apart) and coarsely on the other (0.04 apart), as a
// punched hole's rim is on an unevenly tessellated mesh: the global tolerance (0.025) breaks
// the coarse half into single points; per-point tolerances of 2.5 local spacings join it.
TEST(BoundaryCurves, LocalToleranceJoinsACoarselySampledRim) {
  std::vector<Vec3f> pts;
  std::vector<float> link;
  for (int k = 0; k < 94; ++k) {  // the fine half: 0.3 π / 94 ≈ 0.01 apart
    const float a = std::numbers::pi_v<float> * float(k) / 94.0f;
    pts.push_back(0.3f * Vec3f(std::cos(a), std::sin(a), 0.0f));
    link.push_back(2.5f * 0.01f);
  }
  for (int k = 0; k < 24; ++k) {  // the coarse half: 0.3 π / 24 ≈ 0.039 apart
    const float a = std::numbers::pi_v<float> * (1.0f + float(k) / 24.0f);
    pts.push_back(0.3f * Vec3f(std::cos(a), std::sin(a), 0.0f));
    link.push_back(2.5f * 0.039f);
  }
  std::vector<Index> all(pts.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = Index(i);
  EXPECT_GT(separate_boundary_curves(pts, all, 0.025f).size(), 20u);
  const auto joined = separate_boundary_curves(pts, all, 0.025f, link);
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_EQ(joined[0].size(), pts.size());
  // Fine tolerances on both sides keep two fine rims 0.05 apart separate.
  auto two = circle(Vec3f::Zero());
  const auto second = circle(Vec3f(0.65f, 0.0f, 0.0f));
  two.insert(two.end(), second.begin(), second.end());
  std::vector<Index> ids(two.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    ids[i] = Index(i);
  const std::vector<float> fine(two.size(), 2.5f * 0.01f);
  EXPECT_EQ(separate_boundary_curves(two, ids, 0.02f, fine).size(), 2u);
}

TEST(BoundaryCurves, CircleIsOrderedAsAClosedLoop) {
  auto pts = circle(Vec3f(1, 2, 3));
  std::vector<Index> ids;
  for (std::size_t i = 0; i < pts.size(); i += 1)
    ids.push_back(Index((i * 37) % pts.size()));
  const LoopOrder loop = order_boundary_loop(pts, ids);
  EXPECT_TRUE(loop.closed);
  ASSERT_EQ(loop.order.size(), pts.size());
  for (std::size_t j = 0; j < loop.order.size(); ++j) {
    const Vec3f a = pts[loop.order[j]], b = pts[loop.order[(j + 1) % loop.order.size()]];
    EXPECT_LT((a - b).norm(), 0.011f);  // consecutive points are neighbours on the circle
  }
  // A half circle is not closed.
  ids.clear();
  for (std::size_t i = 0; i < pts.size() / 2; ++i)
    ids.push_back(Index(i));
  EXPECT_FALSE(order_boundary_loop(pts, ids).closed);
}

}  // namespace
}  // namespace scanmend
