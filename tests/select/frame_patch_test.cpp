// Local frames, four-sided patches and the least-squares parameterization (§5.1).
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/select/four_sided_patch.h"
#include "scanmend/select/local_frame.h"
#include "scanmend/select/parameterize_patch.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

std::vector<Index> all_indices(std::size_t n) {
  std::vector<Index> v(n);
  for (Index i = 0; i < n; ++i)
    v[i] = i;
  return v;
}

TEST(LocalFrame, TiltedPlaneGivesItsNormalAndZeroResidual) {
  const Vec3f n = Vec3f(0.3f, -0.2f, 1.f).normalized();
  const Vec3f a = n.unitOrthogonal(), b = n.cross(a);
  std::vector<Vec3f> pts;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j)
      pts.push_back(Vec3f(1, 2, 3) + 0.1f * i * a + 0.1f * j * b);
  const LocalFrame f = fit_local_frame(pts, all_indices(pts.size()), n);
  EXPECT_GT(f.w.dot(n), 0.9999f);
  EXPECT_GT(std::abs(f.u.dot(a)), 0.9999f);  // the long side
  EXPECT_NEAR(f.rms_height, 0.f, 1e-4f);
  EXPECT_NEAR(f.u.cross(f.v).dot(f.w), 1.f, 1e-5f);  // right-handed
  EXPECT_GE(f.eigenvalues[0], f.eigenvalues[1]);
  const Vec3f l = f.to_local(pts[37]);
  EXPECT_LT((f.to_world(l) - pts[37]).norm(), 1e-5f);
  const LocalFrame g = recenter_frame(f, Vec3f(1, 2, 3) + 0.5f * n);
  EXPECT_LT((g.origin - Vec3f(1, 2, 3)).norm(), 1e-5f);
}

// The selector's one-pass fit (frame oriented by the patch's mean normal) equals mean_normal
// followed by fit_local_frame bit for bit, also when the normals disagree with the plane.
TEST(LocalFrame, OnePassFitWithTheMeanNormalEqualsTwoPasses) {
  const PointCloud t = test::sample_torus(40, 20, 1.f, 0.35f);
  std::vector<Index> patch;
  for (Index i = 0; i < t.size(); i += 3)
    if (t.positions[i].x() > 0.4f) patch.push_back(i);
  std::vector<Vec3f> flipped = t.normals;
  for (std::size_t i = 0; i < flipped.size(); i += 2)
    flipped[i] = -flipped[i];
  const std::vector<Vec3f>* sets[] = {&t.normals, &flipped};
  for (const std::vector<Vec3f>* normals : sets) {
    const Vec3f up = mean_normal(*normals, patch);
    const LocalFrame a = fit_local_frame(t.positions, patch, up);
    Vec3f got;
    const LocalFrame b = fit_local_frame(t.positions, *normals, patch, got);
    EXPECT_EQ(got, up);
    EXPECT_EQ(a.origin, b.origin);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.w, b.w);
    EXPECT_EQ(a.eigenvalues, b.eigenvalues);
    EXPECT_EQ(a.rms_height, b.rms_height);
    EXPECT_EQ(a.count, b.count);
  }
}

TEST(FourSidedPatch, SquareOnAPlaneAndItDoesNotJumpSheets) {
  // Two parallel sheets 0.3 apart, spacing 0.1: a ball of radius L = 0.5 would take both.
  PointCloud c = test::sample_height_field(31, 31, 0.1f, [](float, float) { return 0.f; });
  const std::size_t first = c.size();
  PointCloud top = test::sample_height_field(31, 31, 0.1f, [](float, float) { return 0.3f; });
  append_points(c, top);
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 8);
  const Index seed = 15 * 31 + 15;  // (1.5, 1.5, 0)
  const FourSidedPatch p = select_four_sided_patch(c.positions, c.normals, graph, seed, {0.5f, 2});
  // The PCA axes of a square grid patch are not unique, so count against the final frame: every
  // point of the lower sheet inside the square was reached, none of the upper one.
  std::size_t expected = 0;
  for (Index i = 0; i < first; ++i) {
    const Vec3f l = p.frame.to_local(c.positions[i]);
    expected += std::abs(l.x()) <= 0.5f && std::abs(l.y()) <= 0.5f;
  }
  EXPECT_EQ(p.indices.size(), expected);
  EXPECT_GE(p.indices.size(), 100u);
  for (Index i : p.indices) {
    EXPECT_LT(i, first) << "the patch jumped to the other sheet";
    const Vec3f l = p.frame.to_local(c.positions[i]);
    EXPECT_LE(std::max(std::abs(l.x()), std::abs(l.y())), 0.5f + 1e-4f);
  }
  EXPECT_GT(p.frame.w.z(), 0.999f);
  EXPECT_LT((p.frame.origin - Vec3f(1.5f, 1.5f, 0)).norm(), 0.1f);
  // Corners: four distinct points, each within a grid diagonal of its corner of the square.
  const float sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) {
    const Vec3f l = p.frame.to_local(c.positions[p.corners[k]]);
    EXPECT_GT(sx[k] * l.x() + sy[k] * l.y(), 2 * 0.5f - 2 * 0.1f * 1.4143f) << k;
    for (int j = 0; j < k; ++j)
      EXPECT_NE(p.corners[k], p.corners[j]);
  }
}

// A cylinder patch spanning ±60° around: the planar projection shrinks the arc by up to
// cos 60°, the least-squares map unrolls it.
TEST(ParameterizePatch, CurvedPatchIsInjectiveWithLowStretch) {
  const PointCloud cyl = test::sample_cylinder(240, 41, 1.f, 2.f);
  std::vector<Index> patch;
  std::size_t left = 0, right = 0;
  float amin = 10, amax = -10;
  for (Index i = 0; i < cyl.size(); ++i) {
    const Vec3f& p = cyl.positions[i];
    const float a = std::atan2(p.y(), p.x());
    if (std::abs(a) <= 1.0472f && p.z() >= 0.45f && p.z() <= 1.55f) {
      patch.push_back(i);
      if (std::abs(p.z() - 1.f) > 1e-3f) continue;  // extremes of the middle row
      if (a < amin) amin = a, left = patch.size() - 1;
      if (a > amax) amax = a, right = patch.size() - 1;
    }
  }
  const LocalFrame f = fit_local_frame(cyl.positions, patch, Vec3f::UnitX());
  const PatchParameterization par = parameterize_patch(cyl.positions, cyl.normals, patch, f, {});
  std::cout << "cylinder ±60°: L2 stretch mean " << par.mean_stretch << " max " << par.max_stretch
            << " (planar projection: mean " << par.projection_mean_stretch << " max "
            << par.projection_max_stretch << ")\n";
  EXPECT_TRUE(par.valid) << par.reason;
  EXPECT_EQ(par.flipped, 0u);
  EXPECT_LT(par.mean_stretch, 1.02f);
  EXPECT_LT(par.max_stretch, 1.05f);
  EXPECT_GT(par.projection_max_stretch, 1.3f);
  // Across the patch, parameter distance ≈ arc length (2.09), not the chord (1.73).
  const float arc = amax - amin;
  const float across = (par.uv[right] - par.uv[left]).norm();
  EXPECT_NEAR(across, arc, 0.03f * arc);
}

TEST(ParameterizePatch, FlatPatchIsItsProjection) {
  const PointCloud c = test::sample_height_field(15, 15, 0.1f, [](float, float) { return 0.f; });
  const std::vector<Index> idx = all_indices(c.size());
  const LocalFrame f = fit_local_frame(c.positions, idx, Vec3f::UnitZ());
  const PatchParameterization par = parameterize_patch(c.positions, c.normals, idx, f, {});
  EXPECT_TRUE(par.valid);
  EXPECT_NEAR(par.mean_stretch, 1.f, 1e-4f);
  for (std::size_t a = 0; a < idx.size(); ++a) {
    const Vec3f l = f.to_local(c.positions[a]);
    EXPECT_LT((par.uv[a] - Eigen::Vector2f(l.x(), l.y())).norm(), 1e-3f);
  }
}

// §5.1, Fig. 6: the hole's rim is fixed at its projection on the reference plane and the rest of
// the context follows; here on a gently curved cylinder patch with a hole.
TEST(ParameterizePatch, HoleBoundaryFixedByProjection) {
  const PointCloud cyl = test::sample_cylinder(240, 41, 2.f, 2.f);
  std::vector<Index> patch;
  std::vector<std::size_t> rim;
  const Vec3f hole_c(2, 0, 1);
  for (Index i = 0; i < cyl.size(); ++i) {
    const Vec3f& p = cyl.positions[i];
    const float a = std::atan2(p.y(), p.x());
    const float d = (p - hole_c).norm();
    if (std::abs(a) > 0.5f || p.z() < 0.3f || p.z() > 1.7f || d < 0.3f) continue;
    if (d < 0.36f) rim.push_back(patch.size());
    patch.push_back(i);
  }
  ASSERT_GT(rim.size(), 10u);
  const LocalFrame f = fit_local_frame(cyl.positions, patch, Vec3f::UnitX());
  const std::vector<UvConstraint> fixed = project_constraints(cyl.positions, patch, rim, f);
  const PatchParameterization par = parameterize_patch(cyl.positions, cyl.normals, patch, f, fixed);
  EXPECT_TRUE(par.valid) << par.reason;
  EXPECT_EQ(par.flipped, 0u);
  for (const UvConstraint& c : fixed)
    EXPECT_LT((par.uv[c.local] - c.uv).norm(), 2e-3f);
  EXPECT_LT(par.mean_stretch, par.projection_mean_stretch);
}

TEST(ParameterizePatch, FoldIsRejectedWithAReason) {
  // ±120° of a cylinder: the surface turns past perpendicular to any reference plane.
  const PointCloud cyl = test::sample_cylinder(120, 21, 1.f, 1.f);
  std::vector<Index> patch;
  for (Index i = 0; i < cyl.size(); ++i)
    if (std::abs(std::atan2(cyl.positions[i].y(), cyl.positions[i].x())) <= 2.1f)
      patch.push_back(i);
  const LocalFrame f = fit_local_frame(cyl.positions, patch, Vec3f::UnitX());
  const PatchParameterization par = parameterize_patch(cyl.positions, cyl.normals, patch, f, {});
  EXPECT_FALSE(par.valid);
  EXPECT_NE(par.reason.find("fold"), std::string::npos) << par.reason;
}

}  // namespace
}  // namespace scanmend
