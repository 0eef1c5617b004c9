#include "scanmend/render/render_points.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/core/error.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

bool is_background(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

float luminance(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

// Pixels of the sphere's projected disc (centre and radius from the camera), sorted by their
// distance from the disc's rim.
struct Disc {
  float cx, cy, radius;
};
Disc sphere_disc(const RenderResult& r) {
  const ScreenPoint c = r.camera.project(Vec3f::Zero());
  return {c.x, c.y, r.camera.scale * 1.0f};
}

// Fraction of background pixels among those whose centres lie more than `inset` pixels inside
// the disc, and the count of non-background pixels more than `outset` pixels outside it.
struct DiscStats {
  double background_inside = 0;
  int surface_outside = 0;
  float centroid_x = 0, centroid_y = 0;
};
DiscStats disc_stats(const Image& image, const Disc& d, float inset, float outset) {
  DiscStats s;
  int inside = 0, holes = 0, covered = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float r = std::hypot(x + 0.5f - d.cx, y + 0.5f - d.cy);
      const bool bg = is_background(image, x, y);
      if (r < d.radius - inset) ++inside, holes += bg ? 1 : 0;
      if (r > d.radius + outset && !bg) ++s.surface_outside;
      if (!bg) ++covered, sx += x + 0.5, sy += y + 0.5;
    }
  s.background_inside = inside ? double(holes) / inside : 1.0;
  s.centroid_x = float(sx / std::max(covered, 1));
  s.centroid_y = float(sy / std::max(covered, 1));
  return s;
}

// Mean luminance over the disc's upper-left and lower-right quarters (towards and away from the
// default key light).
std::pair<float, float> lit_and_far(const Image& image, const Disc& d) {
  double lit = 0, far = 0;
  int n_lit = 0, n_far = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float dx = x + 0.5f - d.cx, dy = y + 0.5f - d.cy;
      if (std::hypot(dx, dy) > 0.9f * d.radius) continue;
      if (dx < -0.2f * d.radius && dy < -0.2f * d.radius) lit += luminance(image, x, y), ++n_lit;
      if (dx > 0.2f * d.radius && dy > 0.2f * d.radius) far += luminance(image, x, y), ++n_far;
    }
  return {float(lit / n_lit), float(far / n_far)};
}

PointCloud random_sphere(std::size_t n, std::uint32_t seed) {
  PointCloud c;
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f u = Vec3f(g(rng), g(rng), g(rng)).normalized();
    c.positions.push_back(u);
    c.normals.push_back(u);
  }
  return c;
}

RenderOptions small(int w = 256, int h = 256) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  return o;
}

TEST(RenderPoints, SphereIsCentredClosedAndLitFromTheUpperLeft) {
  const PointCloud sphere = test::sample_sphere(20000);
  const RenderResult r = render_points(sphere, small());
  ASSERT_EQ(r.image.width, 256);
  ASSERT_EQ(r.image.height, 256);
  ASSERT_EQ(r.image.rgb.size(), 256u * 256u * 3u);
  EXPECT_EQ(r.points_drawn, sphere.size());
  const Disc d = sphere_disc(r);
  EXPECT_NEAR(d.cx, 128.0f, 0.5f);
  EXPECT_NEAR(d.cy, 128.0f, 0.5f);
  EXPECT_NEAR(d.radius, 0.5f * 256 * (1 - 2 * 0.04f), 1.0f);
  const DiscStats s = disc_stats(r.image, d, 1.0f, r.point_radius_px + 1.0f);
  EXPECT_LT(s.background_inside, 0.01);
  EXPECT_EQ(s.surface_outside, 0);
  EXPECT_NEAR(s.centroid_x, 128.0f, 1.0f);
  EXPECT_NEAR(s.centroid_y, 128.0f, 1.0f);
  EXPECT_TRUE(is_background(r.image, 0, 0));
  EXPECT_TRUE(is_background(r.image, 255, 255));
  const auto [lit, far] = lit_and_far(r.image, d);
  EXPECT_GT(lit, far + 40.0f);
  // The spacing is the density's: 20k points on 4π, 1 / sqrt(density) = 0.0251.
  EXPECT_NEAR(r.point_spacing, 0.0251f, 0.002f);
}

TEST(RenderPoints, RandomSamplingAlsoLooksClosed) {
  // Independent uniform samples leave far larger gaps than a lattice of the same density.
  const PointCloud sphere = random_sphere(20000, 7);
  const RenderResult r = render_points(sphere, small());
  const DiscStats s = disc_stats(r.image, sphere_disc(r), 1.0f, r.point_radius_px + 1.0f);
  EXPECT_LT(s.background_inside, 0.01);
  EXPECT_EQ(s.surface_outside, 0);
}

TEST(RenderPoints, WithoutNormalsShadesFromTheDepthImage) {
  PointCloud sphere = test::sample_sphere(20000);
  sphere.normals.clear();
  const RenderResult r = render_points(sphere, small());
  const Disc d = sphere_disc(r);
  const DiscStats s = disc_stats(r.image, d, 1.0f, r.point_radius_px + 1.0f);
  EXPECT_LT(s.background_inside, 0.01);
  const auto [lit, far] = lit_and_far(r.image, d);
  EXPECT_GT(lit, far + 40.0f);
}

TEST(RenderPoints, MostlyZeroNormalsAreShadedFromTheDepthImage) {
  // A writer that fills a normal attribute it lacks with zeros: shaded as if there were none,
  // not flat (every pixel facing the viewer).
  PointCloud sphere = test::sample_sphere(20000);
  for (std::size_t i = 0; i < sphere.size(); ++i)
    if (i % 10 != 0) sphere.normals[i] = Vec3f::Zero();
  const RenderResult zeros = render_points(sphere, small());
  sphere.normals.clear();
  const RenderResult none = render_points(sphere, small());
  EXPECT_EQ(zeros.image.rgb, none.image.rgb);
  const auto [lit, far] = lit_and_far(zeros.image, sphere_disc(zeros));
  EXPECT_GT(lit, far + 40.0f);
}

TEST(RenderPoints, IgnoringNormalsShadesLikeACloudWithout) {
  PointCloud sphere = test::sample_sphere(20000);
  RenderOptions o = small();
  o.use_normals = false;
  const RenderResult ignored = render_points(sphere, o);
  EXPECT_NE(ignored.image.rgb, render_points(sphere, small()).image.rgb);
  sphere.normals.clear();
  EXPECT_EQ(ignored.image.rgb, render_points(sphere, small()).image.rgb);
}

TEST(RenderPoints, InwardNormalsLightTheSameWay) {
  PointCloud sphere = test::sample_sphere(20000);
  const RenderResult out = render_points(sphere, small());
  for (Vec3f& n : sphere.normals)
    n = -n;
  const RenderResult in = render_points(sphere, small());
  EXPECT_EQ(out.image.rgb, in.image.rgb);
}

TEST(RenderPoints, UnorientedNormalsShadeLikeOrientedOnesAwayFromTheOutline) {
  PointCloud sphere = test::sample_sphere(20000);
  const RenderResult oriented = render_points(sphere, small());
  EXPECT_TRUE(oriented.normals_oriented);
  std::mt19937 rng(3);
  for (Vec3f& n : sphere.normals)
    if (rng() & 1) n = -n;
  const RenderResult unoriented = render_points(sphere, small());
  EXPECT_FALSE(unoriented.normals_oriented);
  // Only splats just past the outline are treated differently (mirrored, not negated).
  const Disc d = sphere_disc(oriented);
  int differ_inside = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      if (std::hypot(x + 0.5f - d.cx, y + 0.5f - d.cy) > d.radius - 3 * oriented.point_radius_px)
        continue;
      for (int c = 0; c < 3; ++c)
        differ_inside +=
            std::abs(int(oriented.image.pixel(x, y)[c]) - int(unoriented.image.pixel(x, y)[c])) > 8;
    }
  EXPECT_EQ(differ_inside, 0);
}

TEST(RenderPoints, ShowsTheCloudsColours) {
  PointCloud sphere = test::sample_sphere(20000);
  for (const Vec3f& p : sphere.positions)
    sphere.colors.push_back(p.x() > 0 ? Vec3f(1, 0, 0) : Vec3f(0, 0, 1));
  RenderOptions o = small();
  o.view.azimuth_deg = 0;
  o.view.elevation_deg = 0;
  o.shading = false;
  RenderResult r = render_points(sphere, o);
  const Disc d = sphere_disc(r);
  const std::uint8_t* right = r.image.pixel(int(d.cx + 0.5f * d.radius), int(d.cy));
  const std::uint8_t* left = r.image.pixel(int(d.cx - 0.5f * d.radius), int(d.cy));
  EXPECT_EQ(right[0], 255);
  EXPECT_EQ(right[1], 0);
  EXPECT_EQ(right[2], 0);
  EXPECT_EQ(left[0], 0);
  EXPECT_EQ(left[1], 0);
  EXPECT_EQ(left[2], 255);

  o.shading = true;
  r = render_points(sphere, o);
  const std::uint8_t* shaded = r.image.pixel(int(d.cx + 0.5f * d.radius), int(d.cy));
  EXPECT_GT(shaded[0], 60);
  EXPECT_LT(shaded[0], 255);
  EXPECT_EQ(shaded[1], 0);
  EXPECT_EQ(shaded[2], 0);

  // options.colors overrides the cloud's, and use_colors = false falls back to the clay colour.
  std::vector<Vec3f> green(sphere.size(), Vec3f(0, 1, 0));
  o.shading = false;
  o.colors = green;
  r = render_points(sphere, o);
  EXPECT_EQ(r.image.pixel(int(d.cx), int(d.cy))[1], 255);
  EXPECT_EQ(r.image.pixel(int(d.cx), int(d.cy))[0], 0);
  o.colors = {};
  o.use_colors = false;
  r = render_points(sphere, o);
  std::uint8_t clay[3];
  to_bytes(o.base_color, clay);
  EXPECT_EQ(r.image.pixel(int(d.cx), int(d.cy))[0], clay[0]);
  EXPECT_EQ(r.image.pixel(int(d.cx), int(d.cy))[2], clay[2]);
}

// A sphere with a hole facing the camera (+z), its rim, and a patch on the far side.
struct HoledSphere {
  PointCloud cloud;
  std::vector<Index> rim, back;
};
HoledSphere holed_sphere() {
  HoledSphere h;
  h.cloud = test::sample_sphere(20000);
  test::punch_ball_hole(h.cloud, Vec3f(0, 0, 1), 0.3f);
  for (Index i = 0; i < h.cloud.size(); ++i) {
    const Vec3f& p = h.cloud.positions[i];
    if ((p - Vec3f(0, 0, 1)).norm() < 0.3f + 0.03f) h.rim.push_back(i);
    if (p.z() < -0.5f && std::abs(p.x()) > 0.6f) h.back.push_back(i);
  }
  return h;
}

int count_color(const Image& image, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  int n = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3)
    n += image.rgb[i] == r && image.rgb[i + 1] == g && image.rgb[i + 2] == b;
  return n;
}

TEST(RenderPoints, HighlightsRimsAndHidesThoseBehindTheSurface) {
  const HoledSphere h = holed_sphere();
  ASSERT_GT(h.rim.size(), 50u);
  RenderOptions o = small();
  o.view.azimuth_deg = 0;
  o.view.elevation_deg = 0;
  o.highlights.push_back({h.rim, Vec3f(0, 1, 0)});
  o.highlights.push_back({h.back, Vec3f(1, 0, 1)});
  RenderResult r = render_points(h.cloud, o);
  for (Index i : h.rim) {
    const ScreenPoint p = r.camera.project(h.cloud.positions[i]);
    const std::uint8_t* px = r.image.pixel(int(p.x), int(p.y));
    ASSERT_EQ(px[0], 0);
    ASSERT_EQ(px[1], 255);
    ASSERT_EQ(px[2], 0);
  }
  // The discs are larger than the surface splats but keep to the rim's neighbourhood.
  const int green = count_color(r.image, 0, 255, 0);
  EXPECT_GT(green, int(h.rim.size()));
  EXPECT_EQ(count_color(r.image, 255, 0, 255), 0);

  o.highlights[1].on_top = true;
  r = render_points(h.cloud, o);
  EXPECT_GT(count_color(r.image, 255, 0, 255), int(h.back.size()));
}

TEST(RenderPoints, SameBytesWhateverTheThreadCount) {
  const HoledSphere h = holed_sphere();
  PointCloud coloured = h.cloud;
  for (const Vec3f& p : coloured.positions)
    coloured.colors.push_back(0.5f * (p + Vec3f::Ones()));
  PointCloud bare = coloured;
  bare.normals.clear();
  RenderOptions o = small(320, 200);
  o.highlights.push_back({h.rim, Vec3f(0, 1, 0)});
  const int saved = omp_get_max_threads();
  for (const PointCloud* cloud : {&coloured, &bare}) {
    omp_set_num_threads(1);
    const RenderResult one = render_points(*cloud, o);
    omp_set_num_threads(2);
    const RenderResult two = render_points(*cloud, o);
    omp_set_num_threads(3);
    const RenderResult three = render_points(*cloud, o);
    EXPECT_EQ(one.image.rgb, two.image.rgb);
    EXPECT_EQ(one.image.rgb, three.image.rgb);
    EXPECT_EQ(one.point_spacing, two.point_spacing);
  }
  omp_set_num_threads(saved);
}

TEST(RenderPoints, SupersamplingKeepsSizeAndFraming) {
  const PointCloud sphere = test::sample_sphere(20000);
  RenderOptions o = small(200, 150);
  const RenderResult plain = render_points(sphere, o);
  o.supersampling = 2;
  const RenderResult smooth = render_points(sphere, o);
  EXPECT_EQ(smooth.image.width, 200);
  EXPECT_EQ(smooth.image.height, 150);
  EXPECT_NEAR(smooth.camera.scale, plain.camera.scale, 1e-3f);
  EXPECT_NEAR(smooth.point_radius_px, plain.point_radius_px, 1e-3f);
  EXPECT_NEAR(double(smooth.covered_pixels), double(plain.covered_pixels),
              0.03 * plain.covered_pixels);
  EXPECT_NE(smooth.image.rgb, plain.image.rgb);
}

TEST(RenderPoints, PerspectiveViewIsCentredAndClosed) {
  const PointCloud sphere = test::sample_sphere(20000);
  RenderOptions o = small();
  o.view.projection = Projection::Perspective;
  const RenderResult r = render_points(sphere, o);
  const DiscStats s = disc_stats(r.image, {128, 128, 60}, 0.0f, 1e9f);
  EXPECT_LT(s.background_inside, 0.01);
  EXPECT_NEAR(s.centroid_x, 128.0f, 1.5f);
  EXPECT_NEAR(s.centroid_y, 128.0f, 1.5f);
}

TEST(RenderPoints, CloseUpFramesTheGivenBall) {
  const PointCloud sphere = test::sample_sphere(20000);
  RenderOptions o = small();
  o.view.azimuth_deg = 0;
  o.view.elevation_deg = 0;
  o.view.look_at = Vec3f(0, 0, 1);
  o.view.view_radius = 0.25f;
  const RenderResult r = render_points(sphere, o);
  // The whole picture is surface, and the splats grew with the zoom.
  EXPECT_EQ(r.covered_pixels, 256u * 256u);
  EXPECT_GT(r.point_radius_px, 5.0f);
  EXPECT_LT(r.points_drawn, sphere.size() / 10);
}

TEST(RenderPoints, FixedRadiusAndDegenerateClouds) {
  PointCloud one;
  one.positions.push_back(Vec3f(1, 2, 3));
  RenderOptions o = small(64, 64);
  o.point_radius_px = 3;
  RenderResult r = render_points(one, o);
  EXPECT_EQ(r.point_radius_px, 3.0f);
  EXPECT_NEAR(double(r.covered_pixels), 3.14159 * 9, 6.0);
  o.point_radius_px = 0;
  r = render_points(one, o);
  EXPECT_GE(r.covered_pixels, 1u);

  const RenderResult empty = render_points(PointCloud{}, o);
  EXPECT_EQ(empty.covered_pixels, 0u);
  EXPECT_EQ(count_color(empty.image, 255, 255, 255), 64 * 64);
}

// A plane seen face-on, 100 × 100 points of spacing 0.01, with holes punched at its centre.
RenderResult plane_with_hole(float hole_radius) {
  PointCloud plane = test::sample_height_field(100, 100, 0.01f, [](float, float) { return 0.f; });
  if (hole_radius > 0) test::punch_ball_hole(plane, Vec3f(0.495f, 0.495f, 0), hole_radius);
  RenderOptions o = small();
  o.view.azimuth_deg = 0;
  o.view.elevation_deg = 0;
  o.view.look_at = Vec3f(0.495f, 0.495f, 0);
  o.view.view_radius = 0.5f;
  o.point_spacing = 0.01f;  // the same splats with and without the hole
  return render_points(plane, o);
}

TEST(RenderPoints, GapFillingClosesSplatGapsButNotRealHoles) {
  const RenderResult full = plane_with_hole(0);
  const ScreenPoint c = full.camera.project(Vec3f(0.495f, 0.495f, 0));
  EXPECT_FALSE(is_background(full.image, int(c.x), int(c.y)));
  // One missing point is a gap between splats: closed.
  const RenderResult pinhole = plane_with_hole(0.006f);
  EXPECT_FALSE(is_background(pinhole.image, int(c.x), int(c.y)));
  // A hole 10 spacings across stays open, with its rim where the points end.
  const RenderResult hole = plane_with_hole(0.05f);
  EXPECT_TRUE(is_background(hole.image, int(c.x), int(c.y)));
  const float hole_px = 0.05f * hole.camera.scale;
  int open = 0, total = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      if (std::hypot(x + 0.5f - c.x, y + 0.5f - c.y) < hole_px - 2 * hole.point_radius_px) {
        ++total;
        open += is_background(hole.image, x, y);
      }
  ASSERT_GT(total, 100);
  EXPECT_EQ(open, total);
}

TEST(RenderPoints, NonFinitePointsAreSkipped) {
  PointCloud sphere = test::sample_sphere(5000);
  RenderOptions o = small(96, 96);
  o.adaptive_radius = false;  // needs a kd-tree over usable points, so it is off with NaNs
  const RenderResult clean = render_points(sphere, o);
  sphere.positions.push_back(Vec3f(std::nanf(""), 0, 0));
  sphere.normals.push_back(Vec3f(0, 0, 1));
  sphere.positions.push_back(Vec3f(0, 1e30f, 0));  // beyond kMaxCoordinate: skipped alike
  sphere.normals.push_back(Vec3f(0, 0, 1));
  o.adaptive_radius = true;
  const RenderResult dirty = render_points(sphere, o);
  EXPECT_EQ(dirty.points_drawn, clean.points_drawn);
  EXPECT_EQ(dirty.point_spacing, clean.point_spacing);
  EXPECT_EQ(dirty.image.rgb, clean.image.rgb);
}

TEST(RenderPoints, RejectsInconsistentInput) {
  PointCloud sphere = test::sample_sphere(100);
  RenderOptions o = small(32, 32);
  o.highlights.push_back({{Index(sphere.size())}, Vec3f(1, 0, 0)});
  EXPECT_THROW(render_points(sphere, o), PreconditionError);
  o.highlights.clear();
  sphere.normals.pop_back();
  EXPECT_THROW(render_points(sphere, o), PreconditionError);
  sphere = test::sample_sphere(100);
  o.width = 0;
  EXPECT_THROW(render_points(sphere, o), PreconditionError);
}

TEST(EstimatePointSpacing, MatchesTheDensityOfAGrid) {
  const float h = 0.01f;
  const PointCloud grid = test::sample_height_field(100, 100, h, [](float, float) { return 0.f; });
  const float s = estimate_point_spacing(grid.positions);
  EXPECT_GT(s, 0.8f * h);
  EXPECT_LT(s, 1.1f * h);
  // A cloud above the subsampling limit gives the same density.
  const PointCloud big = test::sample_height_field(400, 400, h, [](float, float) { return 0.f; });
  const float sb = estimate_point_spacing(big.positions);
  EXPECT_NEAR(sb, s, 0.1f * s);
  EXPECT_EQ(estimate_point_spacing(std::vector<Vec3f>(1, Vec3f::Zero())), 0.0f);
}

}  // namespace
}  // namespace scanmend
