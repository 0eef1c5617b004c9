// Manual selection by a closed curve (§5.3).
#include "scanmend/select/select_by_curve.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/spatial/kd_tree.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

std::vector<Vec3f> circle(const Vec3f& c, float r, int n, float z_of_plane = 0) {
  std::vector<Vec3f> out;
  for (int i = 0; i < n; ++i) {
    const float a = 2 * float(std::numbers::pi) * i / n;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z_of_plane);
  }
  return out;
}

bool contains(const std::vector<Index>& v, Index i) {
  return std::binary_search(v.begin(), v.end(), i);
}

TEST(SelectByCurve, CircleOnAPlaneSelectsTheDisc) {
  const PointCloud c = test::sample_height_field(60, 60, 0.05f, [](float, float) { return 0.f; });
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 8);
  const Vec3f center(1.5f, 1.5f, 0);
  const CurveSelection s = select_by_curve(c.positions, graph, circle(center, 0.8f, 64));
  EXPECT_EQ(s.components, 2);
  EXPECT_GT(s.band, 0.f);
  EXPECT_LT(s.band, 0.15f);
  ASSERT_TRUE(std::is_sorted(s.inside.begin(), s.inside.end()));
  for (Index i = 0; i < c.size(); ++i) {
    const float d = (c.positions[i] - center).norm();
    if (d < 0.8f - s.band) {
      EXPECT_TRUE(contains(s.inside, i)) << d;
    }
    if (d > 0.8f + s.band) {
      EXPECT_FALSE(contains(s.inside, i)) << d;
    }
  }
  // Every point is on one side or in the band; the inside lies between the two circles that
  // bound the band.
  EXPECT_LE(s.inside.size() + s.other_side, c.size());
  EXPECT_GE(s.inside.size() + s.other_side + s.band_points, c.size());
  std::size_t inner = 0, outer = 0;
  for (const Vec3f& p : c.positions) {
    inner += (p - center).norm() < 0.8f - s.band;
    outer += (p - center).norm() < 0.8f + s.band;
  }
  EXPECT_GE(s.inside.size(), inner);
  EXPECT_LE(s.inside.size(), outer);
}

TEST(SelectByCurve, LatitudeOnASphereSplitsCapAndRest) {
  const PointCloud sphere = test::sample_sphere(4000, 1.f);
  const KdTree tree(sphere.positions);
  const KnnGraph graph = build_knn_graph(tree, 10);
  const float z0 = 0.5f, r0 = std::sqrt(1 - z0 * z0);
  std::vector<Vec3f> curve = circle(Vec3f::Zero(), r0, 90, z0);
  const CurveSelection cap = select_by_curve(sphere.positions, graph, curve);
  EXPECT_EQ(cap.components, 2);
  for (Index i : cap.inside)
    EXPECT_GT(sphere.positions[i].z(), z0 - 2 * cap.band);
  for (Index i = 0; i < sphere.size(); ++i)
    if (sphere.positions[i].z() > z0 + 2 * cap.band) {
      EXPECT_TRUE(contains(cap.inside, i));
    }
  // The cap holds a quarter of the sphere's area.
  EXPECT_NEAR(double(cap.inside.size()) / double(sphere.size()), 0.25, 0.03);
  CurveSelectOptions south;
  south.seed = Vec3f(0, 0, -1);
  const CurveSelection rest = select_by_curve(sphere.positions, graph, curve, south);
  EXPECT_NEAR(double(rest.inside.size()) / double(sphere.size()), 0.75, 0.03);
  for (Index i : rest.inside)
    EXPECT_LT(sphere.positions[i].z(), z0 + 2 * cap.band);
}

TEST(SelectByCurve, UnionAndDifference) {
  const PointCloud c = test::sample_height_field(60, 40, 0.05f, [](float, float) { return 0.f; });
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 8);
  const CurveSelection a =
      select_by_curve(c.positions, graph, circle(Vec3f(1.f, 1.f, 0), 0.5f, 48));
  const CurveSelection b =
      select_by_curve(c.positions, graph, circle(Vec3f(1.6f, 1.f, 0), 0.5f, 48));
  const std::vector<Index> u = selection_union(a.inside, b.inside);
  const std::vector<Index> d = selection_difference(a.inside, b.inside);
  for (Index i : a.inside)
    EXPECT_TRUE(contains(u, i));
  for (Index i : b.inside)
    EXPECT_TRUE(contains(u, i));
  for (Index i : d)
    EXPECT_FALSE(contains(b.inside, i));
  EXPECT_LT(u.size(), a.inside.size() + b.inside.size());  // they overlap
  EXPECT_GT(d.size(), 0u);
  const Index left = 20 * 60 + 12;  // (0.6, 1.0): in a only
  EXPECT_TRUE(contains(d, left));
}

}  // namespace
}  // namespace scanmend
