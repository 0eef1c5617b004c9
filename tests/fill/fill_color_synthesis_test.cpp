// The hole's colour synthesized from its context where it is not copied (FillOptions::
// color_synthesis_margin, exemplar_inpainting.h).
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/exemplar_inpainting.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

using test::Punched;

const Vec3f kWall(0.62f, 0.58f, 0.60f);
const Vec3f kTape(0.45f, 0.60f, 0.20f);

/// Two tape lines, 3.5 spacings wide, on a wall: one through the hole's centre (40, 40), one
/// beside it, so that the context holds lines where held-out discs fall.
Vec3f taped(float x, float y) {
  const float through = std::abs(-0.6f * (x - 40.f) + 0.8f * (y - 40.f));
  const float beside = std::abs(0.8f * (x - 40.f) + 0.6f * (y - 40.f) - 20.f);
  return through < 1.75f || beside < 1.75f ? kTape : kWall;
}

Punched taped_wall() {
  PointCloud cloud = test::sample_height_field(80, 80, 1.f, [](float, float) { return 0.f; });
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(taped(q.x(), q.y()));
  return test::punch(cloud, {{40.f, 40.f}}, 10.f, [](float, float) { return 0.f; });
}

/// Mean ΔE of the new points farther than 2 spacings from the input against `truth`.
double deep_error(const Punched& p, const FillResult& r, Vec3f (*truth)(float, float)) {
  const KdTree input(p.cloud.positions);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.added.size(); ++i) {
    const Vec3f& q = r.added.positions[i];
    if (input.nearest(q).sq_distance < 4.f) continue;
    sum += delta_e76(r.added.colors[i], truth(q.x(), q.y()));
    ++n;
  }
  EXPECT_GT(n, 100u);
  return sum / double(n);
}

TEST(FillColorSynthesis, ATapeLineAcrossTheHoleContinuesInsteadOfSmearing) {
  const Punched p = taped_wall();
  FillOptions options;
  options.method = FillMethod::Smooth;
  const FillResult synthesized = fill_holes(p.cloud, p.holes, options);
  options.color_synthesis_margin = 0;
  const FillResult harmonic = fill_holes(p.cloud, p.holes, options);
  ASSERT_EQ(synthesized.added.positions, harmonic.added.positions);
  const ColorSynthesisReport& rep = synthesized.holes[0].color_synthesis;
  EXPECT_TRUE(rep.tried);
  EXPECT_TRUE(rep.chosen);
  EXPECT_GT(rep.trials, 0);
  EXPECT_LT(rep.synthesized_de, 0.9 * rep.harmonic_de);
  EXPECT_GT(rep.points, synthesized.added.size() / 2);
  EXPECT_NE(synthesized.holes[0].reason.find("colour synthesized from the context"),
            std::string::npos)
      << synthesized.holes[0].reason;
  EXPECT_FALSE(harmonic.holes[0].color_synthesis.tried);
  const double e_synth = deep_error(p, synthesized, taped);
  const double e_harm = deep_error(p, harmonic, taped);
  std::cout << "mean ΔE inside the hole: synthesized " << e_synth << ", harmonic " << e_harm
            << '\n';
  EXPECT_LT(e_synth, 0.5 * e_harm);
}

Vec3f noise_colour(float x, float y) {
  // A hash of the cell: white noise, the same for a point and its truth.
  std::seed_seq seq{int(std::lround(x * 16)), int(std::lround(y * 16))};
  std::mt19937 rng(seq);
  std::uniform_real_distribution<float> u(0.3f, 0.7f);
  return {u(rng), u(rng), u(rng)};
}

TEST(FillColorSynthesis, WhiteNoiseKeepsTheHarmonicColours) {
  PointCloud cloud = test::sample_height_field(80, 80, 1.f, [](float, float) { return 0.f; });
  for (const Vec3f& q : cloud.positions)
    cloud.colors.push_back(noise_colour(q.x(), q.y()));
  const Punched p = test::punch(cloud, {{40.f, 40.f}}, 10.f, [](float, float) { return 0.f; });
  FillOptions options;
  options.method = FillMethod::Smooth;
  const FillResult tested = fill_holes(p.cloud, p.holes, options);
  options.color_synthesis_margin = 0;
  const FillResult harmonic = fill_holes(p.cloud, p.holes, options);
  const ColorSynthesisReport& rep = tested.holes[0].color_synthesis;
  EXPECT_TRUE(rep.tried);
  EXPECT_GT(rep.trials, 0);
  EXPECT_FALSE(rep.chosen) << rep.synthesized_de << " vs " << rep.harmonic_de;
  EXPECT_EQ(rep.points, 0u);
  EXPECT_EQ(tested.added.colors, harmonic.added.colors);
}

/// Mean ΔE of the new points within `reach` of a removed point, against that point's colour.
double truth_error(const FillResult& r, const PointCloud& truth, float reach) {
  const KdTree tree(truth.positions);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.added.size(); ++i) {
    const Neighbor q = tree.nearest(r.added.positions[i]);
    if (q.sq_distance > reach * reach) continue;
    sum += delta_e76(r.added.colors[i], truth.colors[q.index]);
    ++n;
  }
  EXPECT_GT(n, r.added.size() / 2);
  return sum / double(n);
}

// The README demo's sample (samples/room_wall_holes.ply, a real RGB-D wall: raw points and
// colours): both holes detected, their geometry copied and their colour synthesized, nearer the
// removed points' colours than the harmonic fill (the hole on the tapes' junction by far).
TEST(FillColorSynthesisRealData, TheShippedRoomSampleKeepsItsTapeLines) {
  const PointCloud cloud = read_ply(SCANMEND_ROOM_SAMPLE).cloud;
  const PointCloud truth = read_ply(SCANMEND_ROOM_TRUTH).cloud;
  ASSERT_TRUE(cloud.has_colors());
  ASSERT_TRUE(truth.has_colors());
  const HoleDetectionResult holes = detect_holes(cloud);
  ASSERT_EQ(holes.holes.size(), 2u);
  FillOptions options;
  const FillResult synthesized = fill_holes(cloud, holes, options);
  options.color_synthesis_margin = 0;
  const FillResult harmonic = fill_holes(cloud, holes, options);
  for (const HoleFillReport& h : synthesized.holes) {
    EXPECT_EQ(h.method, FillMethod::Context) << h.reason;
    EXPECT_TRUE(h.color_synthesis.chosen) << h.reason;
  }
  const float reach = 2 * holes.spacing;
  const double e_synth = truth_error(synthesized, truth, reach);
  const double e_harm = truth_error(harmonic, truth, reach);
  std::cout << "room sample, mean ΔE to the removed points: synthesized " << e_synth
            << ", harmonic " << e_harm << '\n';
  EXPECT_LT(e_synth, 0.8 * e_harm);
}

}  // namespace
}  // namespace scanmend
