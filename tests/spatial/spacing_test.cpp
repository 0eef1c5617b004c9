#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

TEST(Spacing, RegularGridHasTheKnownAnswer) {
  // On a square grid of spacing h, every interior point has 4 neighbours at h and the next 4 at
  // h·√2, so the 6th neighbour is at h·√2. Only the 4 % of points on the border differ.
  const float h = 0.01f;
  PointCloud grid = test::sample_height_field(100, 100, h, [](float, float) { return 0.0f; });
  KdTree tree(grid.positions);
  const SpacingStats s = estimate_spacing(tree);
  EXPECT_EQ(s.k, 6u);
  EXPECT_EQ(s.samples, grid.size());
  EXPECT_NEAR(s.mean_nn, h, 1e-6);
  EXPECT_NEAR(s.median_nn, h, 1e-6);
  EXPECT_NEAR(s.median_kth, h * std::sqrt(2.0f), 1e-6);
  EXPECT_NEAR(s.p90_kth, h * std::sqrt(2.0f), 1e-6);

  SpacingOptions fourth;
  fourth.k = 4;
  EXPECT_NEAR(estimate_spacing(tree, fourth).median_kth, h, 1e-6);
}

TEST(Spacing, SubsamplesDeterministically) {
  PointCloud sphere = test::sample_sphere(30000);
  KdTree tree(sphere.positions);
  SpacingOptions options;
  options.max_samples = 2000;
  const SpacingStats a = estimate_spacing(tree, options);
  const SpacingStats b = estimate_spacing(tree, options);
  EXPECT_EQ(a.samples, 2000u);
  EXPECT_EQ(a.mean_nn, b.mean_nn);
  EXPECT_EQ(a.median_kth, b.median_kth);
  // Fibonacci points are about sqrt(4π/n) apart; the subsample agrees with the full set.
  options.max_samples = 1000000;
  const SpacingStats full = estimate_spacing(tree, options);
  EXPECT_EQ(full.samples, sphere.size());
  EXPECT_NEAR(a.median_kth, full.median_kth, 0.02 * full.median_kth);
  EXPECT_NEAR(full.median_kth, std::sqrt(4 * std::numbers::pi / 30000.0), 0.25 * full.median_kth);
  EXPECT_LE(full.median_nn, full.median_kth);
  EXPECT_LE(full.median_kth, full.p90_kth);
}

TEST(Spacing, FromAKnnGraphEqualsFromTheTree) {
  // The detector reads the spacing off the graph it has built anyway: same sampled points, same
  // distances, so the same figures bit for bit, also when the cloud is subsampled.
  PointCloud sphere = test::sample_sphere(5000);
  test::add_gaussian_noise(sphere, 0.002f, 3);
  KdTree tree(sphere.positions);
  const KnnGraph graph = build_knn_graph(tree, 8);
  for (const std::size_t max_samples : {std::size_t(1000), std::size_t(100000)}) {
    SpacingOptions options;
    options.max_samples = max_samples;
    const SpacingStats a = estimate_spacing(tree, options);
    const SpacingStats b = estimate_spacing(graph, options);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.mean_nn, b.mean_nn);
    EXPECT_EQ(a.median_nn, b.median_nn);
    EXPECT_EQ(a.median_kth, b.median_kth);
    EXPECT_EQ(a.p90_kth, b.p90_kth);
  }
  SpacingOptions deeper;
  deeper.k = 12;  // rows of 8 cannot give the 12th neighbour
  EXPECT_THROW(estimate_spacing(graph, deeper), PreconditionError);
}

TEST(Spacing, TinyClouds) {
  std::vector<Vec3f> one{Vec3f::Zero()};
  EXPECT_EQ(estimate_spacing(KdTree(one)).samples, 0u);
  std::vector<Vec3f> three{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 2, 0)};
  const SpacingStats s = estimate_spacing(KdTree(three));
  EXPECT_EQ(s.k, 2u);
  EXPECT_EQ(s.samples, 3u);
  EXPECT_FLOAT_EQ(s.median_nn, 1.0f);
  EXPECT_FLOAT_EQ(s.median_kth, std::sqrt(5.0f));  // 2nd neighbours: 2, √5, √5
}

}  // namespace
}  // namespace scanmend
