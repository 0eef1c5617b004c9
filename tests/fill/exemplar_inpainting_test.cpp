#include "scanmend/fill/exemplar_inpainting.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

namespace scanmend {
namespace {

const Vec3f kWall(0.62f, 0.58f, 0.60f);
const Vec3f kTape(0.45f, 0.60f, 0.20f);

/// A wall with a straight tape line of `width` cells through the grid's centre, at `angle`.
ColorGrid taped_wall(int size, float width, float angle) {
  ColorGrid g(size, size);
  const float c = 0.5f * float(size - 1), nx = -std::sin(angle), ny = std::cos(angle);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float d = std::abs((float(x) - c) * nx + (float(y) - c) * ny);
      g.colors[g.at(x, y)] = d < 0.5f * width ? kTape : kWall;
      g.state[g.at(x, y)] = ColorGrid::Known;
    }
  return g;
}

/// Marks the disc of `radius` cells around (cx, cy) Target; returns its cells.
std::vector<std::size_t> punch(ColorGrid& g, float cx, float cy, float radius) {
  std::vector<std::size_t> cells;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if ((float(x) - cx) * (float(x) - cx) + (float(y) - cy) * (float(y) - cy) < radius * radius) {
        g.state[g.at(x, y)] = ColorGrid::Target;
        cells.push_back(g.at(x, y));
      }
  return cells;
}

double mean_de(const ColorGrid& filled, const ColorGrid& truth,
               const std::vector<std::size_t>& cells) {
  double sum = 0;
  for (std::size_t c : cells)
    sum += delta_e76(filled.colors[c], truth.colors[c]);
  return sum / double(cells.size());
}

TEST(ExemplarInpainting, DeltaE76OfKnownColours) {
  EXPECT_NEAR(delta_e76(Vec3f(1, 1, 1), Vec3f(0, 0, 0)), 100.f, 0.05f);  // L* 100 against 0
  EXPECT_FLOAT_EQ(delta_e76(kTape, kTape), 0.f);
  // sRGB red is L* 53.24, a* 80.09, b* 67.20 (D65).
  EXPECT_NEAR(delta_e76(Vec3f(1, 0, 0), Vec3f(0, 0, 0)),
              std::sqrt(53.24f * 53.24f + 80.09f * 80.09f + 67.20f * 67.20f), 0.2f);
}

TEST(ExemplarInpainting, HarmonicReproducesALinearRamp) {
  ColorGrid g(40, 30);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      g.colors[g.at(x, y)] = Vec3f(0.1f + 0.02f * float(x), 0.2f + 0.01f * float(y), 0.5f);
      g.state[g.at(x, y)] = ColorGrid::Known;
    }
  const ColorGrid truth = g;
  const auto cells = punch(g, 20, 15, 9);
  EXPECT_EQ(inpaint_harmonic(g), cells.size());
  for (std::size_t c : cells)
    EXPECT_LT((g.colors[c] - truth.colors[c]).norm(), 1e-4f);
}

TEST(ExemplarInpainting, ATapeLineContinuesThroughTheHole) {
  const ColorGrid truth = taped_wall(90, 7, 0.6f);
  ColorGrid synthesized = truth;
  const auto cells = punch(synthesized, 44.5f, 44.5f, 14);
  ColorGrid harmonic = synthesized;
  const ExemplarResult r = inpaint_exemplar(synthesized);
  EXPECT_EQ(r.remaining, 0u);
  EXPECT_EQ(r.filled, cells.size());
  EXPECT_GT(r.sources, 0u);
  inpaint_harmonic(harmonic);
  const double de_synth = mean_de(synthesized, truth, cells);
  const double de_harm = mean_de(harmonic, truth, cells);
  // The harmonic fill smears the tape into the wall; the synthesis continues it.
  EXPECT_LT(de_synth, 0.3 * de_harm) << de_synth << " vs " << de_harm;
  // The hole's centre lies on the tape line.
  const std::size_t centre = truth.at(45, 45);
  EXPECT_LT(delta_e76(synthesized.colors[centre], kTape), 3.f);
}

TEST(ExemplarInpainting, TheContextChoosesSynthesisForLinesAndHarmonicForNoise) {
  ColorGrid lines = taped_wall(100, 7, 0.6f);
  // A second line, so that held-out discs beside the hole meet lines too.
  const float c = 49.5f;
  for (int y = 0; y < lines.height; ++y)
    for (int x = 0; x < lines.width; ++x)
      if (std::abs(float(x) - c + 0.8f * (float(y) - c) - 25.f) < 3.5f)
        lines.colors[lines.at(x, y)] = kTape;
  punch(lines, c, c, 12);
  const ColorMethodTrial on_lines = compare_color_methods(lines, 8, 6);
  ASSERT_GT(on_lines.trials, 0);
  EXPECT_LT(on_lines.synthesized_de, 0.9 * on_lines.harmonic_de)
      << on_lines.synthesized_de << " vs " << on_lines.harmonic_de;

  // White noise: no cell says anything about its neighbour, and the mean is the best guess.
  ColorGrid noise(100, 100);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.3f, 0.7f);
  for (std::size_t i = 0; i < noise.colors.size(); ++i) {
    noise.colors[i] = Vec3f(u(rng), u(rng), u(rng));
    noise.state[i] = ColorGrid::Known;
  }
  punch(noise, c, c, 12);
  const ColorMethodTrial on_noise = compare_color_methods(noise, 8, 6);
  ASSERT_GT(on_noise.trials, 0);
  EXPECT_GT(on_noise.synthesized_de, on_noise.harmonic_de);
}

TEST(ExemplarInpainting, TapePastedIntoAPlainHoleIsForeignAndTapeAcrossTheRimIsNot) {
  // A plain wall with a tape line far from the hole: tape inside the hole is foreign to its rim.
  ColorGrid plain(60, 60);
  for (std::size_t i = 0; i < plain.colors.size(); ++i) {
    plain.colors[i] = kWall;
    plain.state[i] = ColorGrid::Known;
  }
  const auto cells = punch(plain, 30, 30, 10);
  ColorGrid pasted = plain;
  std::size_t taped = 0;
  for (std::size_t c : cells) {
    const bool on_stripe = (c % 60) < 33 && (c % 60) >= 28;  // a 5-cell stripe
    pasted.state[c] = ColorGrid::Known;
    pasted.colors[c] = on_stripe ? kTape : kWall;
    taped += on_stripe;
  }
  EXPECT_DOUBLE_EQ(foreign_share(plain, pasted, 6, 15.f), double(taped) / double(cells.size()));
  ColorGrid smooth = plain;
  inpaint_harmonic(smooth);
  EXPECT_EQ(foreign_share(plain, smooth, 6, 15.f), 0.0);
  // The same stripe continuing a line that crosses the rim is the rim's own colour.
  ColorGrid crossed = taped_wall(60, 5, 1.5707964f);
  const ColorGrid truth = crossed;
  punch(crossed, 30, 30, 10);
  EXPECT_EQ(foreign_share(crossed, truth, 6, 15.f), 0.0);
  EXPECT_FALSE(rim_cells(crossed, 6).empty());
}

TEST(ExemplarInpainting, BlendingIntoTheRimRemovesAnOffsetAndKeepsThePattern) {
  // A plain wall with a tape square inside the hole, away from its rim.
  ColorGrid truth(60, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) {
      truth.colors[truth.at(x, y)] = std::abs(x - 30) <= 3 && std::abs(y - 30) <= 3 ? kTape : kWall;
      truth.state[truth.at(x, y)] = ColorGrid::Known;
    }
  ColorGrid before = truth;
  const auto cells = punch(before, 30, 30, 11);
  // The pattern, right inside, but 0.08 too bright: a step at the rim.
  ColorGrid filled = before;
  for (std::size_t c : cells) {
    filled.state[c] = ColorGrid::Known;
    filled.colors[c] = truth.colors[c] + Vec3f::Constant(0.08f);
  }
  EXPECT_EQ(blend_into_rim(before, filled), cells.size());
  float worst = 0;
  for (std::size_t c : cells)
    worst = std::max(worst, (filled.colors[c] - truth.colors[c]).norm());
  EXPECT_LT(worst, 1e-4f);
}

TEST(ExemplarInpainting, GrowthReachesCellsWithinItsStepsThroughAllowedStates) {
  ColorGrid g(7, 1);  // K E E T E E K: seeds at both ends, through Empty only
  g.state = {ColorGrid::Known, ColorGrid::Empty, ColorGrid::Empty, ColorGrid::Target,
             ColorGrid::Empty, ColorGrid::Empty, ColorGrid::Known};
  const std::vector<int> one = grow_from(g, ColorGrid::Known, 1u << ColorGrid::Empty, 1);
  EXPECT_EQ(one, (std::vector<int>{0, 0, -1, -1, -1, 6, 6}));
  const std::vector<int> far = grow_from(g, ColorGrid::Known, 1u << ColorGrid::Empty, 5);
  EXPECT_EQ(far, (std::vector<int>{0, 0, 0, -1, 6, 6, 6}));  // the Target cell blocks
}

TEST(ExemplarInpainting, NoRoomForATrialReportsNone) {
  ColorGrid g = taped_wall(30, 5, 0.3f);
  punch(g, 14.5f, 14.5f, 12);
  EXPECT_EQ(compare_color_methods(g, 8, 6).trials, 0);
}

TEST(ExemplarInpainting, SameResultWhateverTheThreadCount) {
  ColorGrid a = taped_wall(80, 6, 1.1f);
  punch(a, 40, 40, 13);
  ColorGrid b = a;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  inpaint_exemplar(a);
  omp_set_num_threads(std::max(2, threads));
  inpaint_exemplar(b);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.state, b.state);
}

}  // namespace
}  // namespace scanmend
