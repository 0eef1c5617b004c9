#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/core/error.h"
#include "scanmend/select/principal_curvatures.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

struct Errors {
  double k1 = 0, k2 = 0;  // mean absolute error
};

// A cylinder of radius r around z sampled uniformly at random (irregular sampling).
PointCloud random_cylinder(std::size_t n, float r, float height, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(0.f, 2.f * std::numbers::pi_v<float>);
  std::uniform_real_distribution<float> z(0.f, height);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float a = angle(rng);
    const Vec3f nrm(std::cos(a), std::sin(a), 0.f);
    c.positions.push_back(Vec3f(r * nrm.x(), r * nrm.y(), z(rng)));
    c.normals.push_back(nrm);
  }
  return c;
}

Errors cylinder_errors(const PointCloud& c, const PrincipalCurvatures& pc, float r, float z0,
                       float z1) {
  Errors e;
  std::size_t n = 0;
  for (Index i = 0; i < c.size(); ++i) {
    const float z = c.positions[i].z();
    if (z < z0 || z > z1) continue;
    e.k1 += std::abs(pc.k1[i] - 1.f / r);
    e.k2 += std::abs(pc.k2[i]);
    ++n;
  }
  e.k1 /= double(n);
  e.k2 /= double(n);
  return e;
}

TEST(PrincipalCurvatures, SphereGivesInverseRadius) {
  const float R = 2.f;
  PointCloud s = test::sample_sphere(4000, R);
  KdTree tree(s.positions);
  const PrincipalCurvatures pc = estimate_principal_curvatures(s, tree);
  ASSERT_EQ(pc.k1.size(), s.size());
  double rel = 0, worst = 0;
  for (Index i = 0; i < s.size(); ++i) {
    EXPECT_GE(pc.k1[i], pc.k2[i]);
    const double e = 0.5 * (std::abs(pc.k1[i] * R - 1.0) + std::abs(pc.k2[i] * R - 1.0));
    rel += e;
    worst = std::max(worst, e);
    EXPECT_NEAR(pc.d1[i].dot(s.normals[i]), 0.f, 1e-4f);
    EXPECT_NEAR(pc.d1[i].dot(pc.d2[i]), 0.f, 1e-4f);
  }
  rel /= double(s.size());
  RecordProperty("mean_relative_error", std::to_string(rel));
  std::printf("sphere: mean relative error %.5f, worst %.5f\n", rel, worst);
  EXPECT_LT(rel, 0.005);
  EXPECT_LT(worst, 0.02);
  EXPECT_EQ(pc.degenerate, 0u);
}

TEST(PrincipalCurvatures, InwardNormalsFlipTheSign) {
  PointCloud s = test::sample_sphere(2000, 1.f);
  for (auto& n : s.normals)
    n = -n;
  KdTree tree(s.positions);
  const PrincipalCurvatures pc = estimate_principal_curvatures(s, tree);
  double mean = 0;
  for (Index i = 0; i < s.size(); ++i)
    mean += 0.5 * (pc.k1[i] + pc.k2[i]);
  EXPECT_NEAR(mean / double(s.size()), -1.0, 0.01);
}

TEST(PrincipalCurvatures, CylinderGivesInverseRadiusAndAxisDirection) {
  const float r = 0.5f;
  // 64 around (spacing 0.049) by 41 along 2 units (spacing 0.05): near-square cells.
  PointCloud c = test::sample_cylinder(64, 41, r, 2.f);
  KdTree tree(c.positions);
  const PrincipalCurvatures pc = estimate_principal_curvatures(c, tree);
  const Errors e = cylinder_errors(c, pc, r, 0.3f, 1.7f);
  std::printf("cylinder: mean |k1 - 1/r| r = %.5f, mean |k2| r = %.5f\n", e.k1 * r, e.k2 * r);
  EXPECT_LT(e.k1 * r, 0.01);
  EXPECT_LT(e.k2 * r, 0.01);
  for (Index i = 0; i < c.size(); ++i) {
    const float z = c.positions[i].z();
    if (z < 0.3f || z > 1.7f) continue;
    EXPECT_GT(std::abs(pc.d2[i].z()), 0.99f) << "point " << i;
  }
}

TEST(PrincipalCurvatures, PlaneIsFlat) {
  PointCloud p = test::sample_height_field(30, 30, 0.1f, [](float, float) { return 0.f; });
  KdTree tree(p.positions);
  const PrincipalCurvatures pc = estimate_principal_curvatures(p, tree);
  for (Index i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(pc.k1[i], 0.f, 1e-5f);
    EXPECT_NEAR(pc.k2[i], 0.f, 1e-5f);
  }
}

// Irregular sampling: the three estimators on a randomly sampled cylinder, where uniform weights
// let crowded directions bias the tensor.
TEST(PrincipalCurvatures, EstimatorsRankedOnIrregularSampling) {
  const float r = 0.5f;
  PointCloud c = random_cylinder(6000, r, 2.f, 11);
  KdTree tree(c.positions);
  Errors e[3];
  for (int m = 0; m < 3; ++m) {
    CurvatureOptions opt;
    opt.estimator = CurvatureEstimator(m);
    e[m] = cylinder_errors(c, estimate_principal_curvatures(c, tree, opt), r, 0.3f, 1.7f);
    std::printf("random cylinder, estimator %d: mean |k1 - 1/r| r = %.4f, mean |k2| r = %.4f\n", m,
                e[m].k1 * r, e[m].k2 * r);
  }
  const Errors& uniform = e[int(CurvatureEstimator::VotingUniform)];
  const Errors& coverage = e[int(CurvatureEstimator::VotingCoverage)];
  const Errors& fit = e[int(CurvatureEstimator::EulerFit)];
  EXPECT_LT(coverage.k1 + coverage.k2, uniform.k1 + uniform.k2);
  EXPECT_LT(fit.k1 + fit.k2, coverage.k1 + coverage.k2);
  EXPECT_LT(fit.k1 * r, 0.05);
  EXPECT_LT(fit.k2 * r, 0.05);
}

TEST(PrincipalCurvatures, NoisySphereStaysBounded) {
  const float R = 1.f;
  PointCloud s = test::sample_sphere(6000, R);
  // Position noise of 0.2 % of R (about 5 % of the spacing) and normals tilted by ~1°.
  test::add_gaussian_noise(s, 0.002f * R, 5);
  std::mt19937 rng(6);
  std::normal_distribution<float> tilt(0.f, 0.0175f / std::sqrt(2.f));
  for (auto& n : s.normals)
    n = (n + Vec3f(tilt(rng), tilt(rng), tilt(rng))).normalized();
  KdTree tree(s.positions);
  CurvatureOptions opt;
  opt.k = 32;  // a wider neighbourhood averages the noise
  const PrincipalCurvatures pc = estimate_principal_curvatures(s, tree, opt);
  double mean_err = 0;
  for (Index i = 0; i < s.size(); ++i)
    mean_err += 0.5 * (std::abs(pc.k1[i] * R - 1) + std::abs(pc.k2[i] * R - 1));
  mean_err /= double(s.size());
  std::printf("noisy sphere: mean relative error %.4f\n", mean_err);
  EXPECT_LT(mean_err, 0.1);
}

TEST(PrincipalCurvatures, DeterministicAcrossThreadCounts) {
  PointCloud t = test::sample_torus(60, 30, 1.f, 0.3f);
  KdTree tree(t.positions);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const PrincipalCurvatures a = estimate_principal_curvatures(t, tree);
  omp_set_num_threads(4);
  const PrincipalCurvatures b = estimate_principal_curvatures(t, tree);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.k1, b.k1);
  EXPECT_EQ(a.k2, b.k2);
  for (Index i = 0; i < t.size(); ++i)
    EXPECT_EQ(a.d1[i], b.d1[i]);
}

// The graph version reads the same neighbours in the same order as the tree version, so every
// output is equal bit for bit: on irregular sampling, with exact duplicates (ties at distance 0)
// and points on a neighbour's normal line, for k equal to and below the graph's.
TEST(PrincipalCurvatures, FromTheKnnGraphEqualsFromTheTree) {
  PointCloud c = random_cylinder(3000, 1.f, 4.f, 7);
  for (Index i = 0; i < 40; ++i) {
    c.positions.push_back(c.positions[i * 7]);  // duplicates
    c.normals.push_back(c.normals[i * 7]);
  }
  for (Index i = 0; i < 20; ++i) {  // a point straight above another along its normal
    c.positions.push_back(c.positions[i * 11] + 0.01f * c.normals[i * 11]);
    c.normals.push_back(c.normals[i * 11]);
  }
  const KdTree tree(c.positions);
  const KnnGraph graph = build_knn_graph(tree, 16);
  for (const std::size_t k : {std::size_t(16), std::size_t(9)})
    for (const CurvatureEstimator e :
         {CurvatureEstimator::EulerFit, CurvatureEstimator::VotingCoverage,
          CurvatureEstimator::VotingUniform}) {
      CurvatureOptions o;
      o.k = k;
      o.estimator = e;
      const PrincipalCurvatures a = estimate_principal_curvatures(c, tree, o);
      const PrincipalCurvatures b = estimate_principal_curvatures(c, graph, o);
      EXPECT_EQ(a.k1, b.k1);
      EXPECT_EQ(a.k2, b.k2);
      EXPECT_EQ(a.d1, b.d1);
      EXPECT_EQ(a.d2, b.d2);
      EXPECT_EQ(a.degenerate, b.degenerate);
    }
  CurvatureOptions wide;
  wide.k = 20;
  EXPECT_THROW(estimate_principal_curvatures(c, graph, wide), PreconditionError);
}

TEST(PrincipalCurvatures, RejectsCloudWithoutNormals) {
  PointCloud s = test::sample_sphere(100);
  s.normals.clear();
  KdTree tree(s.positions);
  EXPECT_THROW(estimate_principal_curvatures(s, tree), PreconditionError);
}

}  // namespace
}  // namespace scanmend
