// The warp's roughening of a copy (FillOptions::max_warp_roughening, docs/fill.md "Session 16:
// warps that crumple the copy"): on the dragon, where it crumples one, and on the synthetic
// scenes, where it bends copies without roughening them.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_preparation.h"
#include "scanmend/io/ply.h"
#include "scanmend/select/local_frame.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

/// Mean surface variation λ_w / (λ_u + λ_v + λ_w) of the 16 points of `points` nearest to each
/// of `queries`: the benchmark's detail measure (bench/fidelity/metrics.py).
double mean_variation(const std::vector<Vec3f>& points, const std::vector<Vec3f>& queries) {
  const KdTree tree(points);
  std::vector<Neighbor> nb;
  std::vector<Index> idx;
  double sum = 0;
  for (const Vec3f& q : queries) {
    tree.knn(q, 16, nb);
    idx.clear();
    for (const Neighbor& m : nb)
      idx.push_back(m.index);
    const Vec3f e = fit_local_frame(points, idx).eigenvalues;
    sum += double(e.z()) / (double(e.x()) + e.y() + e.z());
  }
  return sum / double(queries.size());
}

TEST(FillWarp, AnExactCopyIsNotRoughenedAndABentOneIsNotCrumpled) {
  // The relief copied from one lattice period away: the warp has nothing to do.
  const test::Punched flat = test::relief_scene({{46.f, 47.f}});
  const FillResult exact = fill_holes(flat.cloud, flat.holes);
  ASSERT_EQ(exact.holes[0].method, FillMethod::Context) << exact.holes[0].reason;
  EXPECT_GT(exact.holes[0].warp_roughening, 0.7);
  EXPECT_LT(exact.holes[0].warp_roughening, 1.3);
  // The same relief on a dome of height 4 over the hole: the thin-plate displacement bends the
  // copy by up to 4 spacings, smoothly (FillHoles.ThinPlateDisplacementKeepsTheHolesCurvature).
  const auto domed = [](float x, float y) {
    const float d2 = (x - 46.f) * (x - 46.f) + (y - 47.f) * (y - 47.f);
    return test::relief(x, y) + 4.f * std::exp(-d2 / (2 * 10.f * 10.f));
  };
  const test::Punched dome =
      test::punch(test::sample_height_field(80, 80, 1.f, domed), {{46.f, 47.f}}, 5.f, domed);
  const FillResult bent = fill_holes(dome.cloud, dome.holes);
  ASSERT_EQ(bent.holes[0].method, FillMethod::Context) << bent.holes[0].reason;
  std::cout << "warp roughening: exact copy " << exact.holes[0].warp_roughening << ", bent copy "
            << bent.holes[0].warp_roughening << '\n';
  EXPECT_LT(bent.holes[0].warp_roughening, 2.0);
}

// dragon.ply with the benchmark's hole 5 (dragon_holes6) punched: its best copy comes from a
// place whose band is a poor height field over the hole's plane, the thin-plate displacement
// swings by tens of spacings, and the copy comes out 6.5 times as rough as it was; read at the
// hole's samples it is 1.8 times as rough as the surface it replaces, the smooth fill 1.1 times.
TEST(FillWarpRealData, ADragonCopyCrumpledByItsWarpIsRefused) {
  SCANMEND_REQUIRE_DATA(path, "dragon.ply");
  PointCloud cloud = read_ply(path).cloud;
  const Vec3f center(0.02317f, 0.07547f, -0.03585f);
  const float radius = 0.00873f;
  const std::vector<Vec3f> removed = test::punch_ball_hole(cloud, center, radius).positions;
  const float s = estimate_spacing(KdTree(cloud.positions)).median_kth;
  HoleDetectionResult holes;
  holes.holes.push_back(test::ball_hole(cloud, 0, center, radius, 1.2f * s));
  holes.spacing = s;
  const auto prep = prepare_fill(cloud, holes);
  const FillResult gated = fill_holes(*prep, FillOptions{});
  FillOptions off;
  off.max_warp_roughening = 0;
  const FillResult copied = fill_holes(*prep, off);
  ASSERT_EQ(gated.holes.size(), 1u);
  const HoleFillReport& g = gated.holes[0];
  EXPECT_EQ(g.method, FillMethod::Smooth);
  EXPECT_NE(g.reason.find("the warp onto the rim makes the copy"), std::string::npos) << g.reason;
  EXPECT_FALSE(g.geometry.used);
  EXPECT_GT(g.warp_roughening, 1.5 * FillOptions{}.max_warp_roughening);  // measured 6.5
  EXPECT_EQ(copied.holes[0].method, FillMethod::Context) << copied.holes[0].reason;
  EXPECT_EQ(copied.holes[0].warp_roughening, g.warp_roughening);  // the same copy was tried
  // Detail as the benchmark scores it: the new points among the output against the removed
  // points among the complete scan.
  std::vector<Vec3f> complete = cloud.positions;
  complete.insert(complete.end(), removed.begin(), removed.end());
  const double truth = mean_variation(complete, removed);
  const auto detail = [&](const FillResult& r) {
    std::vector<Vec3f> out = cloud.positions;
    out.insert(out.end(), r.added.positions.begin(), r.added.positions.end());
    return mean_variation(out, r.added.positions) / truth;
  };
  const double d_gated = detail(gated), d_copied = detail(copied);
  std::cout << "dragon hole: warp roughening " << g.warp_roughening << "; detail smooth " << d_gated
            << ", crumpled copy " << d_copied << '\n';
  EXPECT_GT(d_copied, 1.3);
  EXPECT_LT(std::abs(std::log(d_gated)), std::abs(std::log(d_copied)));
}

}  // namespace
}  // namespace scanmend
