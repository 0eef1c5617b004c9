// The hole-filling pipeline (§6) on synthetic scenes with a known surface and colour.
#include "scanmend/fill/fill_holes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <omp.h>

#include "fill_scenes.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/smooth_fill.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

using test::mean_color_error;
using test::punch;
using test::Punched;
using test::relief;
using test::relief_scene;
using test::rms_height_error;
using test::stripes;

/// Median distance from each point of `pts` to its nearest other point of `pts`.
float median_nn(const std::vector<Vec3f>& pts) {
  const KdTree tree(pts);
  std::vector<float> d;
  std::vector<Neighbor> nb;
  for (const Vec3f& p : pts) {
    tree.knn(p, 2, nb);
    if (nb.size() == 2) d.push_back(std::sqrt(nb[1].sq_distance));
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

/// RMS height errors against `truth` of two smooth fills of `p`: with the default options, and
/// with `change` applied to them. Both must add points.
/// `both` (optional) is applied to both first.
std::pair<float, float> smooth_fill_errors(const Punched& p,
                                           const std::function<void(FillOptions&)>& change,
                                           const std::function<float(float, float)>& truth,
                                           const std::function<void(FillOptions&)>& both = {}) {
  FillOptions base, changed;
  base.method = changed.method = FillMethod::Smooth;
  // The surfaces are compared, not the scan's noise continued on them (fill_noise_test.cpp).
  base.match_noise = changed.match_noise = false;
  if (both) both(base), both(changed);
  change(changed);
  const FillResult rb = fill_holes(p.cloud, p.holes, base);
  const FillResult rc = fill_holes(p.cloud, p.holes, changed);
  EXPECT_GT(rb.added.size(), 50u);
  EXPECT_GT(rc.added.size(), 50u);
  return {rms_height_error(rb.added, truth), rms_height_error(rc.added, truth)};
}

TEST(FillHoles, ContextFillReproducesRepeatedRelief) {
  const Punched p = relief_scene({{46.f, 47.f}});
  const FillResult ctx = fill_holes(p.cloud, p.holes);
  FillOptions smooth_opt;
  smooth_opt.method = FillMethod::Smooth;
  const FillResult smooth = fill_holes(p.cloud, p.holes, smooth_opt);
  ASSERT_EQ(ctx.holes.size(), 1u);
  EXPECT_EQ(ctx.holes[0].method, FillMethod::Context) << ctx.holes[0].reason;
  EXPECT_EQ(smooth.holes[0].method, FillMethod::Smooth);
  ASSERT_GT(ctx.added.size(), 50u);
  ASSERT_GT(smooth.added.size(), 50u);
  const float e_ctx = rms_height_error(ctx.added, relief);
  const float e_smooth = rms_height_error(smooth.added, relief);
  std::cout << "relief RMS height error: context " << e_ctx << ", smooth " << e_smooth << '\n';
  EXPECT_LT(e_ctx, 0.3f * e_smooth);
  EXPECT_LT(e_ctx, 0.1f);
  EXPECT_EQ(ctx.added_hole_id.size(), ctx.added.size());
  EXPECT_EQ(ctx.added.normals.size(), ctx.added.size());
  EXPECT_TRUE(ctx.added.colors.empty());
}

// The relief on a broad dome centred on the hole: the source, a disc drawn around an exact
// lattice copy of the hole's relief (26, 27), lacks the dome. The thin-plate displacement puts
// the copy's detail on the hole's own smooth surface; the paper's harmonic warp can only
// interpolate the rim's offset and leaves the dome's middle out.
TEST(FillHoles, ThinPlateDisplacementKeepsTheHolesCurvature) {
  const auto domed = [](float x, float y) {
    const float d2 = (x - 46.f) * (x - 46.f) + (y - 47.f) * (y - 47.f);
    return relief(x, y) + 4.f * std::exp(-d2 / (2 * 10.f * 10.f));
  };
  const Punched p =
      punch(test::sample_height_field(80, 80, 1.f, domed), {{46.f, 47.f}}, 5.f, domed);
  HoleChoice choice;
  for (Index i = 0; i < p.cloud.size(); ++i)
    if (std::hypot(p.cloud.positions[i].x() - 26.f, p.cloud.positions[i].y() - 27.f) < 9.f)
      choice.geometry.source_region.push_back(i);
  FillOptions thin, laplace, smooth;
  thin.choices = laplace.choices = {choice};
  laplace.geometry_warp = GeometryWarp::Laplace;
  smooth.method = FillMethod::Smooth;
  // The heights-only smooth surface, the T_hole the copy's detail is put on: with the input's
  // normals (exact here) the smooth fill also fits the rim's slopes (FillOptions::
  // rim_slope_spacings, docs/fill.md "Session 5"), and over this relief that is another surface.
  smooth.rim_slope_spacings = 0;
  const FillResult rt = fill_holes(p.cloud, p.holes, thin);
  const FillResult rl = fill_holes(p.cloud, p.holes, laplace);
  const FillResult rs = fill_holes(p.cloud, p.holes, smooth);
  ASSERT_EQ(rt.holes[0].method, FillMethod::Context) << rt.holes[0].reason;
  ASSERT_EQ(rl.holes[0].method, FillMethod::Context) << rl.holes[0].reason;
  const float et = rms_height_error(rt.added, domed), el = rms_height_error(rl.added, domed),
              es = rms_height_error(rs.added, domed);
  std::cout << "relief on a dome, RMS height error: thin-plate " << et << ", Laplace " << el
            << ", smooth " << es << '\n';
  EXPECT_LT(et, 0.75f * el);  // measured 0.28 vs 0.43 (the rest is the spline's dome error)
  EXPECT_LT(et, 0.75f * es);
}

// Cross-validation smooths noise and keeps shape: a smooth bowl sampled on a ring (the rim
// band's shape), with and without noise; the spline is scored inside the ring, where it
// extrapolates as the hole's surface does.
TEST(ThinPlateSpline, CrossValidatedSmoothingFollowsTheNoise) {
  const auto bowl = [](float x, float y) { return 0.02f * (x * x + y * y) + 0.1f * x; };
  std::vector<Vec3f> clean, noisy;
  PointCloud ring;
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j) {
      const float r = std::hypot(float(i), float(j));
      if (r >= 6.f && r < 10.f) ring.positions.emplace_back(float(i), float(j), bowl(i, j));
    }
  clean = ring.positions;
  test::add_height_noise(ring, 0.3f, 11);
  noisy = ring.positions;
  const auto inner_error = [&](const ThinPlateSpline& t) {
    double sum = 0;
    int n = 0;
    for (float x = -5; x <= 5; x += 1)
      for (float y = -5; y <= 5; y += 1)
        if (std::hypot(x, y) < 5.5f) sum += std::pow(t.height(x, y) - bowl(x, y), 2), ++n;
    return std::sqrt(sum / n);
  };
  const double l_clean = gcv_lambda(clean, 10.f), l_noisy = gcv_lambda(noisy, 10.f);
  const double e_interp = inner_error(ThinPlateSpline(noisy, 10.f));
  const double e_gcv = inner_error(ThinPlateSpline(noisy, 10.f, l_noisy));
  const double e_clean = inner_error(ThinPlateSpline(clean, 10.f, l_clean));
  std::cout << "bowl inside a ring: lambda clean " << l_clean << ", noisy " << l_noisy
            << "; RMS error clean " << e_clean << ", noisy interpolating " << e_interp
            << ", noisy cross-validated " << e_gcv << '\n';
  EXPECT_GT(l_noisy, 100 * l_clean);
  EXPECT_LT(e_clean, 0.02);
  EXPECT_LT(e_gcv, 0.5 * e_interp);
}

/// A flat top (z = 0, x ≤ edge_x) with a sharp edge into a slope of 4 (76°) down, sampled at
/// unit spacing along the surface, every other row shifted by half a spacing (so that in the
/// plane the slope's samples crowd together and zig-zag, as a mesh's vertices on the rocker
/// arm's edges do).
PointCloud flat_top_with_edge(float& edge_x) {
  edge_x = 53.f;
  const float slope = 4.f, step = 1.f / std::sqrt(1 + slope * slope);
  PointCloud c;
  const Vec3f up = Vec3f::UnitZ(), down = Vec3f(slope, 0.f, 1.f).normalized();
  for (int y = 0; y < 60; ++y) {
    const float shift = (y & 1) ? 0.5f : 0.f;
    for (int i = 0; float(i) + shift <= edge_x; ++i)
      c.positions.emplace_back(float(i) + shift, float(y), 0.f), c.normals.push_back(up);
    for (int k = 0; k < 10; ++k) {
      const float dx = (float(k) + 1.f - shift) * step;
      c.positions.emplace_back(edge_x + dx, float(y), -slope * dx), c.normals.push_back(down);
    }
  }
  return c;
}

// A flat hole whose rim band runs over that edge (the rocker arm's holes next to an
// edge). Fitted to the whole band, the nearly interpolating spline bends with the edge into the
// hole; fitted near the rim (the default), it stays flat. The heights' spline alone: the rim's
// implicit surface rounds the edge (docs/fill.md, "Session 12"; 0.33 here).
TEST(FillHoles, SmoothSurfaceIsFittedNearTheRimNotOverAnEdge) {
  float edge_x = 0;
  const PointCloud cloud = flat_top_with_edge(edge_x);
  const auto flat = [](float, float) { return 0.f; };
  const Punched p = punch(cloud, {{edge_x - 8.5f, 30.f}}, 8.f, flat);
  const auto [en, ew] = smooth_fill_errors(
      p, [](FillOptions& o) { o.spline_band_spacings = 0; }, flat,
      [](FillOptions& o) { o.implicit_surface = false; });
  std::cout << "flat hole next to an edge, RMS height error: near the rim " << en << ", whole band "
            << ew << '\n';
  EXPECT_LT(en, 0.25f);  // measured 0.0094 vs 0.30
  EXPECT_LT(en, 0.5f * ew);
}

// A copy whose rim band lies on one side of the hole only (here a hand-drawn half disc): its
// thin-plate spline would extrapolate across the hole, so the hole is filled smoothly instead,
// and the report says why.
TEST(FillHoles, CopyWhoseBandDoesNotSurroundTheHoleFallsBackToSmooth) {
  const Punched p = relief_scene({{46.f, 47.f}});
  HoleChoice half, whole;
  for (Index i = 0; i < p.cloud.size(); ++i) {
    const float dx = p.cloud.positions[i].x() - 26.f, dy = p.cloud.positions[i].y() - 27.f;
    if (std::hypot(dx, dy) >= 9.f) continue;
    whole.geometry.source_region.push_back(i);
    if (dx < -1.f) half.geometry.source_region.push_back(i);
  }
  FillOptions opt_half, opt_whole;
  opt_half.choices = {half};
  opt_whole.choices = {whole};
  const FillResult rh = fill_holes(p.cloud, p.holes, opt_half);
  const FillResult rw = fill_holes(p.cloud, p.holes, opt_whole);
  EXPECT_EQ(rw.holes[0].method, FillMethod::Context) << rw.holes[0].reason;
  EXPECT_EQ(rh.holes[0].method, FillMethod::Smooth) << rh.holes[0].reason;
  EXPECT_NE(rh.holes[0].reason.find("directions"), std::string::npos) << rh.holes[0].reason;
  EXPECT_GT(rh.added.size(), 50u);
}

// A copy of relief glued into a flat part (the relief fades out for x > 50): the warp pins the
// copied band onto the flat rim band, but without the seam blend the relief just inside it meets
// the rim with a step (FillOptions::seam_feather_spacings, docs/fill.md "Session 6"). With it the
// new points next to the rim lie on the rim's surface, and the middle keeps the copied relief.
TEST(FillHoles, CopiedDetailIsBlendedIntoTheRimNotStepped) {
  const auto fading = [](float x, float y) {
    const float t = std::clamp((60.f - x) / 10.f, 0.f, 1.f);
    return relief(x, y) * t * t * (3 - 2 * t);
  };
  const Eigen::Vector2f c(76.f, 40.f);
  const float radius = 9.f;
  const Punched p = punch(test::sample_height_field(96, 80, 1.f, fading), {c}, radius, fading);
  HoleChoice choice;
  for (Index i = 0; i < p.cloud.size(); ++i)
    if (std::hypot(p.cloud.positions[i].x() - 26.f, p.cloud.positions[i].y() - 47.f) < 14.f)
      choice.geometry.source_region.push_back(i);
  FillOptions blended, stepped;
  blended.choices = stepped.choices = {choice};
  stepped.seam_feather_spacings = 0;
  const FillResult rb = fill_holes(p.cloud, p.holes, blended);
  const FillResult rs = fill_holes(p.cloud, p.holes, stepped);
  ASSERT_EQ(rb.holes[0].method, FillMethod::Context) << rb.holes[0].reason;
  ASSERT_EQ(rs.holes[0].method, FillMethod::Context) << rs.holes[0].reason;
  // Mean |height| off the flat rim surface of the new points within a spacing of the rim, and
  // the spread of heights of those more than 4 spacings inside it.
  const auto rim_step = [&](const PointCloud& added) {
    double sum = 0;
    int count = 0;
    for (const Vec3f& q : added.positions)
      if (std::hypot(q.x() - c.x(), q.y() - c.y()) > radius - 1.f) sum += std::abs(q.z()), ++count;
    return count ? float(sum / count) : 0.f;
  };
  const auto middle_relief = [&](const PointCloud& added) {
    double sum = 0, sum2 = 0;
    int count = 0;
    for (const Vec3f& q : added.positions)
      if (std::hypot(q.x() - c.x(), q.y() - c.y()) < radius - 4.f)
        sum += q.z(), sum2 += double(q.z()) * q.z(), ++count;
    return count > 1 ? float(std::sqrt(std::max(0.0, sum2 / count - sum * sum / count / count)))
                     : 0.f;
  };
  const float step_b = rim_step(rb.added), step_s = rim_step(rs.added);
  const float relief_b = middle_relief(rb.added), relief_s = middle_relief(rs.added);
  std::cout << "copied relief in a flat hole: mean |z| within 1 of the rim " << step_b
            << " blended, " << step_s << " not; height spread in the middle " << relief_b << ", "
            << relief_s << '\n';
  EXPECT_LT(step_b, 0.5f * step_s);
  EXPECT_GT(relief_s, 0.2f);  // the copy brought relief into the hole
  EXPECT_NEAR(relief_b, relief_s, 0.1f * relief_s);
}

// A depth camera's frame: a tilted plane whose heights are quantised in steps of 0.7 spacing
// (the Kinect's depth near its holes: 0.56–1.1 spacings, docs/detect.md), a step every two
// spacings or so. The nearly interpolating rim spline follows the steps of the rim band into
// the hole; smoothed by cross-validation (FillOptions::cross_validate_hole_spline) it follows
// the plane.
TEST(FillHoles, CrossValidatedRimSplineIgnoresDepthSteps) {
  const auto plane = [](float x, float y) { return 0.31f * x + 0.17f * y; };
  const auto stepped = [&](float x, float y) { return 0.7f * std::round(plane(x, y) / 0.7f); };
  Punched p = punch(test::sample_height_field(60, 60, 1.f, stepped), {{30.f, 30.f}}, 9.f, stepped);
  p.cloud.normals.clear();  // a depth frame has none (with them the slope spline is used)
  const auto [ep, eg] = smooth_fill_errors(
      p, [](FillOptions& o) { o.cross_validate_hole_spline = true; }, plane);
  std::cout << "quantised plane, RMS height error: interpolating " << ep << ", cross-validated "
            << eg << '\n';
  EXPECT_LT(eg, 0.3f * ep);  // measured 0.0049 against 0.126
}

TEST(FillHoles, NewPointsAtRimDensityAndOffExistingPoints) {
  const Punched p = relief_scene({{46.f, 47.f}});
  for (FillMethod m : {FillMethod::Context, FillMethod::Smooth}) {
    FillOptions opt;
    opt.method = m;
    const FillResult r = fill_holes(p.cloud, p.holes, opt);
    ASSERT_GT(r.added.size(), 50u);
    const float input_nn = median_nn(p.cloud.positions);
    const float added_nn = median_nn(r.added.positions);
    EXPECT_NEAR(added_nn / input_nn, 1.f, 0.15f) << fill_method_name(m);
    // Coverage: every removed grid point has an output point nearer than a spacing (no gaps),
    // and the new points are not stacked on the input.
    std::vector<Vec3f> flat;  // gaps are measured in the plane: the smooth fill's shape error
    for (const Vec3f& q : r.added.positions)  // on the bump is not a gap
      flat.emplace_back(q.x(), q.y(), 0.f);
    for (const Vec3f& q : p.cloud.positions)
      flat.emplace_back(q.x(), q.y(), 0.f);
    const KdTree flat_tree(flat);
    const KdTree input_tree(p.cloud.positions);
    for (const Vec3f& q : r.added.positions)
      EXPECT_GE(std::sqrt(input_tree.nearest(q).sq_distance), 0.5f * input_nn);
    std::size_t far = 0, removed = 0;
    for (int x = 41; x <= 51; ++x)
      for (int y = 42; y <= 52; ++y) {
        if (std::hypot(x - 46.f, y - 47.f) >= 5.f) continue;
        ++removed;
        const float d = std::sqrt(flat_tree.nearest(Vec3f(float(x), float(y), 0.f)).sq_distance);
        far += d > 0.8f * input_nn;
      }
    EXPECT_LE(far, removed / 50) << fill_method_name(m) << ": " << far << " of " << removed;
  }
}

TEST(FillHoles, StripedColourContinuesThroughTheHole) {
  PointCloud cloud = test::sample_height_field(80, 80, 1.f, [](float, float) { return 0.f; });
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(stripes(q.x(), q.y()));
  const Punched p = punch(cloud, {{40.f, 40.f}}, 5.f, [](float, float) { return 0.f; });
  const FillResult ctx = fill_holes(p.cloud, p.holes);
  FillOptions smooth_opt;
  smooth_opt.method = FillMethod::Smooth;
  const FillResult smooth = fill_holes(p.cloud, p.holes, smooth_opt);
  ASSERT_EQ(ctx.added.colors.size(), ctx.added.size());
  ASSERT_EQ(smooth.added.colors.size(), smooth.added.size());
  ASSERT_GT(ctx.added.size(), 50u);
  EXPECT_TRUE(ctx.holes[0].color.used);
  const float e_ctx = mean_color_error(ctx.added), e_smooth = mean_color_error(smooth.added);
  std::cout << "stripes mean colour error: context " << e_ctx << ", harmonic " << e_smooth << '\n';
  EXPECT_LT(e_ctx, 0.4f * e_smooth);
}

// Harmonic colours blur the stripes within a few spacings of the rim; blended into the nearest
// input point's colour there (FillOptions::rim_texture_spacings) the stripes run on into the
// hole, and deeper inside the colours are the harmonic ones.
TEST(FillHoles, HarmonicColoursContinueTheRimsTextureAtTheSeam) {
  PointCloud cloud = test::sample_height_field(80, 80, 1.f, [](float, float) { return 0.f; });
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(stripes(q.x(), q.y()));
  const Punched p = punch(cloud, {{40.f, 40.f}}, 9.f, [](float, float) { return 0.f; });
  FillOptions options;
  options.method = FillMethod::Smooth;
  options.color_synthesis_margin = 0;  // the harmonic colours themselves (stripes synthesize)
  options.rim_texture_spacings = 0;
  const FillResult plain = fill_holes(p.cloud, p.holes, options);
  options.rim_texture_spacings = 4;
  const FillResult blended = fill_holes(p.cloud, p.holes, options);
  ASSERT_EQ(plain.added.positions, blended.added.positions);
  const KdTree input(p.cloud.positions);
  // The fill's spacing unit (the detector's, or estimated like this when the holes give none).
  const float reach = 4 * estimate_spacing(input).median_kth;
  double near_plain = 0, near_blended = 0;
  std::size_t near = 0, deep = 0, deep_same = 0;
  for (std::size_t i = 0; i < plain.added.size(); ++i) {
    const Vec3f& q = plain.added.positions[i];
    const float truth_error_plain = (plain.added.colors[i] - stripes(q.x(), q.y())).norm();
    const float truth_error_blended = (blended.added.colors[i] - stripes(q.x(), q.y())).norm();
    const float d = std::sqrt(input.nearest(q).sq_distance);
    if (d < 0.5f * reach) {
      near_plain += truth_error_plain, near_blended += truth_error_blended, ++near;
    } else if (d > reach) {
      ++deep;
      deep_same += plain.added.colors[i] == blended.added.colors[i];
    }
  }
  ASSERT_GT(near, 50u);
  ASSERT_GT(deep, 20u);
  std::cout << "stripes within 2 spacings of the rim: harmonic " << near_plain / double(near)
            << ", blended " << near_blended / double(near) << '\n';
  EXPECT_LT(near_blended, 0.7 * near_plain);
  EXPECT_EQ(deep_same, deep);
}

TEST(FillHoles, SmoothFillOnSphereCapStaysOnTheSphere) {
  const Punched p = test::sphere_cap_scene();
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(p.cloud, p.holes, opt);
  ASSERT_GT(r.added.size(), 30u);
  const float spacing = std::sqrt(4 * std::numbers::pi_v<float> / 6000);
  double worst = 0, sum = 0;
  for (std::size_t i = 0; i < r.added.size(); ++i) {
    const float d = std::abs(r.added.positions[i].norm() - 1.f);
    worst = std::max<double>(worst, d);
    sum += d;
    EXPECT_GT(r.added.normals[i].dot(r.added.positions[i].normalized()), 0.95f);
  }
  EXPECT_LT(sum / r.added.size(), 0.05 * spacing);
  EXPECT_LT(worst, 0.25 * spacing);
  EXPECT_EQ(r.holes[0].method, FillMethod::Smooth);
}

// A clump of 40 points 1e17 away (its voxel coordinates ~1e18 cells) neither breaks the
// candidate cover nor the fill: the cap is filled by a copy and stays on the sphere.
TEST(FillHoles, FarClusterLeavesTheFillOnTheSurface) {
  Punched p = test::sphere_cap_scene();
  PointCloud clump;
  for (int i = 0; i < 40; ++i)
    clump.positions.push_back(Vec3f::Constant(1e17f) +
                              1e15f * Vec3f(float(i % 4), float(i / 4 % 5), float(i / 20)));
  append_points(p.cloud, clump);  // normal 0 for the clump, as a merged scan would carry it
  const FillResult r = fill_holes(p.cloud, p.holes, {});
  ASSERT_GT(r.added.size(), 30u);
  EXPECT_EQ(r.holes[0].method, FillMethod::Context) << r.holes[0].reason;
  const float spacing = std::sqrt(4 * std::numbers::pi_v<float> / 6000);
  double sum = 0;
  for (const Vec3f& q : r.added.positions)
    sum += std::abs(q.norm() - 1.f);
  EXPECT_LT(sum / r.added.size(), 0.1 * spacing);
}

// Per-point arrays that disagree with the positions are a broken precondition, not a read past
// their end (it was one: the far-clump test above once appended positions alone).
TEST(FillHoles, InconsistentCloudIsRejected) {
  Punched p = test::sphere_cap_scene();
  ASSERT_TRUE(p.cloud.has_normals());
  p.cloud.positions.push_back(Vec3f(0, 0, -2));
  EXPECT_THROW(fill_holes(p.cloud, p.holes, {}), PreconditionError);
}

TEST(FillHoles, OutputKeepsInputPointsFirstAndUnchanged) {
  PointCloud cloud = test::sample_height_field(60, 60, 1.f, relief);
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(stripes(q.x(), q.y()));
  const Punched p = punch(cloud, {{30.f, 30.f}}, 4.f, relief);
  const FillResult r = fill_holes(p.cloud, p.holes);
  const PointCloud out = filled_cloud(p.cloud, r);
  ASSERT_EQ(out.size(), p.cloud.size() + r.added.size());
  ASSERT_GT(r.added.size(), 0u);
  const ScalarField* ids = out.find_field("hole_id");
  ASSERT_NE(ids, nullptr);
  EXPECT_EQ(ids->type, ScalarType::Int32);
  for (std::size_t i = 0; i < p.cloud.size(); ++i) {
    ASSERT_EQ(out.positions[i], p.cloud.positions[i]);
    ASSERT_EQ(out.colors[i], p.cloud.colors[i]);
    ASSERT_EQ(out.normals[i], p.cloud.normals[i]);
    ASSERT_EQ(ids->values[i], -1.0);
  }
  for (std::size_t i = 0; i < r.added.size(); ++i) {
    ASSERT_EQ(out.positions[p.cloud.size() + i], r.added.positions[i]);
    ASSERT_EQ(ids->values[p.cloud.size() + i], 0.0);
  }
}

TEST(FillHoles, SelectedIdsOnlyAndUnknownIdRejected) {
  const Punched p = relief_scene({{20.f, 20.f}, {55.f, 50.f}});
  FillOptions opt;
  opt.ids = {1};
  const FillResult r = fill_holes(p.cloud, p.holes, opt);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(r.holes[0].hole_id, 1);
  for (int id : r.added_hole_id)
    EXPECT_EQ(id, 1);
  opt.ids = {7};
  EXPECT_ANY_THROW(fill_holes(p.cloud, p.holes, opt));
}

TEST(FillHoles, DeterministicWhateverTheThreadCount) {
  const Punched p = relief_scene({{20.f, 20.f}, {55.f, 50.f}});
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const FillResult one = fill_holes(p.cloud, p.holes);
  omp_set_num_threads(2);
  const FillResult two = fill_holes(p.cloud, p.holes);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.added.size(), two.added.size());
  EXPECT_EQ(one.added.positions, two.added.positions);
  EXPECT_EQ(one.added.normals, two.added.normals);
  EXPECT_EQ(one.added_hole_id, two.added_hole_id);
}

}  // namespace
}  // namespace scanmend
