// ICP and coloured ICP on patches of real scans, moved by a known motion, must be put back:
// geometry on the bunny (curved, no normals in the file), colour on the chameleon (real vertex
// colours).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "scanmend/align/colored_icp.h"
#include "scanmend/align/icp.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/io/read_point_cloud.h"
#include "scanmend/spatial/spacing.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

std::pair<float, float> transform_error(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) {
  const Eigen::Matrix3f R = a.topLeftCorner<3, 3>() * b.topLeftCorner<3, 3>().transpose();
  const float angle = std::acos(std::clamp((R.trace() - 1.f) / 2.f, -1.f, 1.f));
  return {angle, (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm()};
}

// 3° about a skew axis and (1, −0.7, 0.5) spacings.
Eigen::Matrix4f small_motion(float spacing) {
  Eigen::Matrix4f M = Eigen::Matrix4f::Identity();
  M.topLeftCorner<3, 3>() =
      Eigen::AngleAxisf(3 * std::numbers::pi_v<float> / 180, Vec3f(0.2f, 1, 0.3f).normalized())
          .matrix();
  M.topRightCorner<3, 1>() = Vec3f(1, -0.7f, 0.5f) * spacing;
  return M;
}

// The points within `radius` of the point a third of the way through the cloud.
std::vector<Index> ball(const KdTree& tree, float radius) {
  std::vector<Neighbor> found;
  tree.radius(tree.points()[tree.size() / 3], radius, found);
  std::vector<Index> out;
  for (const Neighbor& nb : found)
    out.push_back(nb.index);
  return out;
}

TEST(AlignRealScan, IcpPutsBackABunnyPatch) {
  SCANMEND_REQUIRE_DATA(path, "bunny_closed.ply");
  const PointCloud cloud = read_point_cloud(path).cloud;
  const KdTree tree(cloud.positions);
  const float spacing = estimate_spacing(tree).median_kth;
  std::vector<Vec3f> patch;
  for (const Index i : ball(tree, 20 * spacing))
    patch.push_back(cloud.positions[i]);
  ASSERT_GT(patch.size(), 300u);
  const Eigen::Matrix4f M = small_motion(spacing);
  const std::vector<Vec3f> source = transform_points(M.inverse(), patch);
  IcpOptions opt;
  opt.max_correspondence_distance = 5 * spacing;
  opt.convergence.max_iterations = 100;
  const RegistrationResult r = icp(source, tree, Eigen::Matrix4f::Identity(), opt);
  const auto [angle, shift] = transform_error(r.transformation, M);
  std::printf("bunny, %zu-point patch: %d iterations, error %.2e rad, %.3f spacings\n",
              patch.size(), r.iterations, angle, shift / spacing);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(angle, 1e-3f);
  EXPECT_LT(shift, 0.05f * spacing);
  EXPECT_GT(r.fitness, 0.99);
}

TEST(AlignRealScan, ColoredIcpPutsBackAChameleonPatch) {
  SCANMEND_REQUIRE_DATA(path, "chameleon_rgb.ply");
  const PointCloud cloud = read_point_cloud(path).cloud;
  ASSERT_TRUE(cloud.has_colors());
  const KdTree tree(cloud.positions);
  const float spacing = estimate_spacing(tree).median_kth;
  std::vector<Vec3f> patch, patch_colors;
  for (const Index i : ball(tree, 12 * spacing)) {
    patch.push_back(cloud.positions[i]);
    patch_colors.push_back(cloud.colors[i]);
  }
  ASSERT_GT(patch.size(), 200u);
  const Eigen::Matrix4f M = small_motion(spacing);
  const std::vector<Vec3f> source = transform_points(M.inverse(), patch);
  ColoredIcpOptions opt;
  opt.max_correspondence_distance = 5 * spacing;
  opt.convergence.max_iterations = 100;
  const RegistrationResult r = colored_icp(source, patch_colors, cloud.positions, cloud.colors,
                                           Eigen::Matrix4f::Identity(), opt);
  const auto [angle, shift] = transform_error(r.transformation, M);
  std::printf(
      "chameleon, %zu-point patch: coloured ICP %d iterations, error %.2e rad, %.3f "
      "spacings, colour RMSE %.4f\n",
      patch.size(), r.iterations, angle, shift / spacing, r.color_rmse);
  EXPECT_LT(angle, 1e-3f);
  EXPECT_LT(shift, 0.05f * spacing);
  EXPECT_LT(r.color_rmse, 1e-3);
}

}  // namespace
}  // namespace scanmend
