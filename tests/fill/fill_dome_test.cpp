// The hole's smooth surface under a dome (docs/fill.md, "Session 5: shape under domes"): a
// peaked bump whose summit is punched out, on a scan whose heights are noisy but whose normals
// are the input's own (exact here). The heights of a band 3 spacings wide fix the rim's slope
// only loosely; the input's normals fix it, and the middle of the hole is an extrapolation of
// that slope.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/fill/fill_holes.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

using test::punch;
using test::Punched;

constexpr float kCenter = 30.f;  // the bump's axis and the hole's centre, grid units
constexpr float kHoleRadius = 8.f;

// A Gaussian bump 10 spacings high and 6 wide: its curvature is concentrated in the middle,
// which a spline fitted to the rim band's heights alone under-predicts (summit ~2 s low).
float bump(float x, float y) {
  const float r2 = (x - kCenter) * (x - kCenter) + (y - kCenter) * (y - kCenter);
  return 10.f * std::exp(-r2 / (2 * 6.f * 6.f));
}

/// The bump on a 61 × 61 unit grid with exact normals, its heights with Gaussian noise of
/// deviation 0.3 spacing, and the summit punched out.
Punched noisy_bump(unsigned seed) {
  PointCloud c = test::sample_height_field(61, 61, 1.f, bump);
  test::add_height_noise(c, 0.3f, seed);
  return punch(c, {Eigen::Vector2f(kCenter, kCenter)}, kHoleRadius, bump);
}

struct HeightErrors {
  float mean = 0;    // mean |z − bump| of the new points
  float summit = 0;  // bump − z at the new point nearest to the axis (> 0: below the truth)
};

HeightErrors errors(const PointCloud& added) {
  HeightErrors e;
  float nearest = std::numeric_limits<float>::infinity();
  for (const Vec3f& p : added.positions) {
    const float d = bump(p.x(), p.y()) - p.z();
    e.mean += std::abs(d);
    const float r = std::hypot(p.x() - kCenter, p.y() - kCenter);
    if (r < nearest) nearest = r, e.summit = d;
  }
  e.mean /= float(std::max<std::size_t>(added.size(), 1));
  return e;
}

FillResult smooth_fill(const Punched& p, float rim_slope_spacings) {
  FillOptions o;
  o.method = FillMethod::Smooth;  // the hole's spline is the fill: nothing copied on top
  o.rim_slope_spacings = rim_slope_spacings;
  return fill_holes(p.cloud, p.holes, o);
}

// Three noise draws: with the input's normals, the fill's mean height error is at most 0.75 of
// the heights-only fill's and its summit is nearer the truth (measured: mean |e| 0.89 / 0.84 /
// 1.10 → 0.60 / 0.57 / 0.68 spacings, summit 2.5 / 2.4 / 2.9 → 1.8 / 1.8 / 2.0 below).
TEST(FillDome, InputNormalsFixTheRimSlopeOfANoisyBump) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Punched p = noisy_bump(seed);
    ASSERT_TRUE(p.cloud.has_normals());
    const FillResult heights = smooth_fill(p, 0.f), slopes = smooth_fill(p, 1.f);
    ASSERT_GT(heights.added.size(), 100u);
    ASSERT_GT(slopes.added.size(), 100u);
    const HeightErrors eh = errors(heights.added), es = errors(slopes.added);
    std::cout << "seed " << seed << ": mean |error| heights only " << eh.mean << ", with slopes "
              << es.mean << "; summit " << eh.summit << " → " << es.summit << '\n';
    EXPECT_LT(es.mean, 0.75f * eh.mean);
    EXPECT_LT(std::abs(es.summit), std::abs(eh.summit));
  }
}

// Estimated normals are computed from the same noisy heights (one-sided at the rim) and add no
// information: without input normals the slope option changes nothing, bit for bit.
TEST(FillDome, EstimatedNormalsAreNotUsedForSlopes) {
  Punched p = noisy_bump(1);
  p.cloud.normals.clear();
  const FillResult heights = smooth_fill(p, 0.f), slopes = smooth_fill(p, 1.f);
  ASSERT_GT(heights.added.size(), 100u);
  EXPECT_EQ(heights.added.positions, slopes.added.positions);
  EXPECT_EQ(heights.added.normals, slopes.added.normals);
}

}  // namespace
}  // namespace scanmend
