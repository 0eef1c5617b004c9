#include "scanmend/spatial/thin_evenly.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

float nearest(const std::vector<Vec3f>& kept, const Vec3f& p) {
  float best = std::numeric_limits<float>::infinity();
  for (const Vec3f& q : kept)
    best = std::min(best, (q - p).norm());
  return best;
}

TEST(ThinEvenly, APlaneKeepsOneInputPointPerCellWithinTheBudget) {
  // 100 × 100 points of spacing 1: the cells of about 99 / √300 hold ~36 points each.
  const PointCloud plane =
      test::sample_height_field(100, 100, 1.f, [](float, float) { return 0.f; });
  const std::vector<Vec3f> up(plane.size(), Vec3f::UnitZ());
  const ThinnedSample t = thin_evenly(plane.positions, up, 300);
  ASSERT_EQ(t.positions.size(), t.normals.size());
  EXPECT_LE(t.positions.size(), 300u);
  EXPECT_GE(t.positions.size(), 200u);
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    EXPECT_LT(nearest(plane.positions, t.positions[i]), 1e-6f) << "not an input point: " << i;
    EXPECT_LT((t.normals[i] - Vec3f::UnitZ()).norm(), 1e-6f);
  }
  // Even: every input point lies within about a cell of a representative.
  const float cell = 99.f / std::sqrt(float(t.positions.size()));
  float worst = 0;
  for (const Vec3f& p : plane.positions)
    worst = std::max(worst, nearest(t.positions, p));
  EXPECT_LT(worst, 1.2f * cell) << "cell " << cell;
}

TEST(ThinEvenly, EachNormalIsItsCellsMean) {
  // Normals tilted ±37° about y by alternate columns: a cell's mean is nearly +z, its points'
  // never are.
  const PointCloud plane = test::sample_height_field(60, 60, 1.f, [](float, float) { return 0.f; });
  std::vector<Vec3f> tilted(plane.size());
  for (std::size_t i = 0; i < plane.size(); ++i)
    tilted[i] = Vec3f(int(std::lround(plane.positions[i].x())) % 2 ? 0.6f : -0.6f, 0.f, 0.8f);
  const ThinnedSample t = thin_evenly(plane.positions, tilted, 50);
  ASSERT_FALSE(t.normals.empty());
  for (const Vec3f& n : t.normals) {
    EXPECT_NEAR(n.norm(), 1.f, 1e-5f);
    EXPECT_GT(n.z(), 0.97f) << n.transpose();
  }
}

TEST(ThinEvenly, RefusesMismatchedNormalsOrNoBudget) {
  const std::vector<Vec3f> pts(10, Vec3f::Zero()), one(1, Vec3f::UnitZ()), nrm(10, Vec3f::UnitZ());
  EXPECT_THROW(thin_evenly(pts, one, 5), PreconditionError);
  EXPECT_THROW(thin_evenly(pts, nrm, 0), PreconditionError);
  EXPECT_TRUE(thin_evenly({}, {}, 5).positions.empty());
}

}  // namespace
}  // namespace scanmend
