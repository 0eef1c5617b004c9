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
