// The rim band as an implicit surface (RimImplicit) and the hole's smooth surface bent onto it
// (FillOptions::implicit_surface; docs/fill.md, "Session 12: the rim as an implicit surface").
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/rim_implicit.h"
#include "scanmend/fill/smooth_fill.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

/// Points of the plane z = 0 on a unit grid in the annulus 8 ≤ ρ ≤ 16 around the origin, with
/// upward normals.
void plane_annulus(std::vector<Vec3f>& pts, std::vector<Vec3f>& nrm) {
  for (int i = -16; i <= 16; ++i)
    for (int j = -16; j <= 16; ++j) {
      const float r = std::hypot(float(i), float(j));
      if (r < 8 || r > 16) continue;
      pts.emplace_back(float(i), float(j), 0.f);
      nrm.push_back(Vec3f::UnitZ());
    }
}

TEST(RimImplicit, ReproducesAPlane) {
  std::vector<Vec3f> pts, nrm;
  plane_annulus(pts, nrm);
  const RimImplicit f(pts, nrm, 2.f, Vec3f::Zero(), 16.f);
  ASSERT_TRUE(f.ok());
  for (const Vec3f& q : {Vec3f(0, 0, 0), Vec3f(3, -2, 1.5f), Vec3f(-5, 4, -2)})
    EXPECT_NEAR(f.value(q), q.z(), 1e-4);  // a signed distance
  float t = 0;
  ASSERT_TRUE(f.root_along(Vec3f(1, 2, 3.3f), Vec3f::UnitZ(), 8.f, 0.5f, t));
  EXPECT_NEAR(t, -3.3f, 1e-3);
}

// Only a zero where f rises along the line: walking down (against the normals) the plane is
// the far side, and a line that ends before the surface has none.
TEST(RimImplicit, RootAlongTakesTheSheetFacingTheLineOnly) {
  std::vector<Vec3f> pts, nrm;
  plane_annulus(pts, nrm);
  const RimImplicit f(pts, nrm, 2.f, Vec3f::Zero(), 16.f);
  float t = 7;
  EXPECT_FALSE(f.root_along(Vec3f(0, 0, 3), -Vec3f::UnitZ(), 8.f, 0.5f, t));
  EXPECT_FALSE(f.root_along(Vec3f(0, 0, 3), Vec3f::UnitZ(), 2.f, 0.5f, t));
  EXPECT_EQ(t, 7.f);  // untouched
  EXPECT_TRUE(f.root_along(Vec3f(0, 0, 3), Vec3f::UnitZ(), 4.f, 0.5f, t));
}

// A band on a sphere of radius 10 around a cap 0.6 rad wide: the zero set spans the cap on
// the sphere, where the band's heights alone, extrapolated over its plane, overshoot it.
TEST(RimImplicit, SpansASphericalCap) {
  const PointCloud sphere = test::sample_sphere(4000, 10.f);
  std::vector<Vec3f> pts, nrm;
  for (std::size_t i = 0; i < sphere.size(); ++i) {
    const float polar = std::acos(std::clamp(sphere.positions[i].z() / 10.f, -1.f, 1.f));
    if (polar >= 0.6f && polar <= 0.9f)
      pts.push_back(sphere.positions[i]), nrm.push_back(sphere.normals[i]);
  }
  const RimImplicit f(pts, nrm, 0.5f, Vec3f(0, 0, 9), 4.f);
  ASSERT_TRUE(f.ok());
  double worst = 0;
  for (float polar = 0; polar < 0.6f; polar += 0.1f)
    for (float az = 0; az < 6.2f; az += 0.7f) {
      const Vec3f d(std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az),
                    std::cos(polar));
      float t = 0;
      ASSERT_TRUE(f.root_along(9.f * d, d, 3.f, 0.25f, t));
      worst = std::max<double>(worst, std::abs(9.f + t - 10.f));
    }
  std::cout << "sphere R = 10, cap 0.6 rad: worst radial error of the zero set " << worst << '\n';
  EXPECT_LT(worst, 0.05);
}

TEST(RimImplicit, RefusesTooFewPointsOrMismatchedNormals) {
  const std::vector<Vec3f> three = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  const std::vector<Vec3f> up(3, Vec3f::UnitZ());
  EXPECT_FALSE(RimImplicit(three, up, 1.f, Vec3f::Zero(), 1.f).ok());
  std::vector<Vec3f> pts, nrm;
  plane_annulus(pts, nrm);
  nrm.pop_back();
  EXPECT_FALSE(RimImplicit(pts, nrm, 1.f, Vec3f::Zero(), 16.f).ok());
  float t = 0;
  EXPECT_FALSE(RimImplicit().root_along(Vec3f::Zero(), Vec3f::UnitZ(), 1.f, 0.1f, t));
}

TEST(ThinPlateSplineSum, IsTheSumOfTheHeightsAndGradients) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  std::vector<Vec3f> a, b;
  for (int i = 0; i < 30; ++i) {
    a.emplace_back(u(rng), u(rng), u(rng));
    b.emplace_back(u(rng), u(rng), u(rng));
  }
  const ThinPlateSpline sa(a, 6.f), sb(b, 6.f);
  ThinPlateSpline sum = sa;
  ASSERT_TRUE(sum.add(sb));
  for (int k = 0; k < 20; ++k) {
    const float x = u(rng), y = u(rng);
    EXPECT_NEAR(sum.height(x, y), sa.height(x, y) + sb.height(x, y), 1e-4f);
    EXPECT_NEAR((sum.gradient(x, y) - sa.gradient(x, y) - sb.gradient(x, y)).norm(), 0.f, 1e-4f);
  }
  ThinPlateSpline other_scale = sa;
  EXPECT_FALSE(other_scale.add(ThinPlateSpline(b, 7.f)));
}

/// The mean of `error` over the new points of a smooth fill of `holes`, without and with the
/// implicit surface.
std::pair<double, double> smooth_fill_errors(const PointCloud& cloud,
                                             const HoleDetectionResult& holes,
                                             const std::function<double(const Vec3f&)>& error) {
  double err[2] = {0, 0};
  for (const bool implicit : {false, true}) {
    FillOptions o;
    o.method = FillMethod::Smooth;
    o.implicit_surface = implicit;
    const FillResult r = fill_holes(cloud, holes, o);
    EXPECT_GT(r.added.size(), 100u);
    double sum = 0;
    for (const Vec3f& p : r.added.positions)
      sum += error(p);
    err[implicit] = sum / double(std::max<std::size_t>(r.added.size(), 1));
  }
  return {err[0], err[1]};
}

/// Mean radial error (over the sphere's spacing) of the smooth fill of a unit sphere's cap hole
/// of `radius`, with estimated normals, without and with the implicit surface.
std::pair<double, double> sphere_cap_errors(float radius) {
  PointCloud cloud = test::sample_sphere(6000, 1.f);
  cloud.normals.clear();
  const Vec3f pole(0, 0, 1);
  test::punch_ball_hole(cloud, pole, radius);
  HoleDetectionResult holes;
  holes.holes.push_back(test::ball_hole(cloud, 0, pole, radius, 0.05f));
  const float spacing = std::sqrt(4 * std::numbers::pi_v<float> / 6000);
  return smooth_fill_errors(cloud, holes,
                            [&](const Vec3f& p) { return std::abs(p.norm() - 1.f) / spacing; });
}

// A wide cap: the band's heights alone put the middle off the sphere; bent onto the rim's
// implicit surface the fill stays on it.
TEST(FillImplicit, AWideCapHoleStaysOnTheSphere) {
  const auto [heights, implicit] = sphere_cap_errors(0.8f);
  std::cout << "unit sphere, cap hole of radius 0.8: mean radial error / spacing: heights "
            << heights << ", implicit " << implicit << '\n';
  EXPECT_LT(implicit, 0.5 * heights);
}

// A band within a spacing of its plane keeps the heights' spline: the implicit would only add
// the error of its (here estimated, noisy) normals across a wide hole.
TEST(FillImplicit, AFlatBandKeepsTheHeightSpline) {
  PointCloud c = test::sample_height_field(60, 60, 1.f, [](float, float) { return 0.f; });
  test::add_height_noise(c, 0.2f, 5);
  c.normals.clear();
  const test::Punched p = test::punch(c, {{30.f, 30.f}}, 12.f, [](float, float) { return 0.f; });
  FillOptions on, off;
  on.method = off.method = FillMethod::Smooth;
  off.implicit_surface = false;
  const FillResult a = fill_holes(p.cloud, p.holes, on), b = fill_holes(p.cloud, p.holes, off);
  ASSERT_GT(a.added.size(), 100u);
  ASSERT_EQ(a.added.size(), b.added.size());
  EXPECT_EQ(a.added.positions, b.added.positions);
}

// The rocker arm's vertices (no normals, as the benchmark reads them) with the benchmark's
// clean hole 3 punched out: a dome over a fillet, where the heights' spline sags below the
// surface. Error: each new point's distance to the nearest removed vertex, in spacings.
TEST(FillImplicitRealData, RockerArmHoleLiesNearerTheRemovedSurface) {
  SCANMEND_REQUIRE_DATA(path, "rocker_arm.ply");
  PointCloud cloud = read_ply(path).cloud;
  cloud.normals.clear();
  const Vec3f center(0.149694f, 0.117002f, -0.075325f);
  const float radius = 0.0763312f;
  const float s = estimate_spacing(KdTree(cloud.positions)).median_kth;
  const PointCloud removed = test::punch_ball_hole(cloud, center, radius);
  ASSERT_GT(removed.size(), 100u);
  const KdTree truth(removed.positions);
  HoleDetectionResult holes;
  holes.holes.push_back(test::ball_hole(cloud, 0, center, radius, 1.5f * s));
  const auto [heights, implicit] = smooth_fill_errors(
      cloud, holes, [&](const Vec3f& p) { return std::sqrt(truth.nearest(p).sq_distance) / s; });
  std::cout << "rocker arm, hole 3 of the benchmark: mean distance to the removed vertices / s: "
            << "heights " << heights << ", implicit " << implicit << '\n';
  EXPECT_LT(implicit, 0.8 * heights);
}

}  // namespace
}  // namespace scanmend
