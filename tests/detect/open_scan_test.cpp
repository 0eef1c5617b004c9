// Holes across folds and creases, which the rim-curve pass (docs/detect.md, step 9) used to
// reject: a rim over a fold leaves the plane of its tangents (rim parallelism ≈ cos(β / 2)),
// and a fold sharp enough to be flagged itself joins the rim's curve as spurs. Session 5: the
// Kinect frame's one round surface hole is such a rim (part of it over a depth step).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/io/ply.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr float kSpacing = 0.02f;

// An open, bumpy floor z ≈ 0 for x ≤ 1 and a second sheet rising from the line x = 1 at
// `beta_deg` from the floor's direction (90°: a wall; more: it leans back over the floor, the
// fold between their normals is beta), both sampled every kSpacing: a room's corner, a scan's
// crease. Its free border is the scan's border.
PointCloud folded_sheet(float beta_deg) {
  PointCloud c;
  const float b = beta_deg * std::numbers::pi_v<float> / 180.0f;
  const Vec3f along(std::cos(b), 0, std::sin(b)), up(-std::sin(b), 0, std::cos(b));
  auto bump = [](float s, float y) { return 0.01f * std::sin(5.0f * s) * std::cos(4.0f * y); };
  for (int j = 0; j < 80; ++j) {
    const float y = float(j) * kSpacing;
    for (int i = 0; float(i) * kSpacing <= 1.0f; ++i) {
      const float x = float(i) * kSpacing;
      c.positions.emplace_back(x, y, bump(x, y));
    }
    for (int k = 1; float(k) * kSpacing <= 0.6f; ++k) {
      const float t = float(k) * kSpacing;
      c.positions.push_back(Vec3f(1.0f, y, 0) + t * along + bump(t, y) * up);
    }
  }
  return c;
}

// The detected holes within half of `radius` of `center`.
int matched(const HoleDetectionResult& r, const Vec3f& center, float radius) {
  int n = 0;
  for (const Hole& h : r.holes)
    n += (h.center - center).norm() <= 0.5f * radius;
  return n;
}

// The options before session 5: rim parallelism 0.7 and no second try without spurs.
DetectOptions before_session5() {
  DetectOptions o;
  o.min_rim_parallel = 0.7f;
  o.curve_spur_spacings = 0;
  return o;
}

// A ball hole (radius 6 spacings) centred on the fold line: its only evidence is a rim curve
// (the membrane is too shallow), whose parallelism is 0.68 at 105° and whose curve takes in
// the flagged crease from 110° on (inward fraction 0.39–0.57 with it, 0.83–0.95 without).
TEST(DetectHoles, HoleAcrossAFoldIsFound) {
  const Vec3f c(1.0f, 0.8f, 0.0f);
  const float r = 0.12f;
  for (const float beta : {105.0f, 110.0f, 115.0f}) {
    for (const float noise : {0.0f, 0.3f}) {
      PointCloud sheet = folded_sheet(beta);
      test::punch_ball_hole(sheet, c, r);
      if (noise > 0) test::add_gaussian_noise(sheet, noise * kSpacing, 3u);
      const auto res = detect_holes(sheet);
      EXPECT_EQ(res.holes.size(), 1u) << "fold " << beta << " noise " << noise;
      EXPECT_EQ(matched(res, c, r), 1) << "fold " << beta << " noise " << noise;
      EXPECT_GT(res.border.size(), 200u);
      if (noise == 0) {
        EXPECT_TRUE(detect_holes(sheet, before_session5()).holes.empty()) << "fold " << beta;
      }
    }
  }
}

// Each half of the change on its own: 105° has no spurs (parallelism alone finds it); at 115°
// the spurs must go (parallelism 0.76 with them, the fans failing).
TEST(DetectHoles, FoldHoleNeedsParallelismOrSpurTrim) {
  const Vec3f c(1.0f, 0.8f, 0.0f);
  const float r = 0.12f;
  DetectOptions no_trim;
  no_trim.curve_spur_spacings = 0;
  DetectOptions strict_parallel;
  strict_parallel.min_rim_parallel = 0.7f;
  PointCloud at105 = folded_sheet(105.0f);
  test::punch_ball_hole(at105, c, r);
  EXPECT_EQ(matched(detect_holes(at105, no_trim), c, r), 1);
  EXPECT_EQ(matched(detect_holes(at105, strict_parallel), c, r), 0);
  PointCloud at115 = folded_sheet(115.0f);
  test::punch_ball_hole(at115, c, r);
  EXPECT_EQ(matched(detect_holes(at115, no_trim), c, r), 0);
}

// The flagged crease of a sharp fold, with its second try, is no hole.
TEST(DetectHoles, FoldWithoutAHoleHasNone) {
  for (const float beta : {90.0f, 105.0f, 115.0f, 125.0f})
    for (const float noise : {0.0f, 0.3f}) {
      PointCloud sheet = folded_sheet(beta);
      if (noise > 0) test::add_gaussian_noise(sheet, noise * kSpacing, 3u);
      const auto res = detect_holes(sheet);
      EXPECT_TRUE(res.holes.empty()) << "fold " << beta << " noise " << noise;
      EXPECT_GT(res.border.size(), 200u);
    }
}

// The Kinect frame's round surface hole (the benchmark's true hole 6 of kinect_tabletop_rgb:
// a 68-vertex loop of the image-plane triangulation of bench/fidelity/cases.py, radius 0.0206
// = 11.5 s, on a foreground object, over a 5 s depth step) is found, and nothing else: the
// frame's other loops are occlusion outlines or narrower than the boundary test resolves
// (docs/detect.md, session 5).
TEST(DetectHolesRealData, KinectRoundHoleIsFound) {
  SCANMEND_REQUIRE_DATA(path, "kinect_tabletop_rgb.ply");
  const PointCloud cloud = read_ply(path).cloud;
  // The field and the rim curves alone (the frame's pixel lattice finds its smaller holes:
  // range_image_test.cpp).
  DetectOptions field;
  field.range_image_holes = false;
  const auto r = detect_holes(cloud, field);
  const Vec3f c(-0.19850f, -0.02812f, 0.66999f);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(matched(r, c, 0.02056f), 1);
  EXPECT_FALSE(r.border.empty());
  DetectOptions before = before_session5();
  before.range_image_holes = false;
  EXPECT_TRUE(detect_holes(cloud, before).holes.empty());
}

}  // namespace
}  // namespace scanmend
