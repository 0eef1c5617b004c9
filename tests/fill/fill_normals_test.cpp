// The normals of a fill's output: consistent orientation from the preparation (even when the
// detector's labels turn a region over), a normal for every output point, and new normals on the
// side the input file's own normals face.

#include <algorithm>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

using test::Punched;

// The sphere-cap scene without the sampler's normals.
Punched punched_sphere() {
  Punched s = test::sphere_cap_scene();
  s.cloud.normals.clear();
  return s;
}

double outward_fraction(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                        std::size_t begin, std::size_t end) {
  std::size_t out = 0;
  for (std::size_t i = begin; i < end; ++i)
    out += normals[i].dot(positions[i]) > 0;
  return double(out) / double(end - begin);
}

TEST(FillNormals, GivenNormalsWithATurnedOverRegionAreMadeConsistent) {
  // The detector's inside/outside labels can turn whole regions of a scan with holes over
  // (bunny_scan: 33 % of its points); the preparation keeps their directions, not their signs.
  Punched s = punched_sphere();
  for (const Vec3f& p : s.cloud.positions)
    s.holes.oriented_normals.push_back(p.z() < -0.3f ? Vec3f(-p) : p);
  const double given =
      outward_fraction(s.cloud.positions, s.holes.oriented_normals, 0, s.cloud.size());
  ASSERT_LT(given, 0.8);
  const auto prep = prepare_fill(s.cloud, s.holes);
  const std::vector<Vec3f>& n = prep->oriented().normals;
  ASSERT_EQ(n.size(), s.cloud.size());
  EXPECT_GT(outward_fraction(s.cloud.positions, n, 0, n.size()), 0.999);
}

TEST(FillNormals, AnInputWithoutNormalsGetsTheFillsNormalsNotZeros) {
  const Punched s = punched_sphere();
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(s.cloud, s.holes, opt);
  ASSERT_GT(r.added.size(), 30u);
  ASSERT_EQ(r.input_normals.size(), s.cloud.size());
  const PointCloud out = filled_cloud(s.cloud, r);
  ASSERT_EQ(out.normals.size(), out.size());
  for (const Vec3f& m : out.normals)
    ASSERT_NEAR(m.norm(), 1.f, 1e-4f);
  const std::size_t n_in = s.cloud.size();
  // Outward (the MST's vote on a closed surface), and the new points on the same side.
  EXPECT_GT(outward_fraction(out.positions, out.normals, 0, n_in), 0.999);
  EXPECT_EQ(outward_fraction(out.positions, out.normals, n_in, out.size()), 1.0);
  for (std::size_t i = 0; i < n_in; ++i)
    ASSERT_EQ(out.positions[i], s.cloud.positions[i]);
}

TEST(FillNormals, NewNormalsFaceTheSideOfTheInputsOwnNormals) {
  // The file's normals face inward; the preparation turns them over to agree with the given
  // (outward) ones, and the output must still agree with the file.
  Punched s = punched_sphere();
  for (const Vec3f& p : s.cloud.positions) {
    s.cloud.normals.push_back(-p);
    s.holes.oriented_normals.push_back(p);
  }
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(s.cloud, s.holes, opt);
  ASSERT_GT(r.added.size(), 30u);
  const PointCloud out = filled_cloud(s.cloud, r);
  const std::size_t n_in = s.cloud.size();
  for (std::size_t i = 0; i < n_in; ++i)
    ASSERT_EQ(out.normals[i], s.cloud.normals[i]);
  EXPECT_EQ(outward_fraction(out.positions, out.normals, n_in, out.size()), 0.0);
}

TEST(FillNormals, DetectThenFillOnBunnyScanKeepsTheMeshsOrientation) {
  // A real scan with holes, detected then filled as `scanmend fill INPUT` does: the labels of
  // the detector's flood turned a third of its points over (agreement 0.67).
  SCANMEND_REQUIRE_DATA(path, "bunny_scan.ply");
  const PointCloud scan = read_ply(path).cloud;
  ASSERT_FALSE(scan.has_normals());
  ASSERT_FALSE(scan.triangles.empty());
  std::vector<Vec3f> mesh(scan.size(), Vec3f::Zero());
  for (const auto& t : scan.triangles) {
    const Vec3f& a = scan.positions[t[0]];
    const Vec3f n = (scan.positions[t[1]] - a).cross(scan.positions[t[2]] - a);
    for (const Index v : t)
      mesh[v] += n;
  }
  const HoleDetectionResult holes = detect_holes(scan);
  ASSERT_GE(holes.holes.size(), 3u);
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(scan, holes, opt);
  ASSERT_GT(r.added.size(), 100u);
  const PointCloud out = filled_cloud(scan, r);
  std::size_t agree = 0, with_mesh = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (mesh[i].squaredNorm() == 0) continue;
    ++with_mesh;
    agree += out.normals[i].dot(mesh[i]) > 0;
  }
  const double a = double(agree) / double(with_mesh);
  EXPECT_GT(std::max(a, 1 - a), 0.99) << a;
  // Each new point faces the side of its nearest input point.
  const KdTree tree(scan.positions);
  std::size_t along = 0;
  for (std::size_t i = scan.size(); i < out.size(); ++i)
    along += out.normals[i].dot(out.normals[tree.nearest(out.positions[i]).index]) > 0;
  EXPECT_GT(double(along) / double(out.size() - scan.size()), 0.99);
}

}  // namespace
}  // namespace scanmend
