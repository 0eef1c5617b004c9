// The coarse copy of a cloud that large holes are ranked on (coarse_cloud.h).
#include "scanmend/select/coarse_cloud.h"

#include <cmath>

#include <gtest/gtest.h>

namespace scanmend {
namespace {

// A thin plate: two 40 × 40 unit grids 0.3 apart, normals facing away from each other.
PointCloud thin_plate() {
  PointCloud c;
  for (int side = 0; side < 2; ++side)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        c.positions.emplace_back(float(x), float(y), side ? 0.3f : 0.f);
        c.normals.emplace_back(0.f, 0.f, side ? 1.f : -1.f);
      }
  return c;
}

TEST(CoarseCloud, RepresentativesAreInputPointsAndSidesStayApart) {
  const PointCloud cloud = thin_plate();
  std::vector<float> k1(cloud.size()), k2(cloud.size());
  std::vector<std::uint8_t> excluded(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    k1[i] = float(i), k2[i] = -float(i);
  excluded[5] = 1;  // one excluded point on the bottom side
  SelectContext ctx;
  ctx.k1 = k1, ctx.k2 = k2, ctx.excluded = excluded;
  const float cell = 4.f;
  const CoarseCloud c = coarsen_for_selection(cloud, ctx, cell);
  // 10 × 10 cells per side (the two sides share cells but not normal directions).
  ASSERT_EQ(c.cloud.size(), 200u);
  ASSERT_EQ(c.rep_of.size(), cloud.size());
  for (std::size_t j = 0; j < c.cloud.size(); ++j) {
    const Index i = c.source[j];
    EXPECT_EQ(c.cloud.positions[j], cloud.positions[i]);
    EXPECT_EQ(c.cloud.normals[j], cloud.normals[i]);
    EXPECT_EQ(c.k1[j], k1[i]);
    EXPECT_EQ(c.rep_of[i], Index(j));
    if (j > 0) {
      EXPECT_LT(c.source[j - 1], i);
    }
  }
  std::size_t excluded_reps = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Index j = c.rep_of[i];
    EXPECT_EQ(c.cloud.normals[j], cloud.normals[i]) << "point " << i << " joined the other side";
    EXPECT_LE((c.cloud.positions[j] - cloud.positions[i]).norm(), cell * std::sqrt(3.f));
  }
  for (std::uint8_t e : c.excluded)
    excluded_reps += e;
  EXPECT_EQ(excluded_reps, 1u);
  EXPECT_EQ(c.excluded[c.rep_of[5]], 1);
  EXPECT_EQ(c.graph.size(), c.cloud.size());
  EXPECT_EQ(c.context().tree, c.tree.get());
  EXPECT_EQ(c.context().spacing, cell);
  // Deterministic.
  const CoarseCloud again = coarsen_for_selection(cloud, ctx, cell);
  EXPECT_EQ(again.source, c.source);
}

}  // namespace
}  // namespace scanmend
