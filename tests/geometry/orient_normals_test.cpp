#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/core/error.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

double fraction_agreeing(const std::vector<Vec3f>& normals, const std::vector<Vec3f>& truth) {
  std::size_t ok = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    ok += normals[i].dot(truth[i]) > 0;
  return double(ok) / double(truth.size());
}

// PCA normals, oriented: the whole pipeline as the CLI runs it.
std::vector<Vec3f> oriented_pca_normals(const PointCloud& cloud, OrientNormalsResult* info,
                                        OrientNormalsOptions options = {}) {
  KdTree tree(cloud.positions);
  const KnnGraph graph = build_knn_graph(tree, 16);
  auto normals = estimate_normals(cloud, graph).normals;
  *info = orient_normals_mst(cloud, graph, normals, options);
  return normals;
}

TEST(OrientNormals, SphereOutward) {
  const PointCloud sphere = test::sample_sphere(20000);
  OrientNormalsResult info;
  const auto normals = oriented_pca_normals(sphere, &info);
  EXPECT_EQ(info.components, 1u);
  EXPECT_EQ(fraction_agreeing(normals, sphere.normals), 1.0);
}

TEST(OrientNormals, NoisySphereOutward) {
  // Noise of 0.2 spacing: PCA normals are off by 3° on average (normals_test), signs must not be.
  PointCloud sphere = test::sample_sphere(20000);
  test::add_gaussian_noise(sphere, 0.005f, 7);
  OrientNormalsResult info;
  const auto normals = oriented_pca_normals(sphere, &info);
  const double agreeing = fraction_agreeing(normals, sphere.normals);
  std::cout << "noisy sphere (sigma = 0.2 spacing): agreement " << agreeing << "\n";
  EXPECT_EQ(agreeing, 1.0);
}

TEST(OrientNormals, TorusOutward) {
  // Genus 1: a propagation that jumped the hole would flip the inner rim.
  const PointCloud torus = test::sample_torus(240, 60, 1.0f, 0.3f);
  OrientNormalsResult info;
  const auto normals = oriented_pca_normals(torus, &info);
  EXPECT_EQ(info.components, 1u);
  EXPECT_EQ(fraction_agreeing(normals, torus.normals), 1.0);
}

// A closed slab 2 spacings thick: kNN edges join its two sheets, whose normals are
// anti-parallel, which Hoppe's weight 1 − |n_i·n_j| alone rates as free (with it, one face
// comes out flipped; at 1.5 spacings both weights fail, as any kNN propagation must).
PointCloud thin_slab() {
  PointCloud c;
  const int n = 100;
  const float h = 0.02f, half = 0.02f;  // spacing, half-thickness
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (const float side : {-1.0f, 1.0f}) {
        c.positions.emplace_back(h * float(i), h * float(j), side * half);
        c.normals.emplace_back(0.0f, 0.0f, side);
      }
  // The four rims, so that the slab is closed.
  for (int t = 0; t <= n; ++t)
    for (int z = -1; z <= 1; ++z) {
      const float a = h * float(t), zz = float(z) * half * 0.5f, e = h * float(n);
      c.positions.emplace_back(a, -h, zz), c.normals.emplace_back(0.0f, -1.0f, 0.0f);
      c.positions.emplace_back(a, e + h, zz), c.normals.emplace_back(0.0f, 1.0f, 0.0f);
      c.positions.emplace_back(-h, a, zz), c.normals.emplace_back(-1.0f, 0.0f, 0.0f);
      c.positions.emplace_back(e + h, a, zz), c.normals.emplace_back(1.0f, 0.0f, 0.0f);
    }
  return c;
}

TEST(OrientNormals, ThinSlabOutward) {
  const PointCloud slab = thin_slab();
  KdTree tree(slab.positions);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const auto pca = estimate_normals(slab, graph).normals;
  // Judge the two big faces only: the rims' PCA normals are ill-defined.
  auto faces_agreeing = [&](const std::vector<Vec3f>& normals) {
    std::size_t ok = 0, count = 0;
    for (std::size_t i = 0; i < slab.size(); ++i)
      if (std::abs(slab.normals[i].z()) == 1.0f) {
        ++count;
        ok += normals[i].dot(slab.normals[i]) > 0;
      }
    return double(ok) / double(count);
  };
  auto ours = pca;
  orient_normals_mst(slab, graph, ours);
  OrientNormalsOptions hoppe;
  hoppe.tangency_weight = 0;
  auto theirs = pca;
  orient_normals_mst(slab, graph, theirs, hoppe);
  std::cout << "thin slab: faces agreeing " << faces_agreeing(ours) << " (Hoppe's weight alone "
            << faces_agreeing(theirs) << ")\n";
  EXPECT_EQ(faces_agreeing(ours), 1.0);
}

TEST(OrientNormals, RandomSignsAndInwardStartsAreRepaired) {
  const PointCloud sphere = test::sample_sphere(5000);
  KdTree tree(sphere.positions);
  const KnnGraph graph = build_knn_graph(tree, 10);
  std::vector<Vec3f> inward(sphere.size());
  for (std::size_t i = 0; i < sphere.size(); ++i)
    inward[i] = -sphere.normals[i];
  auto result = orient_normals_mst(sphere, graph, inward);
  EXPECT_EQ(result.flipped, sphere.size());
  EXPECT_EQ(fraction_agreeing(inward, sphere.normals), 1.0);

  std::mt19937 rng(5);
  std::vector<Vec3f> random = sphere.normals;
  std::size_t negated = 0;
  for (auto& n : random)
    if (rng() & 1) {
      n = -n;
      ++negated;
    }
  result = orient_normals_mst(sphere, graph, random);
  EXPECT_EQ(result.flipped, negated);
  EXPECT_EQ(fraction_agreeing(random, sphere.normals), 1.0);
}

TEST(OrientNormals, WithoutOutwardComponentsFollowTheirSeed) {
  const PointCloud sphere = test::sample_sphere(5000);
  KdTree tree(sphere.positions);
  const KnnGraph graph = build_knn_graph(tree, 10);
  std::vector<Vec3f> normals(sphere.size());
  for (std::size_t i = 0; i < sphere.size(); ++i)
    normals[i] = (i % 3 ? 1.0f : -1.0f) * sphere.normals[i];  // point 0 inward
  OrientNormalsOptions options;
  options.outward = false;
  orient_normals_mst(sphere, graph, normals, options);
  EXPECT_EQ(fraction_agreeing(normals, sphere.normals), 0.0);  // consistently inward, as seed 0
}

TEST(OrientNormals, EachComponentTurnsOutward) {
  PointCloud two = test::sample_sphere(4000, 1.0f, Vec3f(-3, 0, 0));
  append_points(two, test::sample_sphere(6000, 0.5f, Vec3f(3, 1, 0)));
  OrientNormalsResult info;
  const auto normals = oriented_pca_normals(two, &info);
  EXPECT_EQ(info.components, 2u);
  EXPECT_EQ(fraction_agreeing(normals, two.normals), 1.0);
}

TEST(OrientNormals, IdenticalForAnyThreadCount) {
  const PointCloud torus = test::sample_torus(200, 50, 1.0f, 0.35f);
  KdTree tree(torus.positions);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const auto pca = estimate_normals(torus, graph).normals;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = pca;
  orient_normals_mst(torus, graph, one);
  omp_set_num_threads(2);
  auto two = pca;
  orient_normals_mst(torus, graph, two);
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
}

TEST(OrientNormals, TinyAndMismatchedInputs) {
  PointCloud single;
  single.positions.push_back(Vec3f::Zero());
  KdTree tree(single.positions);
  const KnnGraph graph = build_knn_graph(tree, 10);
  std::vector<Vec3f> normals{Vec3f::UnitZ()};
  const auto r = orient_normals_mst(single, graph, normals);
  EXPECT_EQ(r.components, 1u);
  std::vector<Vec3f> wrong(3, Vec3f::UnitZ());
  EXPECT_THROW(orient_normals_mst(single, graph, wrong), PreconditionError);
}

}  // namespace
}  // namespace scanmend
