#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/geometry/remove_outliers.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

struct Scores {
  double recall = 0, precision = 0;
};

// Recall: share of the injected outliers that were removed. Precision: share of the removed
// points that were injected outliers.
Scores score(const std::vector<Index>& removed, const std::vector<Index>& injected) {
  std::size_t hits = 0;
  for (const Index i : removed)
    hits += std::binary_search(injected.begin(), injected.end(), i);
  return {double(hits) / double(injected.size()),
          removed.empty() ? 1.0 : double(hits) / double(removed.size())};
}

TEST(RemoveOutliers, StatisticalFindsUniformOutliersAroundASphere) {
  PointCloud cloud = test::sample_sphere(20000);
  test::add_gaussian_noise(cloud, 0.002f, 3);
  const auto injected = test::add_uniform_outliers(cloud, 400, 0.5f, 9);
  KdTree tree(cloud.positions);
  const OutlierResult r = remove_statistical_outliers(tree);
  ASSERT_EQ(r.inliers.size() + r.outliers.size(), cloud.size());
  EXPECT_TRUE(std::is_sorted(r.outliers.begin(), r.outliers.end()));
  const Scores s = score(r.outliers, injected);
  // An outlier that landed within a few spacings of the surface is indistinguishable from
  // noise; the known answer is that every point farther than 8 spacings (0.2) is removed (the
  // outliers themselves inflate the standard deviation, so the cut-off lies near 6 spacings here).
  std::vector<Index> far;
  for (const Index i : injected)
    if (std::abs(cloud.positions[i].norm() - 1.0f) > 0.2f) far.push_back(i);
  const Scores f = score(r.outliers, far);
  std::cout << "statistical (k=16, 2 sigma): removed " << r.outliers.size() << " of "
            << injected.size() << " injected; recall " << s.recall << " (far ones: " << f.recall
            << " of " << far.size() << "), precision " << s.precision << "\n";
  EXPECT_GT(f.recall, 0.99);
  EXPECT_GT(s.recall, 0.8);
  EXPECT_GT(s.precision, 0.95);
}

TEST(RemoveOutliers, StatisticalKeepsANoisySurface) {
  // Without outliers, only the far tail of the score distribution goes at 3 sigma.
  PointCloud sphere = test::sample_sphere(20000);
  test::add_gaussian_noise(sphere, 0.005f, 4);
  KdTree tree(sphere.positions);
  OutlierOptions options;
  options.std_ratio = 3.0f;
  const OutlierResult r = remove_statistical_outliers(tree, options);
  std::cout << "noisy sphere, 3 sigma: removed " << r.outliers.size() << " of " << sphere.size()
            << "\n";
  EXPECT_LT(r.outliers.size(), sphere.size() / 100);
  EXPECT_GT(r.mean_distance, 0.0f);
}

TEST(RemoveOutliers, RadiusFindsIsolatedPoints) {
  PointCloud cloud = test::sample_sphere(20000);
  const auto injected = test::add_uniform_outliers(cloud, 400, 0.5f, 9);
  KdTree tree(cloud.positions);
  RadiusOutlierOptions options;
  options.radius = 0.08f;  // about three spacings of the 20k sphere
  options.min_neighbors = 4;
  const RadiusOutlierResult r = remove_radius_outliers(tree, options);
  ASSERT_EQ(r.inliers.size() + r.outliers.size(), cloud.size());
  const Scores s = score(r.outliers, injected);
  std::cout << "radius (r = 0.08, 4 neighbours): removed " << r.outliers.size() << ", recall "
            << s.recall << ", precision " << s.precision << "\n";
  EXPECT_GT(s.recall, 0.9);
  EXPECT_EQ(s.precision, 1.0);
  EXPECT_GT(r.mean_neighbors, 10.0);
  options.radius = 0;
  EXPECT_THROW(remove_radius_outliers(tree, options), PreconditionError);
}

TEST(RemoveOutliers, TinyClouds) {
  std::vector<Vec3f> one{Vec3f::Zero()};
  KdTree tree(one);
  const OutlierResult r = remove_statistical_outliers(tree);
  EXPECT_EQ(r.inliers, std::vector<Index>{0});
  EXPECT_TRUE(r.outliers.empty());
}

}  // namespace
}  // namespace scanmend
