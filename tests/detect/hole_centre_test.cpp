// Where detect_holes puts a hole's centre: on the surface the hole removed, lifted from the
// rim's plane by the paraboloid on a curved cap and by the cone on a bend between flat faces
// (docs/detect.md, step 8).

#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "scanmend/detect/detect_holes.h"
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

}  // namespace
}  // namespace scanmend
