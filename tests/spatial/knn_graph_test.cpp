#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/spatial/knn_graph.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

std::vector<Vec3f> random_points(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3f> pts(n);
  for (auto& p : pts)
    p = Vec3f(u(rng), u(rng), u(rng));
  return pts;
}

TEST(KnnGraph, MatchesBruteForce) {
  const auto pts = random_points(2000, 11);
  KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 16);
  ASSERT_EQ(graph.k, 16u);
  ASSERT_EQ(graph.size(), pts.size());
  std::vector<Index> order(pts.size());
  for (Index i = 0; i < pts.size(); ++i) {
    std::iota(order.begin(), order.end(), Index(0));
    std::partial_sort(order.begin(), order.begin() + 17, order.end(), [&](Index a, Index b) {
      const float da = (pts[a] - pts[i]).squaredNorm(), db = (pts[b] - pts[i]).squaredNorm();
      return da < db || (da == db && a < b);
    });
    ASSERT_EQ(order[0], i);  // random floats: no duplicates, so the point itself comes first
    const auto nb = graph.neighbors(i);
    const auto d2 = graph.sq_distances_of(i);
    for (std::size_t j = 0; j < 16; ++j) {
      ASSERT_EQ(nb[j], order[j + 1]) << "point " << i << " rank " << j;
      ASSERT_FLOAT_EQ(d2[j], (pts[nb[j]] - pts[i]).squaredNorm());
    }
  }
}

TEST(KnnGraph, IdenticalForAnyThreadCount) {
  // A sphere with exact duplicates and equidistant ties stresses the tie-breaking.
  PointCloud s = test::sample_sphere(20000);
  for (Index i = 0; i < 500; ++i)
    s.positions.push_back(s.positions[i * 7]);
  KdTree tree(s.positions);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const KnnGraph one = build_knn_graph(tree, 16);
  omp_set_num_threads(2);
  const KnnGraph two = build_knn_graph(tree, 16);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.indices, two.indices);
  EXPECT_EQ(one.sq_distances, two.sq_distances);
}

TEST(KnnGraph, ExcludesSelfAndKeepsDuplicatesAsNeighbours) {
  std::vector<Vec3f> pts{Vec3f(0, 0, 0), Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(3, 0, 0)};
  KdTree tree(pts);
  const KnnGraph graph = build_knn_graph(tree, 2);
  ASSERT_EQ(graph.k, 2u);
  for (Index i = 0; i < pts.size(); ++i)
    for (const Index j : graph.neighbors(i))
      EXPECT_NE(j, i);
  EXPECT_EQ(graph.neighbors(0)[0], 1u);
  EXPECT_EQ(graph.sq_distances_of(0)[0], 0.0f);
  EXPECT_EQ(graph.neighbors(1)[0], 0u);
  EXPECT_EQ(graph.neighbors(3)[0], 2u);
  EXPECT_EQ(graph.sq_distances_of(3)[1], 9.0f);
}

TEST(KnnGraph, ReducesKForTinyClouds) {
  std::vector<Vec3f> none;
  EXPECT_EQ(build_knn_graph(KdTree(none), 16).k, 0u);
  std::vector<Vec3f> one{Vec3f(1, 2, 3)};
  const KnnGraph g1 = build_knn_graph(KdTree(one), 16);
  EXPECT_EQ(g1.k, 0u);
  EXPECT_EQ(g1.size(), 0u);
  const auto pts = random_points(5, 2);
  KdTree tree(pts);
  const KnnGraph g = build_knn_graph(tree, 16);
  ASSERT_EQ(g.k, 4u);
  for (Index i = 0; i < 5; ++i) {
    auto nb = std::vector<Index>(g.neighbors(i).begin(), g.neighbors(i).end());
    nb.push_back(i);
    std::sort(nb.begin(), nb.end());
    EXPECT_EQ(nb, (std::vector<Index>{0, 1, 2, 3, 4}));  // everyone else, once
  }
}

TEST(KnnGraph, ReportsProgressUpToOne) {
  const auto pts = random_points(70000, 5);
  KdTree tree(pts);
  std::vector<double> seen;
  build_knn_graph(tree, 4, [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "knn graph");
    seen.push_back(f);
  });
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
}

TEST(KdTree, LeafOrderIsAPermutation) {
  const auto pts = random_points(3000, 9);
  KdTree tree(pts);
  std::vector<Index> order(tree.leaf_order().begin(), tree.leaf_order().end());
  std::sort(order.begin(), order.end());
  for (Index i = 0; i < order.size(); ++i)
    ASSERT_EQ(order[i], i);
}

}  // namespace
}  // namespace scanmend
