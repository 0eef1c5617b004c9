// Per-hole user choices (hole_choice.h) and the reusable preparation (fill_preparation.h,
// patch_preview.h) on the repeated-relief and striped scenes, whose right answers are known.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/adjustment_transform.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/patch_preview.h"
#include "scanmend/select/select_by_curve.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {
namespace {

using test::relief;

// One prepared relief scene for the whole suite: its rankings are cached across tests.
class FillChoice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new test::Punched(test::relief_scene({{46.f, 47.f}}));
    prep_ = new std::shared_ptr<const FillPreparation>(prepare_fill(scene_->cloud, scene_->holes));
  }
  static void TearDownTestSuite() {
    delete prep_;
    delete scene_;
  }
  static const FillPreparation& prep() { return **prep_; }
  static const test::Punched& scene() { return *scene_; }
  static LocalFrame hole_frame() { return rank_hole_candidates(prep(), 0).hole_frame; }

  // The source drawn by hand: a closed curve of radius 9 around (26, 27), one lattice period
  // (20, 20) away from the hole at (46, 47): inside it lies the same relief as around the hole.
  static HoleChoice drawn_region() {
    const PointCloud& cloud = scene().cloud;
    const KdTree tree(cloud.positions);
    const KnnGraph graph = build_knn_graph(tree, 16);
    std::vector<Vec3f> curve;
    for (int k = 0; k < 72; ++k) {
      const float t = float(k) * 2 * 3.14159265f / 72, x = 26 + 9 * std::cos(t),
                  y = 27 + 9 * std::sin(t);
      curve.emplace_back(x, y, relief(x, y));
    }
    CurveSelectOptions so;
    so.seed = Vec3f(26.f, 27.f, relief(26.f, 27.f));
    HoleChoice c;
    c.geometry.source_region = select_by_curve(cloud.positions, graph, curve, so).inside;
    return c;
  }

  static HoleChoice adjusted(bool mirror, float degrees, const Vec3f& t = Vec3f::Zero()) {
    HoleChoice c;
    c.geometry.adjust.mirror = mirror;
    c.geometry.adjust.rotate_degrees = degrees;
    c.geometry.adjust.translate = t;
    return c;
  }

 private:
  static test::Punched* scene_;
  static std::shared_ptr<const FillPreparation>* prep_;
};
test::Punched* FillChoice::scene_ = nullptr;
std::shared_ptr<const FillPreparation>* FillChoice::prep_ = nullptr;

// Each point of `b` against the same point of `a`, in hole-frame coordinates: b = f(a).
template <class F>
void expect_mapped(const PatchPreview& a, const PatchPreview& b, const LocalFrame& frame, F f) {
  ASSERT_EQ(a.source_indices, b.source_indices);
  ASSERT_GT(a.patch.size(), 100u);
  for (std::size_t i = 0; i < a.patch.size(); ++i) {
    const Vec3f want = f(frame.to_local(a.patch.positions[i]));
    const Vec3f got = frame.to_local(b.patch.positions[i]);
    ASSERT_LT((want - got).norm(), 1e-3f) << "point " << i;
  }
}

TEST_F(FillChoice, PreparedFillEqualsOneShotFill) {
  const test::Punched p = test::relief_scene({{20.f, 20.f}, {55.f, 50.f}});
  const FillResult once = fill_holes(p.cloud, p.holes);
  const auto prepared = prepare_fill(p.cloud, p.holes);
  const FillResult twice = fill_holes(*prepared, FillOptions{});
  const FillResult again = fill_holes(*prepared, FillOptions{});  // cached rankings
  for (const FillResult* r : {&twice, &again}) {
    ASSERT_EQ(once.added.size(), r->added.size());
    EXPECT_EQ(once.added.positions, r->added.positions);
    EXPECT_EQ(once.added.normals, r->added.normals);
    EXPECT_EQ(once.added_hole_id, r->added_hole_id);
  }
}

TEST_F(FillChoice, RankingIsCachedPerOptions) {
  const CandidateRanking a = rank_hole_candidates(prep(), 0);
  const CandidateRanking b = rank_hole_candidates(prep(), 0);
  ASSERT_GE(a.geometry.size(), 2u);
  ASSERT_EQ(a.geometry.size(), b.geometry.size());
  for (std::size_t i = 0; i < a.geometry.size(); ++i)
    EXPECT_EQ(a.geometry[i].center_index, b.geometry[i].center_index);
  CandidateOptions few;
  few.top = 2;
  EXPECT_EQ(rank_hole_candidates(prep(), 0, few).geometry.size(), 2u);
  CandidateOptions progress_only;  // the progress callback is not part of the key
  progress_only.progress = [](std::string_view, double) {};
  EXPECT_TRUE(same_candidate_options(CandidateOptions{}, progress_only));
  EXPECT_FALSE(same_candidate_options(CandidateOptions{}, few));
  EXPECT_EQ(rank_hole_candidates(prep(), 0).geometry.size(), a.geometry.size());
}

TEST_F(FillChoice, SecondRankCopiesTheSecondCandidate) {
  const CandidateRanking ranking = rank_hole_candidates(prep(), 0);
  ASSERT_GE(ranking.geometry.size(), 2u);
  HoleChoice second;
  second.geometry.candidate_rank = 1;
  FillOptions opt;
  opt.choices = {second};
  const FillResult r1 = fill_holes(prep(), opt);
  const FillResult r0 = fill_holes(prep(), FillOptions{});
  ASSERT_EQ(r1.holes.size(), 1u);
  const ChosenPatch& g = r1.holes[0].geometry;
  ASSERT_TRUE(g.used);
  EXPECT_EQ(g.rank, 1);
  EXPECT_EQ(g.candidate.center_index, ranking.geometry[1].center_index);
  EXPECT_EQ(g.candidate.rotation, ranking.geometry[1].rotation);
  EXPECT_EQ(g.candidate.mirrored, ranking.geometry[1].mirrored);
  EXPECT_EQ(r0.holes[0].geometry.candidate.center_index, ranking.geometry[0].center_index);
  // The relief repeats exactly with the sampling lattice, so the fill itself may not change;
  // where the copy comes from does.
  EXPECT_FALSE(g.transform.isApprox(r0.holes[0].geometry.transform, 1e-3f));
  // The second candidate is another copy of the same relief: still right.
  EXPECT_LT(test::rms_height_error(r1.added, relief), 0.1f);

  // The preview places it exactly where the fill did; without ICP, at the candidate's transform.
  const PatchPreview pv = preview_patch(prep(), second);
  EXPECT_TRUE(pv.transform.isApprox(g.transform, 0.f));
  const PatchPreview pv0 = preview_patch(prep(), HoleChoice{});
  EXPECT_FALSE(pv.transform.isApprox(pv0.transform, 1e-3f));
  FillOptions no_icp;
  no_icp.icp.convergence.max_iterations = 0;
  const PatchPreview raw = preview_patch(prep(), second, no_icp);
  EXPECT_TRUE(
      raw.transform.isApprox(candidate_transform(ranking.geometry[1], ranking.hole_frame), 1e-5f));
  EXPECT_EQ(raw.patch.size(), raw.source_indices.size());
}

// ICP refines the selector's placement; a refinement that moves the copy farther than
// FillOptions::max_icp_shift is dropped for the placement it started from, and the report then
// describes that placement (docs/fill.md "Session 13: ICP that slides away").
TEST_F(FillChoice, IcpThatShiftsTooFarKeepsTheSelectorsPlacement) {
  // A drawn region is placed by its centroid and principal frame: ICP has to move it.
  FillOptions opt;
  opt.choices = {drawn_region()};
  const FillResult refined = fill_holes(prep(), opt);
  const ChosenPatch& g = refined.holes[0].geometry;
  ASSERT_TRUE(g.used);
  EXPECT_TRUE(g.refined);
  EXPECT_GT(g.iterations, 1);
  EXPECT_GT(g.shift, 0.01);
  EXPECT_LT(g.shift, 0.5);  // the same relief: ICP trims the placement, it does not relocate it

  FillOptions strict = opt;
  strict.max_icp_shift = 0;  // any move is too far
  FillOptions no_icp = opt;
  no_icp.icp.convergence.max_iterations = 0;
  const FillResult kept = fill_holes(prep(), strict);
  const FillResult raw = fill_holes(prep(), no_icp);
  const ChosenPatch& k = kept.holes[0].geometry;
  EXPECT_FALSE(k.refined);
  EXPECT_EQ(k.iterations, 0);
  EXPECT_DOUBLE_EQ(k.shift, g.shift);
  EXPECT_TRUE(k.transform.isApprox(raw.holes[0].geometry.transform, 0.f));
  EXPECT_DOUBLE_EQ(k.fitness, raw.holes[0].geometry.fitness);
  EXPECT_EQ(kept.added.positions, raw.added.positions);
  EXPECT_FALSE(k.transform.isApprox(g.transform, 1e-4f));
}

TEST_F(FillChoice, MirrorReflectsThePreviewAcrossTheFramesUWPlane) {
  const PatchPreview base = preview_patch(prep(), HoleChoice{});
  const PatchPreview m = preview_patch(prep(), adjusted(true, 0.f));
  expect_mapped(base, m, hole_frame(), [](const Vec3f& l) { return Vec3f(l.x(), -l.y(), l.z()); });
  const float det_m = m.transform.topLeftCorner<3, 3>().determinant();
  const float det_base = base.transform.topLeftCorner<3, 3>().determinant();
  EXPECT_NEAR(det_m, -det_base, 1e-4f);
}

TEST_F(FillChoice, RotationTurnsThePreviewAboutTheHoleNormal) {
  const PatchPreview base = preview_patch(prep(), HoleChoice{});
  const PatchPreview r = preview_patch(prep(), adjusted(false, 90.f));
  expect_mapped(base, r, hole_frame(), [](const Vec3f& l) { return Vec3f(-l.y(), l.x(), l.z()); });
}

TEST_F(FillChoice, TranslationMovesThePreviewInTheHoleFrame) {
  const Vec3f t(1.f, -2.f, 0.5f);
  const PatchPreview base = preview_patch(prep(), HoleChoice{});
  const PatchPreview m = preview_patch(prep(), adjusted(false, 0.f, t));
  expect_mapped(base, m, hole_frame(), [&](const Vec3f& l) { return Vec3f(l + t); });
}

TEST_F(FillChoice, MirrorThenTurnThenMoveComposeInThatOrder) {
  const Vec3f t(0.5f, 0.25f, 0.f);
  const PatchPreview base = preview_patch(prep(), HoleChoice{});
  const PatchPreview all = preview_patch(prep(), adjusted(true, 90.f, t));
  expect_mapped(base, all, hole_frame(),
                [&](const Vec3f& l) { return Vec3f(Vec3f(l.y(), l.x(), l.z()) + t); });
}

TEST_F(FillChoice, AdjustmentChangesTheFill) {
  // The elongated bump under the hole is not symmetric under a quarter turn: the best copy
  // turned by 90° no longer matches it.
  FillOptions opt;
  opt.choices = {adjusted(false, 90.f)};
  const FillResult turned = fill_holes(prep(), opt);
  const FillResult automatic = fill_holes(prep(), FillOptions{});
  ASSERT_EQ(turned.holes[0].method, FillMethod::Context) << turned.holes[0].reason;
  EXPECT_FLOAT_EQ(turned.holes[0].geometry.adjust.rotate_degrees, 90.f);
  const float e_turned = test::rms_height_error(turned.added, relief);
  const float e_auto = test::rms_height_error(automatic.added, relief);
  EXPECT_GT(e_turned, 3 * e_auto) << e_turned << " vs " << e_auto;
}

TEST_F(FillChoice, HandDrawnRegionAroundTheSameReliefReproducesIt) {
  const HoleChoice c = drawn_region();
  const std::vector<Index>& region = c.geometry.source_region;
  ASSERT_GT(region.size(), 200u);
  FillOptions opt;
  opt.choices = {c};
  const FillResult r = fill_holes(prep(), opt);
  ASSERT_EQ(r.holes[0].method, FillMethod::Context) << r.holes[0].reason;
  EXPECT_EQ(r.holes[0].geometry.rank, -1);
  EXPECT_EQ(r.holes[0].geometry.region_points, region.size());
  FillOptions smooth;
  smooth.method = FillMethod::Smooth;
  const float e_region = test::rms_height_error(r.added, relief);
  const float e_smooth = test::rms_height_error(fill_holes(prep(), smooth).added, relief);
  std::cout << "hand-drawn region: RMS height error " << e_region << " (smooth " << e_smooth
            << ")\n";
  EXPECT_LT(e_region, 0.1f);
  EXPECT_LT(e_region, 0.3f * e_smooth);
  // The preview of the same choice is the region itself, placed on the hole.
  const PatchPreview pv = preview_patch(prep(), c);
  EXPECT_EQ(pv.source_indices, region);
  EXPECT_TRUE(pv.transform.isApprox(r.holes[0].geometry.transform, 0.f));
}

TEST_F(FillChoice, PerHoleMethodOverridesTheDefault) {
  HoleChoice c;
  c.method = FillMethod::Smooth;
  FillOptions opt;
  opt.choices = {c};
  const FillResult r = fill_holes(prep(), opt);
  EXPECT_EQ(r.holes[0].method, FillMethod::Smooth);
  EXPECT_EQ(r.holes[0].reason, "smooth method requested");
}

TEST_F(FillChoice, ACopyBelowTheBandFitnessFallsBackUnlessChosen) {
  // The exact relief copy meets its rim everywhere (fitness 1); a gate above that stands for a
  // copy whose band misses the rim, as one over a crease does (bunny_photo hole 2: 0.28).
  const FillResult r = fill_holes(prep(), FillOptions{});
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(r.holes[0].method, FillMethod::Context);
  EXPECT_GT(r.holes[0].geometry.fitness, 0.9);
  FillOptions strict;
  strict.min_band_fitness = 1.5f;
  const FillResult gated = fill_holes(prep(), strict);
  EXPECT_EQ(gated.holes[0].method, FillMethod::Smooth);
  EXPECT_FALSE(gated.holes[0].geometry.used);
  EXPECT_NE(gated.holes[0].reason.find("rim band meets the hole's on"), std::string::npos)
      << gated.holes[0].reason;
  EXPECT_EQ(gated.holes[0].geometry.fitness, r.holes[0].geometry.fitness);  // what was tried
  // A copy the user chose is kept.
  HoleChoice second;
  second.geometry.candidate_rank = 1;
  strict.choices = {second};
  EXPECT_EQ(fill_holes(prep(), strict).holes[0].method, FillMethod::Context);
}

TEST_F(FillChoice, ACopyRoughenedByItsWarpFallsBackUnlessChosen) {
  // The exact relief copy keeps its roughness through the warp (ratio 1); a gate below that
  // stands for a warp that crumples its copy, as on the dragon (fill_warp_test.cpp).
  FillOptions strict;
  strict.max_warp_roughening = 0.5f;
  const FillResult gated = fill_holes(prep(), strict);
  ASSERT_EQ(gated.holes.size(), 1u);
  EXPECT_EQ(gated.holes[0].method, FillMethod::Smooth);
  EXPECT_FALSE(gated.holes[0].geometry.used);
  EXPECT_NE(gated.holes[0].reason.find("the warp onto the rim makes the copy"), std::string::npos)
      << gated.holes[0].reason;
  EXPECT_GT(gated.holes[0].warp_roughening, 0.5);
  EXPECT_EQ(gated.holes[0].copied_points, 0u);  // the refused copy's warp is not reported
  EXPECT_EQ(gated.holes[0].cg_iterations, 0);
  // The same points as a copy refused before its warp (by its band's fitness): nothing of the
  // refused copy is left behind.
  FillOptions unfit;
  unfit.min_band_fitness = 1.5f;
  EXPECT_EQ(gated.added.positions, fill_holes(prep(), unfit).added.positions);
  HoleChoice second;
  second.geometry.candidate_rank = 1;
  strict.choices = {second};
  EXPECT_EQ(fill_holes(prep(), strict).holes[0].method, FillMethod::Context);
}

TEST_F(FillChoice, BadChoicesAreRejected) {
  const auto fill_with = [&](const HoleChoice& c) {
    FillOptions opt;
    opt.choices = {c};
    return fill_holes(prep(), opt);
  };
  HoleChoice unknown;
  unknown.hole_id = 5;
  EXPECT_THROW(fill_with(unknown), PreconditionError);
  EXPECT_THROW(preview_patch(prep(), unknown), PreconditionError);
  HoleChoice far;
  far.geometry.candidate_rank = 99;
  EXPECT_THROW(fill_with(far), PreconditionError);
  EXPECT_THROW(preview_patch(prep(), far), PreconditionError);
  HoleChoice negative;
  negative.geometry.candidate_rank = -1;
  EXPECT_THROW(fill_with(negative), PreconditionError);
  HoleChoice outside;
  outside.geometry.source_region = {0, 1, Index(scene().cloud.size())};
  EXPECT_THROW(fill_with(outside), PreconditionError);
  EXPECT_THROW(preview_patch(prep(), outside), PreconditionError);
  HoleChoice tiny;
  tiny.geometry.source_region = {3, 4};
  EXPECT_THROW(fill_with(tiny), PreconditionError);
  FillOptions twice;
  twice.choices = {HoleChoice{}, HoleChoice{}};
  EXPECT_THROW(fill_holes(prep(), twice), PreconditionError);
  EXPECT_THROW(rank_hole_candidates(prep(), 9), PreconditionError);
  EXPECT_THROW(prep().hole(9), PreconditionError);
}

TEST(FillColourChoice, SecondColourCandidateIsUsed) {
  PointCloud cloud = test::sample_height_field(80, 80, 1.f, [](float, float) { return 0.f; });
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(test::stripes(q.x(), q.y()));
  const test::Punched p = test::punch(cloud, {{40.f, 40.f}}, 5.f, [](float, float) { return 0.f; });
  const auto prep = prepare_fill(p.cloud, p.holes);
  const CandidateRanking ranking = rank_hole_candidates(*prep, 0);
  ASSERT_GE(ranking.color.size(), 2u);
  HoleChoice c;
  c.color = PatchChoice{};
  c.color->candidate_rank = 1;
  FillOptions opt;
  opt.choices = {c};
  const FillResult r = fill_holes(*prep, opt);
  ASSERT_EQ(r.holes[0].method, FillMethod::Context);
  EXPECT_EQ(r.holes[0].color.rank, 1);
  EXPECT_EQ(r.holes[0].color.candidate.center_index, ranking.color[1].center_index);
  EXPECT_EQ(r.holes[0].geometry.rank, 0);
  // Another period of the same stripes: the colour still continues through the hole.
  EXPECT_LT(test::mean_color_error(r.added), 0.2f);
  c.color->candidate_rank = 50;
  opt.choices = {c};
  EXPECT_THROW(fill_holes(*prep, opt), PreconditionError);
}

TEST(AdjustmentTransform, IdentityAndMirrorDeterminant) {
  LocalFrame f;
  f.origin = Vec3f(1, 2, 3);
  f.u = Vec3f(0, 1, 0), f.v = Vec3f(-1, 0, 0), f.w = Vec3f(0, 0, 1);
  EXPECT_TRUE(adjustment_transform(f, {}).isApprox(Eigen::Matrix4f::Identity(), 1e-6f));
  PatchAdjustment mirror;
  mirror.mirror = true;
  const Eigen::Matrix4f m = adjustment_transform(f, mirror);
  const float det = m.topLeftCorner<3, 3>().determinant();
  EXPECT_NEAR(det, -1.f, 1e-5f);
  // The origin stays; a point one unit along v goes to minus one unit along v.
  const Vec3f o = (m * f.origin.homogeneous()).head<3>();
  EXPECT_LT((o - f.origin).norm(), 1e-5f);
  const Vec3f q = (m * (f.origin + f.v).homogeneous()).head<3>();
  EXPECT_LT((q - (f.origin - f.v)).norm(), 1e-5f);
}

}  // namespace
}  // namespace scanmend
