#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>
#include <Eigen/Eigenvalues>

#include "scanmend/core/error.h"
#include "scanmend/geometry/estimate_normals.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

struct AngleStats {
  double mean_deg = 0, max_deg = 0;
};

// Unsigned angle between two directions in degrees. atan2 of |a×b| and |a·b| rather than
// acos(|a·b|), which turns float rounding near 1 into errors of ~0.02°.
double unsigned_angle_deg(const Vec3d& a, const Vec3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180.0 / std::numbers::pi;
}

// Unsigned angle error: estimate_normals does not orient.
AngleStats angle_errors(const std::vector<Vec3f>& estimated, const std::vector<Vec3f>& truth) {
  AngleStats s;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double deg = unsigned_angle_deg(estimated[i].cast<double>(), truth[i].cast<double>());
    s.mean_deg += deg;
    s.max_deg = std::max(s.max_deg, deg);
  }
  s.mean_deg /= double(truth.size());
  return s;
}

TEST(EstimateNormals, CleanSphereWithinAngleBound) {
  const PointCloud sphere = test::sample_sphere(20000);
  KdTree tree(sphere.positions);
  const auto result = estimate_normals(sphere, tree);
  ASSERT_EQ(result.normals.size(), sphere.size());
  EXPECT_EQ(result.k, 16u);
  for (const auto& n : result.normals)
    ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  const AngleStats s = angle_errors(result.normals, sphere.normals);
  std::cout << "clean 20k sphere, k=16: mean " << s.mean_deg << " deg, max " << s.max_deg
            << " deg\n";
  EXPECT_LT(s.mean_deg, 1.0);
  EXPECT_LT(s.max_deg, 5.0);
}

TEST(EstimateNormals, NoisySphereDegradesGracefully) {
  // Noise of 20 % of the spacing (spacing ≈ sqrt(4π/n) ≈ 0.025 on the unit sphere).
  PointCloud sphere = test::sample_sphere(20000);
  const std::vector<Vec3f> truth = sphere.normals;
  test::add_gaussian_noise(sphere, 0.005f, 7);
  KdTree tree(sphere.positions);
  const auto k16 = angle_errors(estimate_normals(sphere, tree).normals, truth);
  NormalEstimationOptions wide;
  wide.k = 32;
  const auto k32 = angle_errors(estimate_normals(sphere, tree, wide).normals, truth);
  std::cout << "noisy sphere (sigma = 0.2 spacing): k=16 mean " << k16.mean_deg << " max "
            << k16.max_deg << " deg; k=32 mean " << k32.mean_deg << " max " << k32.max_deg
            << " deg\n";
  EXPECT_LT(k16.mean_deg, 8.0);
  EXPECT_LT(k32.mean_deg, k16.mean_deg);  // a wider neighbourhood averages noise better
}

TEST(EstimateNormals, ClosedFormSolverMatchesIterativeOnFlatPatches) {
  // Nearly flat neighbourhoods far from the origin are where a closed-form 3×3 eigensolver in
  // low precision breaks down. Compare with Eigen's iterative QR solver in double.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const float flatness : {1e-1f, 1e-3f, 1e-5f}) {
    PointCloud patch;
    const Vec3f offset(1000.0f, -2000.0f, 500.0f);
    const Eigen::Matrix3f rot =
        Eigen::AngleAxisf(0.7f, Vec3f(1, 2, 3).normalized()).toRotationMatrix();
    for (int i = 0; i < 400; ++i)
      patch.positions.push_back(offset + rot * Vec3f(u(rng), u(rng), flatness * u(rng)));
    KdTree tree(patch.positions);
    const KnnGraph graph = build_knn_graph(tree, 16);
    const auto result = estimate_normals(patch, graph);
    double worst = 0;
    for (Index i = 0; i < patch.size(); ++i) {
      Vec3d mean = patch.positions[i].cast<double>();
      for (const Index j : graph.neighbors(i))
        mean += patch.positions[j].cast<double>();
      mean /= 17.0;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      auto add = [&](Index j) {
        const Vec3d d = patch.positions[j].cast<double>() - mean;
        cov += d * d.transpose();
      };
      add(i);
      for (const Index j : graph.neighbors(i))
        add(j);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
      const Vec3d ref = solver.eigenvectors().col(0);
      worst = std::max(worst, unsigned_angle_deg(ref, result.normals[i].cast<double>()));
    }
    std::cout << "flatness " << flatness << ": worst closed-form vs iterative " << worst
              << " deg\n";
    EXPECT_LT(worst, 1e-3) << "flatness " << flatness;
    if (flatness <= 1e-3f) {
      // And the normal is the patch's: the rotated z axis.
      const Vec3f axis = rot.col(2);
      for (const auto& n : result.normals)
        ASSERT_GT(std::abs(n.dot(axis)), 0.999f);
    }
  }
}

TEST(EstimateNormals, SurfaceVariationSeparatesPlanesFromScatter) {
  PointCloud plane = test::sample_height_field(60, 60, 0.1f, [](float, float) { return 0.0f; });
  KdTree plane_tree(plane.positions);
  const auto flat = estimate_normals(plane, plane_tree);
  for (std::size_t i = 0; i < plane.size(); ++i) {
    ASSERT_LT(flat.surface_variation[i], 1e-6f);
    ASSERT_GT(std::abs(flat.normals[i].z()), 0.99999f);
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  PointCloud blob;
  for (int i = 0; i < 4000; ++i)
    blob.positions.emplace_back(u(rng), u(rng), u(rng));
  KdTree blob_tree(blob.positions);
  const auto scatter = estimate_normals(blob, blob_tree);
  double mean = 0;
  for (const float v : scatter.surface_variation) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f / 3.0f + 1e-6f);
    mean += v;
  }
  EXPECT_GT(mean / double(blob.size()), 0.1);
}

TEST(EstimateNormals, GraphAndTreeOverloadsAgreeAndThreadCountDoesNotMatter) {
  const PointCloud torus = test::sample_torus(120, 40, 1.0f, 0.3f);
  KdTree tree(torus.positions);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const KnnGraph graph = build_knn_graph(tree, 24);
  NormalEstimationOptions options;
  options.k = 12;
  const auto from_graph = estimate_normals(torus, graph, options);
  omp_set_num_threads(2);
  const auto from_tree = estimate_normals(torus, tree, options);
  omp_set_num_threads(saved);
  EXPECT_EQ(from_graph.k, 12u);  // the first 12 of the graph's 24 neighbours
  EXPECT_EQ(from_graph.normals, from_tree.normals);
  EXPECT_EQ(from_graph.surface_variation, from_tree.surface_variation);
}

TEST(EstimateNormals, DegenerateInputs) {
  PointCloud empty;
  KdTree empty_tree(empty.positions);
  EXPECT_TRUE(estimate_normals(empty, empty_tree).normals.empty());
  PointCloud same;
  same.positions.assign(5, Vec3f(1, 1, 1));  // all neighbours coincide
  KdTree same_tree(same.positions);
  const auto r = estimate_normals(same, same_tree);
  ASSERT_EQ(r.normals.size(), 5u);
  for (const auto& n : r.normals)
    EXPECT_EQ(n, Vec3f(0, 0, 1));
  PointCloud other = test::sample_sphere(100);
  const KnnGraph wrong = build_knn_graph(same_tree, 4);
  EXPECT_THROW(estimate_normals(other, wrong), PreconditionError);
}

}  // namespace
}  // namespace scanmend
