#include "scanmend/render/camera.h"

#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

const std::vector<Vec3f> kCube = {Vec3f(-1, -1, -1), Vec3f(1, 1, 1)};

TEST(Camera, FrontViewOfYUpSceneLooksDownMinusZWithXRightAndYUp) {
  ViewOptions view;
  view.azimuth_deg = 0;
  view.elevation_deg = 0;
  const Camera cam = make_camera(kCube, view, 200, 100);
  EXPECT_TRUE(cam.forward.isApprox(Vec3f(0, 0, -1), 1e-6f));
  EXPECT_TRUE(cam.right.isApprox(Vec3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(cam.up.isApprox(Vec3f(0, 1, 0), 1e-6f));
  const ScreenPoint c = cam.project(Vec3f(0, 0, 0));
  EXPECT_NEAR(c.x, 100.0f, 1e-4f);
  EXPECT_NEAR(c.y, 50.0f, 1e-4f);
  EXPECT_GT(cam.project(Vec3f(0.5f, 0, 0)).x, c.x);
  EXPECT_LT(cam.project(Vec3f(0, 0.5f, 0)).y, c.y);       // up is towards smaller rows
  EXPECT_LT(cam.project(Vec3f(0, 0, 1)).depth, c.depth);  // +z is nearer the viewer
}

TEST(Camera, ZUpFrontViewLooksAlongPlusY) {
  ViewOptions view;
  view.azimuth_deg = 0;
  view.elevation_deg = 0;
  view.up = Vec3f(0, 0, 1);
  const Camera cam = make_camera(kCube, view, 100, 100);
  EXPECT_TRUE(cam.forward.isApprox(Vec3f(0, 1, 0), 1e-6f));
  EXPECT_TRUE(cam.right.isApprox(Vec3f(1, 0, 0), 1e-6f));
  EXPECT_TRUE(cam.up.isApprox(Vec3f(0, 0, 1), 1e-6f));
}

TEST(Camera, AzimuthAndElevationMoveTheEyeRightAndUp) {
  ViewOptions view;
  view.azimuth_deg = 90;
  view.elevation_deg = 0;
  // Azimuth 90: the eye is on +x, looking along −x.
  EXPECT_TRUE(make_camera(kCube, view, 100, 100).forward.isApprox(Vec3f(-1, 0, 0), 1e-5f));
  view.azimuth_deg = 0;
  view.elevation_deg = 90;
  const Camera top = make_camera(kCube, view, 100, 100);
  // Straight down is well defined: right stays +x, the picture's up is −z.
  EXPECT_TRUE(top.forward.isApprox(Vec3f(0, -1, 0), 1e-5f));
  EXPECT_TRUE(top.right.isApprox(Vec3f(1, 0, 0), 1e-5f));
  EXPECT_TRUE(top.up.isApprox(Vec3f(0, 0, -1), 1e-5f));
}

TEST(Camera, FramingKeepsEveryPointInsideTheMargin) {
  std::vector<Vec3f> pts = {Vec3f(0, 0, 0), Vec3f(4, 1, 0), Vec3f(2, 3, 1), Vec3f(-1, 0, 2)};
  ViewOptions view;
  view.margin = 0.1f;
  const Camera cam = make_camera(pts, view, 300, 200);
  float lo_x = 1e9f, hi_x = -1e9f, lo_y = 1e9f, hi_y = -1e9f;
  for (const Vec3f& p : pts) {
    const ScreenPoint s = cam.project(p);
    lo_x = std::min(lo_x, s.x), hi_x = std::max(hi_x, s.x);
    lo_y = std::min(lo_y, s.y), hi_y = std::max(hi_y, s.y);
  }
  EXPECT_GE(lo_x, 30.0f - 1e-3f);
  EXPECT_LE(hi_x, 270.0f + 1e-3f);
  EXPECT_GE(lo_y, 20.0f - 1e-3f);
  EXPECT_LE(hi_y, 180.0f + 1e-3f);
  // Tight on one axis, centred on both.
  EXPECT_TRUE(std::abs(hi_x - lo_x - 240.0f) < 1e-2f || std::abs(hi_y - lo_y - 160.0f) < 1e-2f);
  EXPECT_NEAR(0.5f * (lo_x + hi_x), 150.0f, 1e-2f);
  EXPECT_NEAR(0.5f * (lo_y + hi_y), 100.0f, 1e-2f);
}

TEST(Camera, ViewRadiusFramesABallAroundLookAt) {
  ViewOptions view;
  view.look_at = Vec3f(5, 5, 5);
  view.view_radius = 0.5f;
  view.margin = 0;
  const Camera cam = make_camera(kCube, view, 400, 200);
  const ScreenPoint c = cam.project(Vec3f(5, 5, 5));
  EXPECT_NEAR(c.x, 200.0f, 1e-3f);
  EXPECT_NEAR(c.y, 100.0f, 1e-3f);
  EXPECT_NEAR(cam.scale, 200.0f, 1e-3f);  // 0.5 world units = 100 px = half the height
}

TEST(Camera, PerspectiveShrinksFartherPoints) {
  ViewOptions view;
  view.projection = Projection::Perspective;
  view.azimuth_deg = 0;
  view.elevation_deg = 0;
  const Camera cam = make_camera(kCube, view, 100, 100);
  const ScreenPoint near = cam.project(Vec3f(0, 0, 1)), far = cam.project(Vec3f(0, 0, -1));
  EXPECT_TRUE(near.in_front && far.in_front);
  EXPECT_GT(near.pixels_per_unit, far.pixels_per_unit);
  EXPECT_GT(cam.project(Vec3f(1, 0, 1)).x, cam.project(Vec3f(1, 0, -1)).x);
  // The bounding sphere fits: the cube's corners stay inside the picture.
  for (float x : {-1.f, 1.f})
    for (float y : {-1.f, 1.f})
      for (float z : {-1.f, 1.f}) {
        const ScreenPoint s = cam.project(Vec3f(x, y, z));
        EXPECT_GE(s.x, 0.0f);
        EXPECT_LE(s.x, 100.0f);
        EXPECT_GE(s.y, 0.0f);
        EXPECT_LE(s.y, 100.0f);
      }
}

TEST(Camera, RejectsBadArguments) {
  ViewOptions view;
  EXPECT_THROW(make_camera(kCube, view, 0, 10), PreconditionError);
  view.up = Vec3f::Zero();
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  view = {};
  view.view_radius = 0.0f;
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  // Non-finite values would reach the splatting as NaN pixel coordinates (`render --view nan,nan`
  // crashed the CLI).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  view = {};
  view.azimuth_deg = nan;
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  view = {};
  view.elevation_deg = inf;
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  view = {};
  view.up = Vec3f(0, nan, 0);
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  view = {};
  view.look_at = Vec3f(inf, 0, 0);
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
  view = {};
  view.view_radius = inf;
  EXPECT_THROW(make_camera(kCube, view, 10, 10), PreconditionError);
}

}  // namespace
}  // namespace scanmend
