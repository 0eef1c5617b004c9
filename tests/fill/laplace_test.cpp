#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/core/error.h"
#include "scanmend/fill/laplace_warp.h"
#include "scanmend/fill/umbrella_laplacian.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

// n points on the unit disc, sunflower (Vogel) spiral: quasi-uniform and irregular, spacing
// about sqrt(π / n).
std::vector<Vec3f> sunflower_disc(std::size_t n) {
  std::vector<Vec3f> p(n);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::sqrt((double(i) + 0.5) / double(n));
    p[i] =
        Vec3f(float(r * std::cos(golden * double(i))), float(r * std::sin(golden * double(i))), 0);
  }
  return p;
}

// A square grid of spacing h clipped to the unit disc, each point jittered uniformly by up to
// ±jitter·h/2 per axis (seeded).
std::vector<Vec3f> jittered_grid_disc(float h, float jitter, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  const int m = int(1.f / h) + 1;
  std::vector<Vec3f> p;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j) {
      const Vec3f q(h * (float(i) + jitter * u(rng)), h * (float(j) + jitter * u(rng)), 0);
      if (q.norm() < 1.f) p.push_back(q);
    }
  return p;
}

// Dirichlet band: the outer ring of width `width`.
std::vector<Index> outer_band(const std::vector<Vec3f>& p, float width) {
  std::vector<Index> band;
  for (Index i = 0; i < p.size(); ++i)
    if (p[i].norm() > 1.f - width) band.push_back(i);
  return band;
}

TEST(UmbrellaLaplacian, SymmetricFormIsSymmetricWithZeroRowSums) {
  const std::vector<Vec3f> p = sunflower_disc(500);
  const KdTree tree(p);
  const KnnGraph graph = build_knn_graph(tree, 8);
  const Eigen::SparseMatrix<double> U = umbrella_laplacian(p, graph);
  const Eigen::SparseMatrix<double> Ut = U.transpose();
  EXPECT_EQ((U - Ut).norm(), 0.0);
  const Eigen::VectorXd rows = U * Eigen::VectorXd::Ones(U.cols());
  EXPECT_LT(rows.cwiseAbs().maxCoeff(), 1e-9);
  // Off-diagonal weights are the inverse edge lengths.
  const Index j = graph.neighbors(0)[0];
  EXPECT_NEAR(U.coeff(0, j), 1.0 / (p[0] - p[j]).norm(), 1e-4 / (p[0] - p[j]).norm());
}

TEST(UmbrellaLaplacian, RowNormalizedFormIsEq16) {
  const std::vector<Vec3f> p = sunflower_disc(300);
  const KdTree tree(p);
  const KnnGraph graph = build_knn_graph(tree, 6);
  UmbrellaOptions opt;
  opt.form = UmbrellaForm::RowNormalized;
  const Eigen::SparseMatrix<double> U = umbrella_laplacian(p, graph, opt);
  for (Index i = 0; i < p.size(); ++i) {
    EXPECT_DOUBLE_EQ(U.coeff(i, i), -1.0);
    double sum = 0, inv = 0;
    for (const Index j : graph.neighbors(i))
      inv += 1.0 / (p[i] - p[j]).norm();
    for (const Index j : graph.neighbors(i)) {
      sum += U.coeff(i, j);
      EXPECT_NEAR(U.coeff(i, j), 1.0 / (p[i] - p[j]).norm() / inv, 1e-5);
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
}

struct HarmonicError {
  double spacing, rms, max;
  int iterations;
  double residual;
};

HarmonicError solve_harmonic(double spacing, const std::function<double(double, double)>& f) {
  const std::vector<Vec3f> p = jittered_grid_disc(float(spacing), 0.3f, 7);
  const std::size_t n = p.size();
  const std::vector<Index> band = outer_band(p, float(2.5 * spacing));
  const KdTree tree(p);
  const KnnGraph graph = build_knn_graph(tree, 8);
  LaplaceOptions opt;
  opt.tolerance = 1e-10;
  const LaplaceSolver solver(p, graph, band, opt);
  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 1);
  for (std::size_t j = 0; j < band.size(); ++j)
    fixed(Eigen::Index(j), 0) = float(f(p[band[j]].x(), p[band[j]].y()));
  const LaplaceSolveResult r = solver.solve(fixed);
  EXPECT_TRUE(r.converged);
  double sum = 0, worst = 0;
  std::size_t count = 0;
  std::vector<char> is_band(n, 0);
  for (const Index b : band)
    is_band[b] = 1;
  for (Index i = 0; i < n; ++i) {
    if (is_band[i]) continue;
    const double e = std::abs(double(r.values(i, 0)) - f(p[i].x(), p[i].y()));
    sum += e * e;
    worst = std::max(worst, e);
    ++count;
  }
  return {spacing, std::sqrt(sum / double(count)), worst, r.iterations, r.residual};
}

// Harmonic functions are reproduced from their boundary values, with an error that falls as
// the sampling is refined (on a jittered grid: irregular, but isotropic on average; on samplings
// whose neighbourhoods are coherently anisotropic the inverse-distance umbrella operator is not
// consistent and the error levels off, see docs/poisson_warp.md).
TEST(LaplaceSolver, ReproducesHarmonicFunctionsFromBoundaryValues) {
  const std::function<double(double, double)> fs[] = {
      [](double x, double y) { return x * x - y * y; },
      [](double x, double y) { return std::exp(x) * std::sin(y); }};
  const char* names[] = {"x^2 - y^2", "e^x sin y"};
  for (int k = 0; k < 2; ++k) {
    double prev = std::numeric_limits<double>::infinity();
    for (double h : {0.08, 0.04, 0.02}) {
      const HarmonicError e = solve_harmonic(h, fs[k]);
      std::printf(
          "%-10s spacing %.3f: rms error %.2e, max %.2e, CG %d iterations, "
          "residual %.1e\n",
          names[k], e.spacing, e.rms, e.max, e.iterations, e.residual);
      EXPECT_LT(e.rms, prev);
      EXPECT_LT(e.residual, 1e-10);
      prev = e.rms;
    }
    EXPECT_LT(prev, 4e-3);  // the range of both functions on the disc is about 2
  }
}

TEST(LaplaceSolver, ConstantBoundaryGivesTheConstantExactly) {
  const std::vector<Vec3f> p = sunflower_disc(3000);
  const std::vector<Index> band = outer_band(p, 0.08f);
  const KdTree tree(p);
  const LaplaceSolver solver(p, build_knn_graph(tree, 8), band);
  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 2);
  fixed.col(0).setConstant(0.37f);
  fixed.col(1).setConstant(-12.5f);
  const LaplaceSolveResult r = solver.solve(fixed);
  EXPECT_EQ(r.iterations, 0);
  for (Index i = 0; i < p.size(); ++i) {
    EXPECT_EQ(r.values(i, 0), 0.37f);
    EXPECT_EQ(r.values(i, 1), -12.5f);
  }
}

TEST(LaplaceSolver, WarmStartFromTheSolutionNeedsNoIterations) {
  const std::vector<Vec3f> p = sunflower_disc(3000);
  const std::vector<Index> band = outer_band(p, 0.08f);
  const KdTree tree(p);
  const LaplaceSolver solver(p, build_knn_graph(tree, 8), band);
  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 1);
  for (std::size_t j = 0; j < band.size(); ++j)
    fixed(Eigen::Index(j), 0) = p[band[j]].x() * p[band[j]].y();
  const LaplaceSolveResult cold = solver.solve(fixed);
  const LaplaceSolveResult warm = solver.solve(fixed, cold.values);
  std::printf("cold start %d iterations, warm start %d\n", cold.iterations, warm.iterations);
  EXPECT_GT(cold.iterations, 5);
  EXPECT_LE(warm.iterations, 1);
  EXPECT_LT((warm.values - cold.values).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(LaplaceSolver, ComponentWithoutFixedPointsGetsTheMean) {
  std::vector<Vec3f> p = sunflower_disc(400);
  const std::vector<Index> band = outer_band(p, 0.15f);
  const std::size_t main_size = p.size();
  for (int i = 0; i < 20; ++i)  // an island far away, never reached through the graph
    p.push_back(Vec3f(10.f + 0.01f * float(i), 10.f, 0));
  const KdTree tree(p);
  const LaplaceSolver solver(p, build_knn_graph(tree, 8), band);
  EXPECT_EQ(solver.unconstrained(), 20u);
  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 1);
  for (std::size_t j = 0; j < band.size(); ++j)
    fixed(Eigen::Index(j), 0) = float(j % 2);
  const LaplaceSolveResult r = solver.solve(fixed);
  EXPECT_TRUE(r.converged);
  for (std::size_t i = main_size; i < p.size(); ++i)
    EXPECT_FLOAT_EQ(r.values(Eigen::Index(i), 0), fixed.col(0).mean());
}

TEST(LaplaceSolver, DeterministicAcrossThreadCounts) {
  // Large enough for Eigen's row-parallel sparse products to engage.
  const std::vector<Vec3f> p = sunflower_disc(12000);
  const std::vector<Index> band = outer_band(p, 0.05f);
  const KdTree tree(p);
  const KnnGraph graph = build_knn_graph(tree, 8);
  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 3);
  for (std::size_t j = 0; j < band.size(); ++j) {
    const Vec3f& q = p[band[j]];
    fixed.row(Eigen::Index(j)) << std::sin(3 * q.x()), q.y() * q.y(), q.x() * q.y();
  }
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const LaplaceSolveResult a = LaplaceSolver(p, graph, band).solve(fixed);
  omp_set_num_threads(4);
  const LaplaceSolveResult b = LaplaceSolver(p, graph, band).solve(fixed);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(a.values == b.values);
}

TEST(LaplaceSolver, RejectsBadInput) {
  const std::vector<Vec3f> p = sunflower_disc(100);
  const KdTree tree(p);
  const KnnGraph graph = build_knn_graph(tree, 8);
  EXPECT_THROW(LaplaceSolver(p, graph, std::vector<Index>{}), PreconditionError);
  EXPECT_THROW(LaplaceSolver(p, graph, std::vector<Index>{3, 3}), PreconditionError);
  const LaplaceSolver solver(p, graph, std::vector<Index>{0, 1});
  EXPECT_THROW(solver.solve(Eigen::MatrixXf::Zero(3, 1)), PreconditionError);
}

// The warp moves the band onto its targets and carries the interior along smoothly, keeping the
// copy's relief: with a displacement that is constant on the band, the whole copy translates.
TEST(WarpPatch, ConstantBandOffsetTranslatesTheWholeCopyAndKeepsItsRelief) {
  PointCloud copy = test::sample_height_field(
      40, 40, 0.025f, [](float x, float y) { return 0.05f * std::sin(9 * x) * std::cos(7 * y); });
  for (auto& p : copy.positions)
    copy.colors.push_back(Vec3f(0.2f + 0.5f * p.x(), 0.3f, 0.6f));
  std::vector<Index> band;
  std::vector<Vec3f> targets, target_colors;
  const Vec3f offset(0.01f, -0.02f, 0.015f), tint(0.1f, -0.05f, 0.0f);
  for (Index i = 0; i < copy.size(); ++i) {
    const Vec3f& p = copy.positions[i];
    if (std::min({p.x(), p.y(), 0.975f - p.x(), 0.975f - p.y()}) < 0.07f) {
      band.push_back(i);
      targets.push_back(p + offset);
      target_colors.push_back(copy.colors[i] + tint);
    }
  }
  const WarpResult w = warp_patch(copy.positions, copy.colors, band, targets, target_colors);
  EXPECT_TRUE(w.geometry.converged);
  EXPECT_TRUE(w.color.converged);
  EXPECT_EQ(w.unconstrained, 0u);
  for (std::size_t j = 0; j < band.size(); ++j) {
    EXPECT_EQ(w.positions[band[j]], targets[j]);
    EXPECT_EQ(w.colors[band[j]], target_colors[j]);
  }
  for (Index i = 0; i < copy.size(); ++i) {
    EXPECT_LT((w.positions[i] - copy.positions[i] - offset).norm(), 1e-5f);
    EXPECT_LT((w.colors[i] - copy.colors[i] - tint).norm(), 1e-5f);
  }
}

// A band offset that varies along the rim: the interior displacement is its smooth harmonic
// blend, bounded by the band's values (maximum principle), and the relief survives.
TEST(WarpPatch, VaryingBandOffsetIsBlendedWithinItsBounds) {
  PointCloud copy = test::sample_height_field(
      40, 40, 0.025f, [](float x, float y) { return 0.05f * std::sin(9 * x) * std::cos(7 * y); });
  std::vector<Index> band;
  std::vector<Vec3f> targets;
  for (Index i = 0; i < copy.size(); ++i) {
    const Vec3f& p = copy.positions[i];
    if (std::min({p.x(), p.y(), 0.975f - p.x(), 0.975f - p.y()}) < 0.07f) {
      band.push_back(i);
      targets.push_back(p + Vec3f(0, 0, 0.02f * std::sin(6 * p.x()) + 0.01f * p.y()));
    }
  }
  const WarpResult w = warp_patch(copy.positions, {}, band, targets, {});
  EXPECT_TRUE(w.colors.empty());
  float lo = 1e9f, hi = -1e9f;
  for (std::size_t j = 0; j < band.size(); ++j) {
    lo = std::min(lo, targets[j].z() - copy.positions[band[j]].z());
    hi = std::max(hi, targets[j].z() - copy.positions[band[j]].z());
  }
  for (Index i = 0; i < copy.size(); ++i) {
    const Vec3f d = w.positions[i] - copy.positions[i];
    EXPECT_GE(d.z(), lo - 1e-5f);
    EXPECT_LE(d.z(), hi + 1e-5f);
    EXPECT_LT(d.head<2>().norm(), 1e-6f);
  }
}

TEST(NearestRimTargets, MapsEachBandPointToItsNearestRimPoint) {
  const std::vector<Vec3f> copy{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0)};
  const std::vector<Vec3f> rim{Vec3f(2.1f, 0, 0), Vec3f(-0.2f, 0, 0), Vec3f(5, 5, 5)};
  const std::vector<Vec3f> rim_colors{Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1)};
  const std::vector<Index> band{0, 2};
  const RimTargets t = nearest_rim_targets(copy, band, rim, rim_colors);
  ASSERT_EQ(t.rim_index.size(), 2u);
  EXPECT_EQ(t.rim_index[0], 1u);
  EXPECT_EQ(t.rim_index[1], 0u);
  EXPECT_EQ(t.positions[1], rim[0]);
  EXPECT_EQ(t.colors[0], rim_colors[1]);
  EXPECT_NEAR(t.distances[0], 0.2f, 1e-6f);
}

}  // namespace
}  // namespace scanmend
