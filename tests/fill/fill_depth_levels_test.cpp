// A depth frame whose depths are quantised (a sensor's integer depths): the fill follows the
// surface under the steps and puts its new points on the frame's levels (docs/fill.md,
// "Session 11: a depth frame's depth levels").
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/core/hash_random.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr int kWidth = 120, kHeight = 100;
constexpr float kPitch = 1.0f / 200.0f;
// The wall's points are about 0.011 apart: steps of 0.7 of that, as the Kinect frame's near its
// holes (0.74–1.3 rim spacings).
constexpr float kStep = 0.008f;

bool in_dropout(int col, int row) {
  return std::hypot(float(col - 60), float(row - 50)) < 11.0f;
}

// A wall leaning away from the camera, 2 m away: z = 2 + 0.6 x.
float wall_depth(int col, int row) {
  const Vec3f d = test::depth_frame_ray(kWidth, kHeight, kPitch, float(col), float(row));
  return 2.0f / (1.0f - 0.6f * d.x());
}

float quantised(float z) {
  return kStep * std::round(z / kStep);
}

// The sensor's depth noise, a third of a step (deterministic per pixel), before it stores the
// depth: quantised without it, a tilted plane's steps alias into a pattern no fit undoes.
float noise(int col, int row) {
  const std::size_t i = std::size_t(row) * kWidth + std::size_t(col);
  const double u1 = 1.0 - unit_hash(2 * i), u2 = unit_hash(2 * i + 1);
  return 0.33f * kStep *
         float(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
}

PointCloud quantised_wall() {
  return test::sample_depth_frame(
      kWidth, kHeight, kPitch,
      [](int c, int r) { return quantised(wall_depth(c, r) + noise(c, r)); },
      [](int c, int r) { return !in_dropout(c, r); });
}

// A wall turned about both image axes, so that no two pixels share a depth.
PointCloud continuous_wall() {
  return test::sample_depth_frame(
      kWidth, kHeight, kPitch,
      [](int c, int r) {
        const Vec3f d = test::depth_frame_ray(kWidth, kHeight, kPitch, float(c), float(r));
        return 2.0f / (1.0f - 0.6f * d.x() - 0.3f * d.y());
      },
      [](int c, int r) { return !in_dropout(c, r); });
}

/// The pixel (col, row) of a point of the frame.
std::pair<int, int> pixel_of(const Vec3f& p) {
  return {int(std::lround(p.x() / p.z() / kPitch + 0.5f * kWidth)),
          int(std::lround(p.y() / p.z() / kPitch + 0.5f * kHeight))};
}

// The dropout as the detector describes it: the frame's points next to an empty pixel.
HoleDetectionResult dropout_hole(const PointCloud& frame) {
  HoleDetectionResult holes;
  Hole hole;
  hole.id = 0;
  for (Index i = 0; i < frame.size(); ++i) {
    const auto [c, r] = pixel_of(frame.positions[i]);
    if (in_dropout(c + 1, r) || in_dropout(c - 1, r) || in_dropout(c, r + 1) ||
        in_dropout(c, r - 1))
      hole.boundary.push_back(i);
  }
  Vec3f center = Vec3f::Zero();
  for (Index i : hole.boundary)
    center += frame.positions[i];
  hole.center = center / float(hole.boundary.size());
  for (Index i : hole.boundary)
    hole.radius = std::max(hole.radius, (frame.positions[i] - hole.center).norm());
  holes.holes.push_back(hole);
  holes.spacing = estimate_spacing(KdTree(frame.positions)).median_kth;
  return holes;
}

struct DepthScore {
  double on_true_level = 0;  // share of new points at the depth the sensor stores there
  double mean_error = 0;     // mean |z − the wall's z| over the step
};

DepthScore score(const FillResult& fill) {
  DepthScore s;
  for (const Vec3f& p : fill.added.positions) {
    const auto [c, r] = pixel_of(p);
    s.on_true_level += std::abs(p.z() - quantised(wall_depth(c, r))) < 1e-4f * p.z();
    s.mean_error += std::abs(p.z() - wall_depth(c, r)) / kStep;
  }
  s.on_true_level /= double(fill.added.size());
  s.mean_error /= double(fill.added.size());
  return s;
}

TEST(FillDepthLevels, AQuantisedFrameIsFilledOnTheLevelsTheSensorWouldStore) {
  const PointCloud frame = quantised_wall();
  const HoleDetectionResult holes = dropout_hole(frame);
  FillOptions options;
  options.match_noise = false;  // the levels alone: no draws between them
  const FillResult fill = fill_holes(frame, holes, options);
  ASSERT_EQ(fill.holes.size(), 1u);
  ASSERT_GT(fill.added.size(), 300u);
  const HoleFillReport& rep = fill.holes[0];
  EXPECT_TRUE(rep.on_lattice);
  EXPECT_GT(rep.depth_step, 0.4f);
  EXPECT_LT(rep.depth_step, 1.2f);
  const DepthScore levels = score(fill);
  options.depth_levels = false;
  const FillResult free_depth = fill_holes(frame, holes, options);
  EXPECT_EQ(free_depth.holes[0].depth_step, 0.f);
  const DepthScore continuous = score(free_depth);
  std::cout << "on the true level " << levels.on_true_level << " (continuous "
            << continuous.on_true_level << "); mean depth error " << levels.mean_error
            << " steps (continuous " << continuous.mean_error << ")\n";
  // Measured: 0.97 of the new points on the level the sensor stores at their pixel, mean error
  // 0.25 steps (quantising the true depth itself errs by 0.25); continuous depths: 0.03 and 0.53
  // (the interpolating spline follows the band's steps).
  EXPECT_GT(levels.on_true_level, 0.9);
  EXPECT_LT(continuous.on_true_level, 0.1);
  EXPECT_LT(levels.mean_error, 0.3);
}

// A frame that carries its own normals (the wall's exact ones): the smooth fill would fit the
// rim's slopes with a nearly interpolating spline (FillOptions::rim_slope_spacings), which
// follows the steps; on a quantised frame the cross-validated surface is the geometry instead.
TEST(FillDepthLevels, AQuantisedFrameWithItsOwnNormalsIsFilledOnItsLevelsToo) {
  PointCloud frame = quantised_wall();
  const Vec3f n = Vec3f(0.6f, 0.f, -1.f).normalized();  // z = 2 + 0.6 x, toward the camera
  frame.normals.assign(frame.size(), n);
  const HoleDetectionResult holes = dropout_hole(frame);
  FillOptions options;
  options.method = FillMethod::Smooth;
  options.match_noise = false;
  const FillResult fill = fill_holes(frame, holes, options);
  ASSERT_EQ(fill.holes.size(), 1u);
  ASSERT_GT(fill.added.size(), 300u);
  EXPECT_GT(fill.holes[0].depth_step, 0.4f);
  const DepthScore levels = score(fill);
  std::cout << "with normals: on the true level " << levels.on_true_level << ", mean depth error "
            << levels.mean_error << " steps\n";
  EXPECT_GT(levels.on_true_level, 0.9);
  EXPECT_LT(levels.mean_error, 0.3);
}

// A patch the user chose is pasted as chosen, its new points on the frame's levels.
TEST(FillDepthLevels, AChosenPatchKeepsItsGeometryOnTheLevels) {
  const PointCloud frame = quantised_wall();
  const HoleDetectionResult holes = dropout_hole(frame);
  FillOptions options;
  options.match_noise = false;
  HoleChoice choice;
  choice.hole_id = 0;
  choice.geometry.adjust.rotate_degrees = 15;  // the best candidate, turned by hand
  options.choices.push_back(choice);
  const FillResult fill = fill_holes(frame, holes, options);
  ASSERT_EQ(fill.holes.size(), 1u);
  const HoleFillReport& rep = fill.holes[0];
  ASSERT_EQ(rep.method, FillMethod::Context) << rep.reason;
  EXPECT_NE(rep.reason.find("the new points lie on its depth levels"), std::string::npos)
      << rep.reason;
  ASSERT_GT(fill.added.size(), 300u);
  // Every new point on one of the input's depths.
  std::vector<float> levels;
  for (const Vec3f& p : frame.positions)
    levels.push_back(p.z());
  std::sort(levels.begin(), levels.end());
  std::size_t on_level = 0;
  for (const Vec3f& p : fill.added.positions) {
    const auto it = std::lower_bound(levels.begin(), levels.end(), p.z() - 1e-5f * p.z());
    on_level += it != levels.end() && std::abs(*it - p.z()) <= 1e-5f * p.z();
  }
  EXPECT_EQ(on_level, fill.added.size());
}

TEST(FillDepthLevels, ContinuousDepthsAreLeftAsTheyAre) {
  const PointCloud frame = continuous_wall();
  const HoleDetectionResult holes = dropout_hole(frame);
  FillOptions options;
  const FillResult a = fill_holes(frame, holes, options);
  options.depth_levels = false;
  const FillResult b = fill_holes(frame, holes, options);
  ASSERT_EQ(a.holes.size(), 1u);
  EXPECT_TRUE(a.holes[0].on_lattice);
  EXPECT_EQ(a.holes[0].depth_step, 0.f);
  EXPECT_EQ(a.added.positions, b.added.positions);
}

// The leaning wall curved into a trough, z = 2 + 0.6 x + 4 x² (columns within 30 of the
// middle), quantised like the wall: its band is curved enough for the rim's implicit surface,
// which a quantised frame does without (its normals are the steps'; docs/fill.md "Session 13:
// no implicit on a quantised frame").
float trough_depth(int col, int row) {
  const float u = test::depth_frame_ray(kWidth, kHeight, kPitch, float(col), float(row)).x();
  // z = t on the ray t (u, v, 1): 4 u² t² + (0.6 u − 1) t + 2 = 0, the nearer root.
  const float b = 1.f - 0.6f * u;
  return u == 0 ? 2.f / b : (b - std::sqrt(b * b - 32.f * u * u)) / (8.f * u * u);
}

TEST(FillDepthLevels, AQuantisedFrameDoesNotFollowTheRimImplicit) {
  const auto frame = [](bool quantise) {
    return test::sample_depth_frame(
        kWidth, kHeight, kPitch,
        [&](int c, int r) {
          const float z = trough_depth(c, r) + noise(c, r);
          return quantise ? quantised(z) : z;
        },
        [](int c, int r) { return !in_dropout(c, r) && std::abs(c - 60) < 30; });
  };
  FillOptions on, off;
  on.method = off.method = FillMethod::Smooth;
  off.implicit_surface = false;
  const PointCloud steps = frame(true);
  const HoleDetectionResult holes = dropout_hole(steps);
  const FillResult a = fill_holes(steps, holes, on), b = fill_holes(steps, holes, off);
  ASSERT_EQ(a.holes.size(), 1u);
  ASSERT_GT(a.holes[0].depth_step, 0.f);
  ASSERT_GT(a.added.size(), 300u);
  EXPECT_EQ(a.added.positions, b.added.positions);
  // The same trough with continuous depths: there the implicit does bend the surface.
  const PointCloud smooth = frame(false);
  const HoleDetectionResult smooth_holes = dropout_hole(smooth);
  const FillResult c = fill_holes(smooth, smooth_holes, on),
                   d = fill_holes(smooth, smooth_holes, off);
  ASSERT_EQ(c.holes[0].depth_step, 0.f);
  ASSERT_EQ(c.added.size(), d.added.size());
  EXPECT_NE(c.added.positions, d.added.positions);
}

// The benchmark's Kinect frame (TUM RGB-D, depths in millimetres) with a hole of 22 spacings
// punched into its table top: each new point lies on the ray of one removed point, so its depth
// error is read pixel by pixel.
TEST(FillDepthLevelsRealData, KinectTableHoleFollowsTheTableNotTheSteps) {
  SCANMEND_REQUIRE_DATA(path, "kinect_tabletop_rgb.ply");
  PointCloud cloud = read_ply(path).cloud;
  const Vec3f center(-0.10666f, 0.14287f, 0.60718f);  // bench hole 1 of the colour group
  const float radius = 0.04f;
  const float s = estimate_spacing(KdTree(cloud.positions)).median_kth;  // of the whole frame
  const std::vector<Vec3f> removed = test::punch_ball_hole(cloud, center, radius).positions;
  HoleDetectionResult holes;
  holes.holes.push_back(test::ball_hole(cloud, 0, center, radius, 1.2f * s));
  holes.spacing = s;
  std::vector<Vec3f> rays;
  for (const Vec3f& q : removed)
    rays.push_back(q.normalized());
  const KdTree truth(rays);
  // Mean distance along the ray from each new point to the removed point on the nearest ray
  // (the same pixel).
  const auto depth_error = [&](const FillResult& f) {
    double sum = 0;
    for (const Vec3f& p : f.added.positions)
      sum += std::abs(p.norm() - removed[truth.nearest(p.normalized()).index].norm());
    return sum / double(f.added.size()) / s;
  };
  FillOptions options;
  const FillResult levels = fill_holes(cloud, holes, options);
  options.depth_levels = false;
  const FillResult continuous = fill_holes(cloud, holes, options);
  ASSERT_EQ(levels.holes.size(), 1u);
  EXPECT_GT(levels.holes[0].depth_step, 0.25f);
  EXPECT_EQ(continuous.holes[0].depth_step, 0.f);
  const double e_levels = depth_error(levels), e_continuous = depth_error(continuous);
  std::cout << "Kinect hole: " << levels.added.size() << " new points for " << removed.size()
            << " removed; depth error " << e_levels << " s (continuous " << e_continuous
            << " s), depth step " << levels.holes[0].depth_step << " spacings\n";
  EXPECT_GT(levels.added.size(), removed.size() * 9 / 10);
  EXPECT_LT(e_levels, 0.9 * e_continuous);
}

}  // namespace
}  // namespace scanmend
