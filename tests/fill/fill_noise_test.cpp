// The scan's noise continued into the new points (docs/fill.md, "Session 9: the scan's noise"):
// a fill of a noisy scan is as rough as the scan around it, a fill of a clean one stays smooth.
#include <cmath>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/fill/fill_holes.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

using test::punch;
using test::Punched;

float gentle(float x, float y) {
  return 0.05f * x + 0.5f * std::sin(0.15f * y);
}

// A gentle surface on a 61 × 61 unit grid, heights with noise of deviation `sigma`, a hole of
// radius 9 punched in the middle.
Punched surface(float sigma) {
  PointCloud c = test::sample_height_field(61, 61, 1.f, gentle);
  if (sigma > 0) test::add_height_noise(c, sigma, 7);
  return punch(c, {Eigen::Vector2f(30.f, 30.f)}, 9.f, gentle);
}

// RMS of the new points' heights about the true surface, and their mean.
std::pair<double, double> height_error(const PointCloud& added) {
  double sq = 0, sum = 0;
  for (const Vec3f& p : added.positions) {
    const double d = double(p.z()) - gentle(p.x(), p.y());
    sq += d * d;
    sum += d;
  }
  const double n = double(std::max<std::size_t>(added.size(), 1));
  return {std::sqrt(sq / n), sum / n};
}

// The smooth fill of `p`, with the scan's noise matched and without.
struct Fills {
  FillResult matched, smooth;
};

Fills fill_both(const Punched& p) {
  FillOptions o;
  o.method = FillMethod::Smooth;
  Fills f;
  f.matched = fill_holes(p.cloud, p.holes, o);
  o.match_noise = false;
  f.smooth = fill_holes(p.cloud, p.holes, o);
  return f;
}

TEST(FillNoise, ANoisyScansFillIsAsRoughAsTheScan) {
  const Punched p = surface(0.3f);
  const auto [rough, smooth] = fill_both(p);
  ASSERT_EQ(rough.added.size(), smooth.added.size());
  ASSERT_GT(rough.added.size(), 150u);
  const auto [rms_rough, mean_rough] = height_error(rough.added);
  const auto [rms_smooth, mean_smooth] = height_error(smooth.added);
  // The smooth fill is smoother than the scan (0.20 here: the rim's noise bends its spline);
  // the matched one scatters about the surface as the scan does (deviation 0.3; 0.32 here),
  // without a bias.
  EXPECT_LT(rms_smooth, 0.7 * 0.3);
  EXPECT_GT(rms_rough, 0.8 * 0.3);
  EXPECT_LT(rms_rough, 1.2 * 0.3);
  EXPECT_LT(std::abs(mean_rough - mean_smooth), 0.05);
  EXPECT_GT(rough.holes[0].noise_sigma, 0.2);
  EXPECT_LT(rough.holes[0].noise_sigma, 0.35);
  EXPECT_EQ(smooth.holes[0].noise_sigma, 0.0);
  // Deterministic: the same draws on a second run.
  EXPECT_EQ(fill_both(p).matched.added.positions, rough.added.positions);
}

TEST(FillNoise, ACleanScansFillStaysSmooth) {
  const auto [fill, smooth] = fill_both(surface(0.0f));
  ASSERT_GT(fill.added.size(), 150u);
  EXPECT_EQ(fill.holes[0].noise_sigma, 0.0);
  EXPECT_EQ(fill.added.positions, smooth.added.positions);
}

}  // namespace
}  // namespace scanmend
