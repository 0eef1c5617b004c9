#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>

#include "scanmend/align/colored_icp.h"
#include "scanmend/align/icp.h"
#include "scanmend/align/initial_alignment.h"
#include "scanmend/align/rigid_transform.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr float kSpacing = 0.025f;  // the bumpy patch: 41 × 41 points over 1 × 1

float bumps(float x, float y) {
  return 0.15f * std::sin(4 * x + 1) * std::cos(3 * y) + 0.1f * std::sin(7 * x * y);
}

PointCloud bumpy_patch(int n = 41, float spacing = kSpacing) {
  return test::sample_height_field(n, n, spacing, bumps);
}

Eigen::Matrix4f motion(float degrees, const Vec3f& axis, const Vec3f& translation) {
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  T.topLeftCorner<3, 3>() =
      Eigen::AngleAxisf(degrees * std::numbers::pi_v<float> / 180, axis.normalized()).matrix();
  T.topRightCorner<3, 1>() = translation;
  return T;
}

// Rotation angle (radians) and translation distance between two transforms.
std::pair<float, float> transform_error(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) {
  const Eigen::Matrix3f R = a.topLeftCorner<3, 3>() * b.topLeftCorner<3, 3>().transpose();
  const float angle = std::acos(std::clamp((R.trace() - 1.f) / 2.f, -1.f, 1.f));
  return {angle, (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm()};
}

TEST(RigidMotion, ClosedFormRecoversAKnownMotion) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3f> src(50);
  for (auto& p : src)
    p = Vec3f(u(rng), u(rng), u(rng));
  const Eigen::Matrix4f M = motion(73, Vec3f(1, 2, -1), Vec3f(3, -1, 0.5f));
  const std::vector<Vec3f> dst = transform_points(M, src);
  const Eigen::Matrix4f T = estimate_rigid_motion(src, dst).cast<float>();
  const auto [angle, shift] = transform_error(T, M);
  EXPECT_LT(angle, 1e-5f);
  EXPECT_LT(shift, 1e-5f);
  EXPECT_NEAR((T.block(0, 0, 3, 3).determinant()), 1.f, 1e-5f);
}

TEST(RigidMotion, MirrorTransformReflects) {
  const Eigen::Matrix4f M = mirror_transform(Vec3f(1, 0, 0), Vec3f(1, 0, 0));
  const std::vector<Vec3f> p = transform_points(M, std::vector<Vec3f>{Vec3f(3, 2, 1)});
  EXPECT_TRUE(p[0].isApprox(Vec3f(-1, 2, 1)));
  EXPECT_NEAR((M.block(0, 0, 3, 3).determinant()), -1.f, 1e-6f);
}

// Source = the target moved by M⁻¹ (same samples). Point-to-plane ICP must find M to float
// precision from 20° and 10 % of the size away. Point-to-point ICP stalls at a fixed point where
// nearest samples are not the true partners, a fraction of the spacing away (measured: RMSE
// 0.4 spacing at this and at half this spacing), but finishes exactly from close by.
TEST(Icp, RecoversKnownMotionOfABumpyPatch) {
  const PointCloud target = bumpy_patch();
  const Eigen::Matrix4f M = motion(20, Vec3f(0.3f, -0.5f, 1), Vec3f(0.1f, -0.05f, 0.03f));
  const std::vector<Vec3f> source = transform_points(M.inverse(), target.positions);
  KdTree tree(target.positions);
  IcpOptions opt;
  opt.convergence.max_iterations = 200;
  opt.metric = IcpMetric::PointToPlane;
  const RegistrationResult r = icp(source, tree, Eigen::Matrix4f::Identity(), opt, target.normals);
  const auto [angle, shift] = transform_error(r.transformation, M);
  std::printf("point-to-plane: %d iterations, rotation error %.2e rad, translation error %.2e\n",
              r.iterations, angle, shift);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(angle, 1e-4f);
  EXPECT_LT(shift, 1e-4f);
  EXPECT_DOUBLE_EQ(r.fitness, 1.0);
  EXPECT_LT(r.inlier_rmse, 1e-4);

  opt.metric = IcpMetric::PointToPoint;
  const RegistrationResult far = icp(source, tree, Eigen::Matrix4f::Identity(), opt);
  const auto [far_angle, far_shift] = transform_error(far.transformation, M);
  std::printf(
      "point-to-point from 20 deg: %d iterations, rotation error %.2e rad, translation "
      "error %.2e, RMSE %.4f\n",
      far.iterations, far_angle, far_shift, far.inlier_rmse);
  EXPECT_LT(far.inlier_rmse, 0.5 * kSpacing);
  EXPECT_LT(far_angle, 0.1f);
  // From 2° and 1 % of the size, the nearest samples are the true partners.
  const Eigen::Matrix4f start = M * motion(2, Vec3f(1, 1, 0), Vec3f(0.01f, 0, 0.005f));
  const RegistrationResult near = icp(source, tree, start, opt);
  const auto [near_angle, near_shift] = transform_error(near.transformation, M);
  std::printf(
      "point-to-point from 2 deg: %d iterations, rotation error %.2e rad, translation "
      "error %.2e\n",
      near.iterations, near_angle, near_shift);
  EXPECT_TRUE(near.converged);
  EXPECT_LT(near_angle, 1e-4f);
  EXPECT_LT(near_shift, 1e-4f);
}

// Source sampled on a different grid of the same surface: exact pairs do not exist, so the
// accuracy is bounded by the sampling; point-to-plane slides along the surface and does better.
TEST(Icp, RecoversMotionAcrossDifferentSamplings) {
  const PointCloud target = bumpy_patch();
  PointCloud other = test::sample_height_field(
      33, 33, 0.0297f, [](float x, float y) { return bumps(x + 0.006f, y + 0.011f); });
  for (auto& p : other.positions)
    p += Vec3f(0.006f, 0.011f, 0);
  const Eigen::Matrix4f M = motion(15, Vec3f(1, 0.2f, 0.4f), Vec3f(-0.08f, 0.06f, 0.05f));
  const std::vector<Vec3f> source = transform_points(M.inverse(), other.positions);
  KdTree tree(target.positions);
  for (IcpMetric metric : {IcpMetric::PointToPoint, IcpMetric::PointToPlane}) {
    IcpOptions opt;
    opt.metric = metric;
    opt.convergence.max_iterations = 200;
    const RegistrationResult r =
        icp(source, tree, Eigen::Matrix4f::Identity(), opt, target.normals);
    const auto [angle, shift] = transform_error(r.transformation, M);
    std::printf(
        "%s: %d iterations, rotation error %.2e rad, translation error %.2e (spacing %.3f)\n",
        metric == IcpMetric::PointToPoint ? "point-to-point" : "point-to-plane", r.iterations,
        angle, shift, kSpacing);
    EXPECT_TRUE(r.converged);
    if (metric == IcpMetric::PointToPoint) {
      EXPECT_LT(angle, 0.05f);  // the sampling-limited fixed point (see above)
      EXPECT_LT(shift, 0.5f * kSpacing);
    } else {
      EXPECT_LT(angle, 0.002f);
      EXPECT_LT(shift, 0.05f * kSpacing);
    }
  }
}

// The user mirrored the patch: the initial transform has det −1 and ICP must keep the mirror
// while it fixes the remaining rotation and translation.
TEST(Icp, RefinesAroundAMirroredInitialTransform) {
  const PointCloud target = bumpy_patch();
  const Eigen::Matrix4f mirror = mirror_transform(Vec3f(0.5f, 0.5f, 0), Vec3f(1, 0, 0));
  const Eigen::Matrix4f M = motion(10, Vec3f(0, 0.3f, 1), Vec3f(0.05f, 0.02f, -0.02f)) * mirror;
  const std::vector<Vec3f> source = transform_points(M.inverse(), target.positions);
  KdTree tree(target.positions);
  IcpOptions opt;
  opt.convergence.max_iterations = 200;
  opt.metric = IcpMetric::PointToPlane;
  const RegistrationResult r = icp(source, tree, mirror, opt, target.normals);
  const auto [angle, shift] = transform_error(r.transformation, M);
  EXPECT_NEAR((r.transformation.block(0, 0, 3, 3).determinant()), -1.f, 1e-5f);
  EXPECT_LT(angle, 1e-4f);
  EXPECT_LT(shift, 1e-4f);
}

// Each side has a part the other lacks (half of each overlaps): the distance cap and trimming
// keep the non-overlapping points from dragging the source.
TEST(Icp, HandlesPartialOverlap) {
  const PointCloud patch = bumpy_patch();
  std::vector<Vec3f> target, target_normals, part;
  for (std::size_t i = 0; i < patch.size(); ++i) {
    const Vec3f& p = patch.positions[i];
    if (p.x() >= 0.25f) {
      target.push_back(p);
      target_normals.push_back(patch.normals[i]);
    }
    if (p.x() <= 0.75f) part.push_back(p);
  }
  const Eigen::Matrix4f M = motion(8, Vec3f(0.2f, 1, 0.5f), Vec3f(0.04f, -0.03f, 0.02f));
  const std::vector<Vec3f> source = transform_points(M.inverse(), part);
  KdTree tree(target);
  IcpOptions plain;
  plain.convergence.max_iterations = 200;
  plain.metric = IcpMetric::PointToPlane;
  const auto [plain_angle, plain_shift] = transform_error(
      icp(source, tree, Eigen::Matrix4f::Identity(), plain, target_normals).transformation, M);
  IcpOptions robust = plain;
  robust.max_correspondence_distance = 3 * kSpacing;
  robust.trim_fraction = 0.9f;
  const RegistrationResult r =
      icp(source, tree, Eigen::Matrix4f::Identity(), robust, target_normals);
  const auto [angle, shift] = transform_error(r.transformation, M);
  std::printf("partial overlap: plain error %.2e rad %.2e; robust %.2e rad %.2e, fitness %.3f\n",
              plain_angle, plain_shift, angle, shift, r.fitness);
  EXPECT_GT(plain_shift, 0.2f * kSpacing);  // without rejection the motion is biased
  EXPECT_LT(angle, 1e-3f);
  EXPECT_LT(shift, 0.02f * kSpacing);
  // Half the source overlaps, plus the strip within the distance cap beyond the target's edge.
  EXPECT_GT(r.fitness, 0.5 / 0.75);
  EXPECT_LT(r.fitness, 0.6 / 0.75);
}

// A flat plane with a colour pattern, the copy shifted within the plane: geometry is already
// perfectly aligned so geometric ICP cannot see the shift; coloured ICP must find it.
TEST(ColoredIcp, ResolvesAnInPlaneShiftGeometryCannotSee) {
  auto pattern = [](float x, float y) {
    const float a = 2 * std::numbers::pi_v<float> * x / 0.6f,
                b = 2 * std::numbers::pi_v<float> * y / 0.6f;
    return Vec3f(0.5f + 0.4f * std::sin(a), 0.5f + 0.4f * std::sin(b),
                 0.5f + 0.2f * (std::cos(a) + std::cos(b)));
  };
  const float h = 0.02f;
  PointCloud target = test::sample_height_field(61, 61, h, [](float, float) { return 0.f; });
  for (const auto& p : target.positions)
    target.colors.push_back(pattern(p.x(), p.y()));
  // The copy: a disc of the same surface on a rotated, offset grid, moved in-plane by `shift`.
  const Vec3f shift(0.05f, -0.03f, 0);
  std::vector<Vec3f> source, source_colors;
  const float c = std::cos(0.3f), s = std::sin(0.3f);
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const Vec3f p(0.6f + h * (c * i - s * j) + 0.004f, 0.6f + h * (s * i + c * j) + 0.007f, 0);
      if ((p - Vec3f(0.6f, 0.6f, 0)).norm() > 0.35f) continue;
      source.push_back(p - shift);
      source_colors.push_back(pattern(p.x(), p.y()));
    }
  const Eigen::Matrix4f M = motion(0, Vec3f::UnitZ(), shift);
  KdTree tree(target.positions);
  const RegistrationResult geometric = icp(source, tree);
  const auto [g_angle, g_shift] = transform_error(geometric.transformation, M);
  const RegistrationResult colored =
      colored_icp(source, source_colors, target.positions, target.colors);
  const auto [c_angle, c_shift] = transform_error(colored.transformation, M);
  std::printf(
      "in-plane shift %.3f: geometric ICP error %.4f, coloured ICP error %.4f (%.2e rad),"
      " %d iterations, colour RMSE %.4f\n",
      shift.norm(), g_shift, c_shift, c_angle, colored.iterations, colored.color_rmse);
  EXPECT_GT(g_shift, 0.9f * shift.norm());
  EXPECT_LT(c_shift, 0.15f * h);
  EXPECT_LT(c_angle, 2e-3f);
  // Not 0: the copy's grid differs, so partners sit up to half a spacing apart on the pattern.
  EXPECT_LT(colored.color_rmse, 0.04);
}

// A large, arbitrary motion (150° about the normal, 35° tilt) is out of ICP's reach; the
// principal frames plus the normal flip check bring it close enough for ICP to finish.
TEST(InitialAlignment, BringsALargeMotionWithinReachOfIcp) {
  const PointCloud target = bumpy_patch();
  const Eigen::Matrix4f M = motion(35, Vec3f(1, 0, 0), Vec3f(0.4f, -0.2f, 0.3f)) *
                            motion(150, Vec3f(0, 0, 1), Vec3f::Zero());
  const Eigen::Matrix4f Minv = M.inverse();
  const std::vector<Vec3f> source = transform_points(Minv, target.positions);
  const std::vector<Vec3f> source_normals = transform_normals(Minv, target.normals);
  KdTree tree(target.positions);
  const InitialAlignmentResult init =
      initial_alignment(source, source_normals, tree, target.normals);
  EXPECT_TRUE(init.normals_agree);
  EXPECT_FALSE(init.reflected);
  IcpOptions opt;
  opt.convergence.max_iterations = 200;
  const RegistrationResult r = icp(source, tree, init.transformation, opt);
  const auto [angle, shift] = transform_error(r.transformation, M);
  std::printf("initial alignment: rms %.4f over %d candidates; after ICP %.2e rad %.2e\n",
              init.rms_distance, init.candidates, angle, shift);
  EXPECT_LT(angle, 1e-4f);
  EXPECT_LT(shift, 1e-4f);
}

// Without the normal check, a nearly flat patch fits about as well upside down; the check must
// keep the copy's normals on the target's side.
TEST(InitialAlignment, NormalCheckRejectsATurnedOverCopy) {
  PointCloud target = test::sample_height_field(
      41, 31, kSpacing, [](float x, float y) { return 0.01f * std::sin(3 * x) * std::cos(2 * y); });
  KdTree tree(target.positions);
  const InitialAlignmentResult init =
      initial_alignment(target.positions, target.normals, tree, target.normals);
  EXPECT_TRUE(init.normals_agree);
  const std::vector<Vec3f> n = transform_normals(init.transformation, target.normals);
  double agreement = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    agreement += n[i].dot(target.normals[i]);
  EXPECT_GT(agreement / double(n.size()), 0.9);
}

TEST(Icp, DeterministicAcrossThreadCounts) {
  const PointCloud target = bumpy_patch();
  const Eigen::Matrix4f M = motion(12, Vec3f(0.3f, -0.5f, 1), Vec3f(0.05f, -0.05f, 0.03f));
  const std::vector<Vec3f> source = transform_points(M.inverse(), target.positions);
  KdTree tree(target.positions);
  IcpOptions opt;
  opt.trim_fraction = 0.8f;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const RegistrationResult a = icp(source, tree, Eigen::Matrix4f::Identity(), opt);
  omp_set_num_threads(3);
  const RegistrationResult b = icp(source, tree, Eigen::Matrix4f::Identity(), opt);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.transformation, b.transformation);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inlier_rmse, b.inlier_rmse);
}

}  // namespace
}  // namespace scanmend
