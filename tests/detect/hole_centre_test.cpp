// Where detect_holes puts a hole's centre: on the surface the hole removed, lifted from the
// rim's plane by the paraboloid on a curved cap and by the cone on a bend between flat faces
// (docs/detect.md, step 8).

#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/io/ply.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

// A roof: two planes of slope `slope` meeting at a sharp ridge along x (y = 0.8), sampled on a
// 0.02 grid, with a ball hole of radius 0.2 centred on the ridge. The rim dips on both faces
// and rises along the ridge; the faces continue straight to the centre, so the right lift is
// the cone's. Measured centre errors, radii: paraboloid alone 0.19 / 0.25 / 0.25 (slope 0.8;
// slope 1; slope 1 with noise 0.3 spacings), with the blend 0.01 / 0.13 / 0.04.
PointCloud punched_roof(float slope, const Vec3f& centre, float radius) {
  PointCloud roof = test::sample_height_field(
      80, 80, 0.02f, [slope](float, float y) { return -slope * std::abs(y - 0.8f); });
  test::punch_ball_hole(roof, centre, radius);
  return roof;
}

TEST(HoleCentre, HoleAcrossASharpBendIsCentredOnTheRidge) {
  const float radius = 0.2f;
  const Vec3f centre(0.8f, 0.8f, 0.0f);  // on the ridge
  for (const auto& [slope, noise] : {std::pair{0.8f, 0.0f}, {1.0f, 0.0f}, {1.0f, 0.3f}}) {
    PointCloud roof = punched_roof(slope, centre, radius);
    if (noise > 0) test::add_gaussian_noise(roof, noise * 0.02f, 5u);
    const auto r = detect_holes(roof);
    ASSERT_EQ(r.holes.size(), 1u) << "slope " << slope << " noise " << noise;
    const Hole& h = r.holes[0];
    EXPECT_LT((h.center - centre).norm(), 0.18f * radius)
        << "slope " << slope << " noise " << noise << " centre " << h.center.transpose();
    EXPECT_GT(r.border.size(), 200u);
  }
}

TEST(HoleCentre, HoleOnAFlatPlaneIsNotLifted) {
  // A planar rim has no slope: neither model lifts the centre off the plane.
  PointCloud plane = test::sample_height_field(80, 80, 0.02f, [](float, float) { return 0.0f; });
  const Vec3f centre(0.8f, 0.8f, 0.0f);
  test::punch_ball_hole(plane, centre, 0.2f);
  const auto r = detect_holes(plane);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_LT(std::abs(r.holes[0].center.z()), 1e-3f);
  EXPECT_LT((r.holes[0].center - centre).norm(), 0.05f * 0.2f);
}

// A hole whose rim the open-fan test flags only sparsely: the benchmark's armadillo hole 3
// (a ball of radius 7.21 on a knob). Its membrane cells' nearest samples are 22 points covering
// half of the 36 sectors; with the boundary points within 2.5 spacings of them (the default
// hole_rim_grow_spacings) the rim goes around and the hole is found, centred within half its
// radius; with 1.5, the value before, it is not found.
TEST(HoleCentreRealData, SparselyFlaggedRimOfArmadilloHoleIsFound) {
  SCANMEND_REQUIRE_DATA(path, "armadillo.ply");
  PointCloud cloud = read_ply(path).cloud;
  // The benchmark's four holes of this case (bench/fidelity, armadillo_holes): hole 3 is the
  // one under test; the others change the sampling spacing and so the grid.
  const Vec3f centre(50.2542f, 88.6476f, -28.3255f);
  const float radius = 7.21347f;
  test::punch_ball_hole(cloud, Vec3f(58.1349f, 69.1010f, -5.41529f), 15.4070f);
  test::punch_ball_hole(cloud, Vec3f(20.3236f, 77.1077f, 11.2750f), 6.74190f);
  test::punch_ball_hole(cloud, Vec3f(-9.60096f, 77.2361f, -26.9690f), 8.57883f);
  test::punch_ball_hole(cloud, centre, radius);
  auto matched = [&](const HoleDetectionResult& r) {
    int count = 0;
    for (const Hole& h : r.holes)
      count += (h.center - centre).norm() <= 0.5f * radius;
    return count;
  };
  const auto r = detect_holes(cloud);
  EXPECT_EQ(r.holes.size(), 4u);
  EXPECT_EQ(matched(r), 1);
  DetectOptions narrow;
  narrow.hole_rim_grow_spacings = 1.5f;
  EXPECT_EQ(matched(detect_holes(cloud, narrow)), 0);
}

}  // namespace
}  // namespace scanmend
