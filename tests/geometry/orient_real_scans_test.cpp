// Orientation on the closed real models of the data folder, checked against the outward normals
// of their own mesh faces.

#include <gtest/gtest.h>

#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/io/ply.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

struct Agreement {
  double fraction = 0;     ///< points whose oriented normal agrees in sign with the mesh's
  std::size_t points = 0;  ///< points with a mesh normal (referenced by a face)
  double signed_volume = 0;
};

Agreement orientation_agreement(const PointCloud& cloud) {
  // Area-weighted vertex normals of the faces, and the mesh's signed volume, which is positive
  // exactly when its faces wind outward (so the reference itself is outward).
  std::vector<Vec3d> mesh_normal(cloud.size(), Vec3d::Zero());
  Agreement a;
  for (const auto& t : cloud.triangles) {
    const Vec3d p0 = cloud.positions[t[0]].cast<double>(),
                p1 = cloud.positions[t[1]].cast<double>(),
                p2 = cloud.positions[t[2]].cast<double>();
    const Vec3d n = (p1 - p0).cross(p2 - p0);
    for (const Index v : t)
      mesh_normal[v] += n;
    a.signed_volume += p0.dot(p1.cross(p2)) / 6.0;
  }
  KdTree tree(cloud.positions);
  const KnnGraph graph = build_knn_graph(tree, 16);
  const auto pca = estimate_normals(cloud, graph).normals;
  auto agreement = [&](const std::vector<Vec3f>& normals) {
    std::size_t agree = 0, points = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (mesh_normal[i].squaredNorm() == 0) continue;
      ++points;
      agree += normals[i].cast<double>().dot(mesh_normal[i]) > 0;
    }
    a.points = points;
    return points ? double(agree) / double(points) : 0.0;
  };
  auto normals = pca;
  const OrientNormalsResult info = orient_normals_mst(cloud, graph, normals);
  a.fraction = agreement(normals);
  OrientNormalsOptions hoppe;  // for the record: Hoppe et al.'s weight alone
  hoppe.tangency_weight = 0;
  auto hoppe_normals = pca;
  orient_normals_mst(cloud, graph, hoppe_normals, hoppe);
  std::cout << "  " << cloud.size() << " points, " << info.components << " component(s), "
            << a.points << " with a mesh normal, agreement " << a.fraction
            << " (Hoppe's weight alone: " << agreement(hoppe_normals) << ")\n";
  return a;
}

void expect_outward(const std::filesystem::path& file) {
  const ReadResult read = read_ply(file);
  ASSERT_FALSE(read.cloud.triangles.empty()) << file << " has no faces";
  std::cout << file.filename().string() << ":\n";
  const Agreement a = orientation_agreement(read.cloud);
  EXPECT_GT(a.signed_volume, 0) << "the reference mesh is not wound outward";
  EXPECT_GT(a.points, read.cloud.size() * 9 / 10);
  EXPECT_GE(a.fraction, 0.99) << file;
}

TEST(OrientRealScans, BunnyClosedOutward) {
  SCANMEND_REQUIRE_DATA(file, "bunny_closed.ply");
  expect_outward(file);
}

TEST(OrientRealScans, ArmadilloOutward) {
  SCANMEND_REQUIRE_DATA(file, "armadillo.ply");
  expect_outward(file);
}

TEST(OrientRealScans, RockerArmOutward) {
  // Genus 1 with sharp creases: the hard case for MST propagation.
  SCANMEND_REQUIRE_DATA(file, "rocker_arm.ply");
  expect_outward(file);
}

}  // namespace
}  // namespace scanmend
