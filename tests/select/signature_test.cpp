// Signatures f1–f6 / g1–g9, the similarity of Eqs. 8–9, and the polar descriptor's shifts.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/select/patch_signature.h"
#include "scanmend/select/polar_descriptor.h"
#include "scanmend/select/principal_curvatures.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

TEST(PatchSignature, SphereOfKnownCurvature) {
  const float radius = 2.f;
  PointCloud s = test::sample_sphere(4000, radius);
  const KdTree tree(s.positions);
  const PrincipalCurvatures pc = estimate_principal_curvatures(s, tree);
  std::vector<Index> cap;  // a cap around the north pole
  for (Index i = 0; i < s.size(); ++i)
    if (s.positions[i].z() > 1.2f) cap.push_back(i);
  s.colors.assign(s.size(), Vec3f(0.2f, 0.5f, 0.9f));
  s.colors[cap[3]] = Vec3f(0.9f, 0.1f, 0.4f);
  const PatchSignature sig = compute_patch_signature(pc.k1, pc.k2, s.colors, cap);
  EXPECT_EQ(sig.count, cap.size());
  for (int j : {0, 3})
    EXPECT_NEAR(sig.geometry[j], 1 / radius, 0.02f);  // means
  for (int j : {1, 4})
    EXPECT_NEAR(sig.geometry[j], 1 / radius, 0.06f);  // maxima
  for (int j : {2, 5})
    EXPECT_NEAR(sig.geometry[j], 1 / radius, 0.06f);                  // minima
  EXPECT_GE(sig.geometry[0], sig.geometry[3]);                        // κ1 ≥ κ2
  EXPECT_NEAR(sig.color[0], 0.2f + 0.7f / float(cap.size()), 1e-5f);  // mean R
  EXPECT_FLOAT_EQ(sig.color[1], 0.9f);                                // max R
  EXPECT_FLOAT_EQ(sig.color[2], 0.2f);                                // min R
  EXPECT_FLOAT_EQ(sig.color[7], 0.9f);                                // max B
  EXPECT_FLOAT_EQ(sig.color[8], 0.4f);                                // min B
}

TEST(PatchSignature, SimilarityOfEquations8And9) {
  const std::vector<float> ref = {0, 0};
  const std::vector<float> others = {1, 2, 0.5f, 0, 0, 2};  // three patches
  const std::vector<float> w = {1, 1};
  const std::vector<float> s = signature_similarity(ref, others, w, 2.f);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FLOAT_EQ(s[0], 0.f);                // farthest in both: (1 − 1)² twice
  EXPECT_FLOAT_EQ(s[1], (0.25f + 1.f) / 2);  // (1 − 0.5)², (1 − 0)²
  EXPECT_FLOAT_EQ(s[2], 0.5f);
  const std::vector<float> w2 = {3, 1};
  EXPECT_FLOAT_EQ(signature_similarity(ref, others, w2, 1.f)[1], (3 * 0.5f + 1) / 4);
  EXPECT_THROW(signature_similarity(ref, others, std::vector<float>{0, 0}), PreconditionError);
}

// Points on exact polar rings every 1°: rotating them by 45° or mirroring them maps the set onto
// itself, so the descriptor of the moved copy must match the original at exactly that shift.
struct PolarScene {
  std::vector<Vec3f> pos, col;
  std::vector<Index> idx;
};
PolarScene polar_scene(float rotate_deg, bool mirror) {
  PolarScene s;
  for (int ring = 0; ring < 12; ++ring) {
    const float rho = 1.f + 0.25f * ring;
    for (int deg = 0; deg < 360; ++deg) {
      const float phi = deg * float(std::numbers::pi) / 180;
      const float r = std::cos(phi) * (0.6f + 0.1f * rho) + 0.3f * std::sin(3 * phi + rho);
      const float height = 0.2f * std::sin(2 * phi + 0.5f * rho) + 0.1f * std::cos(phi);
      const float psi = (mirror ? -phi : phi) + rotate_deg * float(std::numbers::pi) / 180;
      s.pos.emplace_back(rho * std::cos(psi), rho * std::sin(psi), height);
      s.col.emplace_back(0.5f + 0.4f * r, 0.5f, 0.5f - 0.3f * std::sin(phi));
      s.idx.push_back(Index(s.idx.size()));
    }
  }
  return s;
}

TEST(PolarDescriptor, RotationIsACyclicShiftAndMirrorAReversal) {
  PolarDescriptorOptions o;
  o.rings = 4, o.inner_radius = 0.9f, o.outer_radius = 3.9f;
  const LocalFrame f;  // the world frame
  const PolarScene base = polar_scene(0, false), rot = polar_scene(45, false),
                   mir = polar_scene(0, true);
  const PolarDescriptor d0 = compute_polar_descriptor(base.pos, {}, {}, base.col, base.idx, f, o);
  const PolarDescriptor dr = compute_polar_descriptor(rot.pos, {}, {}, rot.col, rot.idx, f, o);
  const PolarDescriptor dm = compute_polar_descriptor(mir.pos, {}, {}, mir.col, mir.idx, f, o);
  // base = rot turned back by 45° (rotation index 21), = mir mirrored at rotation 0.
  int best_rot = -1;
  float best = 1e9f;
  for (int r = 0; r < 24; ++r) {
    const PolarDistance pd = compare_polar(d0, dr, r, false);
    ASSERT_TRUE(pd.comparable);
    if (pd.color + pd.geometry < best) best = pd.color + pd.geometry, best_rot = r;
  }
  EXPECT_EQ(best_rot, 21);
  EXPECT_LT(best, 1e-3f);
  EXPECT_LT(compare_polar(d0, dm, 0, true).color, 1e-3f);
  EXPECT_LT(compare_polar(d0, dm, 0, true).geometry, 1e-3f);
  EXPECT_GT(compare_polar(d0, dm, 0, false).color, 0.3f);
  EXPECT_EQ(compare_polar(d0, d0, 0, false).overlap, 4 * 24);
}

TEST(PolarDescriptor, TiltRemovalAbsorbsAPlaneAndMissingCellsLimitOverlap) {
  PolarDescriptorOptions o;
  o.rings = 3, o.inner_radius = 0.9f, o.outer_radius = 3.9f;
  const LocalFrame f;
  PolarScene a = polar_scene(0, false), b = a;
  for (Vec3f& p : b.pos)
    p.z() += 0.3f + 0.1f * p.x() - 0.05f * p.y();
  const PolarDescriptor da = compute_polar_descriptor(a.pos, {}, {}, a.col, a.idx, f, o);
  const PolarDescriptor db = compute_polar_descriptor(b.pos, {}, {}, b.col, b.idx, f, o);
  EXPECT_LT(compare_polar(da, db, 0, false).geometry, 1e-3f);
  PolarCompareOptions no_tilt;
  no_tilt.remove_tilt = false;
  EXPECT_GT(compare_polar(da, db, 0, false, no_tilt).geometry, 0.1f);
  // Half of the other's sectors empty: below the 60 % overlap, not comparable.
  PolarScene half;
  for (Index i : a.idx)
    if (a.pos[i].y() > 0) half.pos.push_back(a.pos[i]), half.col.push_back(a.col[i]);
  for (Index i = 0; i < half.pos.size(); ++i)
    half.idx.push_back(i);
  const PolarDescriptor dh = compute_polar_descriptor(half.pos, {}, {}, half.col, half.idx, f, o);
  const PolarDistance pd = compare_polar(da, dh, 0, false);
  EXPECT_FALSE(pd.comparable);
  EXPECT_TRUE(std::isinf(pd.geometry));
}

// The selector prepares the hole's descriptor once (valid cells, channel scales) and compares it
// against every alignment of every candidate: the scales are the reference's spreads, floored.
TEST(PolarDescriptor, PreparedReferenceHoldsItsScalesAndFloors) {
  PolarDescriptorOptions o;
  o.rings = 4, o.inner_radius = 0.9f, o.outer_radius = 3.9f;
  const LocalFrame f;
  PolarScene a = polar_scene(0, false);
  for (Vec3f& p : a.pos)
    p.z() = 0.2f * p.x();  // heights spread over the cells
  const PolarDescriptor da = compute_polar_descriptor(a.pos, {}, {}, a.col, a.idx, f, o);
  const PolarReference ref = prepare_polar_reference(da);
  EXPECT_EQ(ref.descriptor, &da);
  EXPECT_EQ(ref.valid_cells, 4 * 24);
  double s = 0, s2 = 0;
  for (int r = 0; r < 4; ++r)
    for (int q = 0; q < 24; ++q)
      s += da.at(r, q, kHeight), s2 += double(da.at(r, q, kHeight)) * da.at(r, q, kHeight);
  EXPECT_NEAR(ref.height_scale, std::sqrt(s2 / 96 - (s / 96) * (s / 96)), 1e-9);
  EXPECT_EQ(ref.curvature_scale, double(PolarCompareOptions{}.curvature_floor));  // no κ given
  PolarCompareOptions high;
  high.height_floor = 100.f;
  EXPECT_EQ(prepare_polar_reference(da, high).height_scale, 100.0);
  // Prepared and plain comparisons agree at every alignment.
  const PolarScene b = polar_scene(30, true);
  const PolarDescriptor db = compute_polar_descriptor(b.pos, {}, {}, b.col, b.idx, f, o);
  for (int m = 0; m < 2; ++m)
    for (int r = 0; r < 24; ++r) {
      const PolarDistance x = compare_polar(ref, db, r, m == 1);
      const PolarDistance y = compare_polar(da, db, r, m == 1);
      EXPECT_EQ(x.geometry, y.geometry);
      EXPECT_EQ(x.color, y.color);
      EXPECT_EQ(x.overlap, y.overlap);
    }
  // An empty reference compares as nothing.
  PolarDescriptor empty = da;
  std::fill(empty.weight.begin(), empty.weight.end(), 0.f);
  EXPECT_FALSE(compare_polar(prepare_polar_reference(empty), db, 0, false).comparable);
}

}  // namespace
}  // namespace scanmend
