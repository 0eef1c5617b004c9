// Region growing over the kNN graph (§5.1's "recursive" check) and its renumbered form for the
// selector's many balls (BallGraph): the same points in the same order either way.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"
#include "scanmend/select/ball_graph.h"
#include "scanmend/select/region_grow.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {
namespace {

// Two jittered sheets 0.3 apart (a ball cuts both; only one is reachable over a 6-NN graph),
// in a shuffled order, with exact duplicates (ties at distance 0 in the graph rows).
PointCloud two_sheets() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f);
  PointCloud c;
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        c.positions.emplace_back(0.1f * i + jitter(rng), 0.1f * j + jitter(rng),
                                 0.3f * sheet + jitter(rng) * 0.1f);
  for (Index i = 0; i < 60; ++i)
    c.positions.push_back(c.positions[i * 37]);
  std::shuffle(c.positions.begin(), c.positions.end(), rng);
  return c;
}

TEST(RegionGrow, BallEqualsGrowWithABallTest) {
  const PointCloud c = two_sheets();
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 6);
  RegionGrower a(c.size()), b(c.size());
  for (Index seed = 0; seed < c.size(); seed += 97) {
    const Vec3f center = c.positions[seed];
    const float r = 0.45f;
    std::vector<Index> grown, ball;
    const Index seeds[] = {seed};
    a.grow(
        graph, seeds, [&](Index i) { return (c.positions[i] - center).squaredNorm() <= r * r; },
        grown);
    b.grow_ball(graph, seed, c.positions, center, r, ball);
    EXPECT_EQ(grown, ball);
    // Graph-connected only: the other sheet, 0.3 away and inside the ball, is not reached.
    for (Index i : ball)
      EXPECT_LT(std::abs(c.positions[i].z() - center.z()), 0.1f);
  }
}

TEST(RegionGrow, RenumberedGraphGrowsTheSamePointsInTheSameOrder) {
  const PointCloud c = two_sheets();
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 6);
  const BallGraph renumbered = make_ball_graph(graph, c.positions, tree.leaf_order());
  ASSERT_EQ(renumbered.size(), c.size());
  RegionGrower a(c.size()), b(c.size());
  std::size_t total = 0;
  for (const float r : {0.05f, 0.3f, 0.8f, 10.f})
    for (Index seed = 0; seed < c.size(); seed += 31) {
      // The centre need not be the seed (nor inside the ball: then nothing is grown).
      const Vec3f center = c.positions[seed] + Vec3f(0.02f, -0.01f, 0.f);
      std::vector<Index> plain = {7}, fast = {7};  // appended to, not replaced
      a.grow_ball(graph, seed, c.positions, center, r, plain);
      b.grow_ball(renumbered, renumbered.renumbered[seed], center, r, fast);
      ASSERT_EQ(fast.size(), plain.size());
      for (std::size_t j = 1; j < fast.size(); ++j)
        fast[j] = renumbered.original[fast[j]];
      ASSERT_EQ(plain, fast) << "seed " << seed << " radius " << r;
      for (std::size_t j = 1; j < fast.size(); ++j)
        ASSERT_EQ(renumbered.positions[renumbered.renumbered[fast[j]]], c.positions[fast[j]]);
      total += plain.size();
      // Interleaved grow() calls share the grower's marks.
      if (seed % 2 == 0) {
        std::vector<Index> any;
        const Index seeds[] = {seed};
        b.grow(
            graph, seeds, [](Index) { return true; }, any);
        EXPECT_GE(any.size(), 1600u);  // the seed's whole sheet (with its duplicates)
        EXPECT_LE(any.size(), 1660u);
      }
    }
  EXPECT_GT(total, 10 * c.size());  // the balls were not trivially small
}

TEST(RegionGrow, BallGraphNeedsAPermutation) {
  const PointCloud c = two_sheets();
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 6);
  std::vector<Index> order(tree.leaf_order().begin(), tree.leaf_order().end());
  order[1] = order[0];
  EXPECT_THROW(make_ball_graph(graph, c.positions, order), PreconditionError);
  order.pop_back();
  EXPECT_THROW(make_ball_graph(graph, c.positions, order), PreconditionError);
}

}  // namespace
}  // namespace scanmend
