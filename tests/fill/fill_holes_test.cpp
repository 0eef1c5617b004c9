// The hole-filling pipeline (§6) on synthetic scenes with a known surface and colour.
#include "scanmend/fill/fill_holes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/spatial/kd_tree.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

constexpr float kPeriod = 20.f;

// An asymmetric relief repeated on a 20 × 20 lattice (as in the select tests): an elongated
// bump at 30° and a round one off its axis. Only lattice translations map it onto itself.
float relief(float x, float y) {
  const float ax = std::remainder(x - 6.f, kPeriod), ay = std::remainder(y - 7.f, kPeriod);
  const float c = std::cos(0.5236f), s = std::sin(0.5236f);
  const float a = c * ax + s * ay, b = -s * ax + c * ay;
  const float bx = std::remainder(x - 6.f, kPeriod), by = std::remainder(y - 14.f, kPeriod);
  return 1.5f * std::exp(-(a * a / (2 * 3.5f * 3.5f) + b * b / (2 * 1.8f * 1.8f))) +
         1.0f * std::exp(-(bx * bx + by * by) / (2 * 2.0f * 2.0f));
}

// Vertical stripes of period 8: red and blue bands with a sharp edge.
Vec3f stripes(float x, float /*y*/) {
  const float t = std::remainder(x, 8.f);
  return std::abs(t) < 2.f ? Vec3f(0.9f, 0.1f, 0.1f) : Vec3f(0.1f, 0.2f, 0.9f);
}

/// Punches holes (planar radius `radius` around each centre) into a height field and describes
/// them as the detector would: rim = the remaining points within 1.2 spacings of the cut,
/// border = points within 1.5 of the grid's edge.
struct Punched {
  PointCloud cloud;
  HoleDetectionResult holes;
};

Punched punch(PointCloud cloud, const std::vector<Eigen::Vector2f>& centers, float radius,
              const std::function<float(float, float)>& h) {
  std::vector<Index> keep;
  for (Index i = 0; i < cloud.size(); ++i) {
    bool inside = false;
    for (const auto& c : centers)
      inside = inside ||
               std::hypot(cloud.positions[i].x() - c.x(), cloud.positions[i].y() - c.y()) < radius;
    if (!inside) keep.push_back(i);
  }
  Punched p;
  p.cloud = select_points(cloud, keep);
  const Eigen::AlignedBox3f box = bounding_box(p.cloud);
  for (std::size_t k = 0; k < centers.size(); ++k) {
    Hole hole;
    hole.id = int(k);
    hole.center = Vec3f(centers[k].x(), centers[k].y(), h(centers[k].x(), centers[k].y()));
    hole.radius = radius;
    for (Index i = 0; i < p.cloud.size(); ++i)
      if (std::hypot(p.cloud.positions[i].x() - centers[k].x(),
                     p.cloud.positions[i].y() - centers[k].y()) < radius + 1.2f)
        hole.boundary.push_back(i);
    p.holes.holes.push_back(hole);
  }
  for (Index i = 0; i < p.cloud.size(); ++i) {
    const Vec3f& q = p.cloud.positions[i];
    if (q.x() < box.min().x() + 1.5f || q.x() > box.max().x() - 1.5f ||
        q.y() < box.min().y() + 1.5f || q.y() > box.max().y() - 1.5f)
      p.holes.border.push_back(i);
  }
  return p;
}

float rms_height_error(const PointCloud& added, const std::function<float(float, float)>& h) {
  double sum = 0;
  for (const Vec3f& p : added.positions)
    sum += std::pow(p.z() - h(p.x(), p.y()), 2);
  return float(std::sqrt(sum / std::max<std::size_t>(added.size(), 1)));
}

float mean_color_error(const PointCloud& added) {
  double sum = 0;
  for (std::size_t i = 0; i < added.size(); ++i)
    sum += (added.colors[i] - stripes(added.positions[i].x(), added.positions[i].y())).norm();
  return float(sum / std::max<std::size_t>(added.size(), 1));
}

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

Punched relief_scene(const std::vector<Eigen::Vector2f>& centers) {
  return punch(test::sample_height_field(80, 80, 1.f, relief), centers, 5.f, relief);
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

TEST(FillHoles, SmoothFillOnSphereCapStaysOnTheSphere) {
  PointCloud cloud = test::sample_sphere(6000, 1.f);
  const Vec3f pole(0, 0, 1);
  test::punch_ball_hole(cloud, pole, 0.3f);
  HoleDetectionResult holes;
  Hole hole;
  hole.center = Vec3f(0, 0, 0.955f);
  hole.normal = Vec3f::UnitZ();
  hole.radius = 0.3f;
  for (Index i = 0; i < cloud.size(); ++i)
    if ((cloud.positions[i] - pole).norm() < 0.3f + 0.05f) hole.boundary.push_back(i);
  holes.holes.push_back(hole);
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(cloud, holes, opt);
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
