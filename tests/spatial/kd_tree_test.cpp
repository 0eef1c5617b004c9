#include <algorithm>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"
#include "scanmend/spatial/kd_tree.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

std::vector<Index> brute_force_knn(const std::vector<Vec3f>& pts, const Vec3f& q, std::size_t k) {
  std::vector<Index> idx(pts.size());
  for (Index i = 0; i < idx.size(); ++i)
    idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](Index a, Index b) {
    const float da = (pts[a] - q).squaredNorm(), db = (pts[b] - q).squaredNorm();
    return da < db || (da == db && a < b);
  });
  idx.resize(std::min(k, idx.size()));
  return idx;
}

TEST(KdTree, KnnMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3f> pts(3000);
  for (auto& p : pts)
    p = Vec3f(u(rng), u(rng), u(rng));
  KdTree tree(pts);
  std::vector<Neighbor> nn;
  for (int t = 0; t < 50; ++t) {
    const Vec3f q(u(rng), u(rng), u(rng));
    ASSERT_EQ(tree.knn(q, 16, nn), 16u);
    const auto expected = brute_force_knn(pts, q, 16);
    for (std::size_t i = 0; i < 16; ++i)
      EXPECT_EQ(nn[i].index, expected[i]);
    EXPECT_EQ(tree.nearest(q).index, expected[0]);
  }
}

TEST(KdTree, KnnBreaksTiesByIndex) {
  // Four points at the same distance from the origin.
  std::vector<Vec3f> pts{Vec3f(0, 1, 0), Vec3f(1, 0, 0), Vec3f(0, -1, 0), Vec3f(-1, 0, 0)};
  KdTree tree(pts);
  std::vector<Neighbor> nn;
  ASSERT_EQ(tree.knn(Vec3f::Zero(), 4, nn), 4u);
  for (Index i = 0; i < 4; ++i)
    EXPECT_EQ(nn[i].index, i);
}

TEST(KdTree, RadiusFindsExactlyThePointsInside) {
  PointCloud s = test::sample_sphere(5000);
  KdTree tree(s.positions);
  std::vector<Neighbor> found;
  const Vec3f q(0, 0, 1);
  tree.radius(q, 0.3f, found);
  std::size_t expected = 0;
  for (const auto& p : s.positions)
    expected += (p - q).norm() <= 0.3f;
  EXPECT_EQ(found.size(), expected);
  for (std::size_t i = 1; i < found.size(); ++i)
    EXPECT_LE(found[i - 1].sq_distance, found[i].sq_distance);
}

TEST(KdTree, SmallAndEmptyInputs) {
  std::vector<Vec3f> none;
  KdTree empty(none);
  std::vector<Neighbor> nn;
  EXPECT_EQ(empty.knn(Vec3f::Zero(), 5, nn), 0u);
  EXPECT_EQ(empty.radius(Vec3f::Zero(), 1.f, nn), 0u);
  std::vector<Vec3f> two{Vec3f(0, 0, 0), Vec3f(1, 0, 0)};
  KdTree small(two);
  EXPECT_EQ(small.knn(Vec3f::Zero(), 5, nn), 2u);
}

TEST(KdTree, RefusesPointsWhoseSquaredDistancesOverflow) {
  std::vector<Vec3f> far{Vec3f(0, 0, 0), Vec3f(1e30f, 0, 0)};
  EXPECT_THROW(KdTree{far}, PreconditionError);
  std::vector<Vec3f> nan{Vec3f(0, 0, 0), Vec3f(0, std::numeric_limits<float>::quiet_NaN(), 0)};
  EXPECT_THROW(KdTree{nan}, PreconditionError);
  std::vector<Vec3f> edge{Vec3f(0, 0, 0), Vec3f(kMaxCoordinate, 0, 0)};
  EXPECT_EQ(KdTree(edge).nearest(Vec3f(1e17f, 0, 0)).index, 0u);
}

}  // namespace
}  // namespace scanmend
