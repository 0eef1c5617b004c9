// Hole detection on synthetic surfaces with known holes (sphere, torus, bumpy height field),
// with noise, on open patches, and on real scans when the data is present.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/core/error.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "support/data_path.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

using test::add_gaussian_noise;
using test::punch_ball_hole;

// Index of the detected hole whose centre is within half of `radius` of `center`, or -1.
int match(const HoleDetectionResult& r, const Vec3f& center, float radius) {
  for (const Hole& h : r.holes)
    if ((h.center - center).norm() <= 0.5f * radius) return h.id;
  return -1;
}

// The fraction of a hole's boundary points lying within `tol` of the punched ball's rim.
double on_rim(const PointCloud& c, const Hole& h, const Vec3f& center, float radius, float tol) {
  std::size_t ok = 0;
  for (const Index i : h.boundary)
    ok += (c.positions[i] - center).norm() <= radius + tol;
  return h.boundary.empty() ? 0.0 : double(ok) / double(h.boundary.size());
}

TEST(DetectHoles, CompleteSphereHasNoHoles) {
  const PointCloud sphere = test::sample_sphere(6000);
  const auto r = detect_holes(sphere);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_TRUE(r.border.empty());
  EXPECT_GT(r.cell_size, 0.0f);
  EXPECT_GT(r.diagnostics.maxima, 0u);
}

TEST(DetectHoles, SphereNormalsAreOrientedOutward) {
  const PointCloud sphere = test::sample_sphere(6000);
  const auto r = detect_holes(sphere);
  ASSERT_EQ(r.oriented_normals.size(), sphere.size());
  std::size_t out = 0;
  for (std::size_t i = 0; i < sphere.size(); ++i)
    out += r.oriented_normals[i].dot(sphere.positions[i]) > 0;
  EXPECT_EQ(out, sphere.size());
  EXPECT_GT(r.diagnostics.oriented_by_labels, sphere.size() * 9 / 10);
}

TEST(DetectHoles, CompleteTorusHasNoHoles) {
  // The torus's handle is genus, not a hole: the fronts pass through it without a rim.
  const PointCloud torus = test::sample_torus(160, 60, 1.0f, 0.35f);
  const auto r = detect_holes(torus);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_TRUE(r.border.empty());
}

void expect_sphere_holes(float noise_in_spacings) {
  PointCloud sphere = test::sample_sphere(8000);
  const Vec3f c1 = Vec3f(1, 1, 1).normalized(), c2 = Vec3f(-1, 0.2f, -0.5f).normalized();
  punch_ball_hole(sphere, c1, 0.25f);
  punch_ball_hole(sphere, c2, 0.2f);
  const float s = std::sqrt(4.0f * 3.14159f / 8000.0f);  // Fibonacci spacing
  if (noise_in_spacings > 0) add_gaussian_noise(sphere, noise_in_spacings * s, 7u);
  const auto r = detect_holes(sphere);
  ASSERT_EQ(r.holes.size(), 2u);
  const int h1 = match(r, c1, 0.25f), h2 = match(r, c2, 0.2f);
  ASSERT_GE(h1, 0);
  ASSERT_GE(h2, 0);
  EXPECT_NE(h1, h2);
  EXPECT_NEAR(r.holes[std::size_t(h1)].radius, 0.25f, 0.06f);
  EXPECT_NEAR(r.holes[std::size_t(h2)].radius, 0.2f, 0.05f);
  EXPECT_GT(std::abs(r.holes[std::size_t(h1)].normal.dot(c1)), 0.9f);
  EXPECT_GT(r.holes[std::size_t(h1)].normal.dot(c1), 0.0f);  // outward
  EXPECT_GE(on_rim(sphere, r.holes[std::size_t(h1)], c1, 0.25f, 2.5f * s), 0.9);
  EXPECT_GE(on_rim(sphere, r.holes[std::size_t(h2)], c2, 0.2f, 2.5f * s), 0.9);
  EXPECT_NEAR(r.holes[std::size_t(h1)].area, 3.14159f * 0.25f * 0.25f,
              0.5f * 3.14159f * 0.25f * 0.25f);
  for (const Hole& h : r.holes) {
    EXPECT_GT(h.confidence, 0.3f);
    EXPECT_EQ(h.loop_order.size(), h.boundary.size());
  }
  EXPECT_TRUE(r.border.empty());
}

TEST(DetectHoles, SphereWithTwoPunchedHoles) {
  expect_sphere_holes(0.0f);
}

TEST(DetectHoles, NoisySphereWithTwoPunchedHoles) {
  expect_sphere_holes(0.4f);
}

// 40 points in a tight clump at `at`: too many for the statistical outlier test.
void add_clump(PointCloud& cloud, const Vec3f& at) {
  for (int i = 0; i < 40; ++i)
    cloud.positions.emplace_back(at + 0.01f * Vec3f(float(i % 4), float(i / 4 % 5), float(i / 20)));
}

// A cluster far away stretches the field's box; the cap on its cells would coarsen the cell for
// every hole. It is dropped as detached (a clump near the surface is kept); with that off the
// result warns, and an explicit cell that fine over the box is refused with a clear error
// instead of exhausting memory.
TEST(DetectHoles, FarClusterIsDroppedOrReported) {
  PointCloud sphere = test::sample_sphere(8000);
  punch_ball_hole(sphere, Vec3f(1, 1, 1).normalized(), 0.25f);
  const auto alone = detect_holes(sphere);
  EXPECT_TRUE(alone.warnings.empty());
  ASSERT_EQ(alone.holes.size(), 1u);
  PointCloud far = sphere;
  add_clump(far, Vec3f(0, 0, 1.6f));  // 0.6 from the sphere: part of the scene
  add_clump(far, Vec3f::Constant(2000.f));
  const auto dropped = detect_holes(far);
  EXPECT_TRUE(dropped.warnings.empty());
  EXPECT_EQ(dropped.diagnostics.outliers, alone.diagnostics.outliers + 40);
  EXPECT_NEAR(dropped.cell_size, alone.cell_size, 0.01f * alone.cell_size);  // the clump's spacing
  ASSERT_EQ(dropped.holes.size(), 1u);
  EXPECT_EQ(dropped.holes[0].boundary, alone.holes[0].boundary);

  DetectOptions keep;
  keep.remove_detached_clusters = false;
  const auto coarse = detect_holes(far, keep);
  ASSERT_EQ(coarse.warnings.size(), 1u);
  EXPECT_NE(coarse.warnings[0].find("--cell-size"), std::string::npos) << coarse.warnings[0];
  EXPECT_GT(coarse.cell_size, 10.f * alone.cell_size);
  keep.cell_size = alone.cell_size;
  EXPECT_THROW(detect_holes(far, keep), PreconditionError);
  // Explicit cells beyond the scan's resolution either way are refused, not run (a cell of 1e20
  // crashed: its distances overflow single precision).
  for (const float h : {1e-9f, 1e3f, 1e20f}) {
    DetectOptions explicit_cell;
    explicit_cell.cell_size = h;
    EXPECT_THROW(detect_holes(sphere, explicit_cell), PreconditionError) << h;
  }
}

TEST(DetectHoles, TorusWithAPunchedHole) {
  PointCloud torus = test::sample_torus(200, 70, 1.0f, 0.4f);
  const Vec3f c(1.4f, 0.0f, 0.0f);  // on the outer equator
  punch_ball_hole(torus, c, 0.2f);
  const auto r = detect_holes(torus);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(match(r, c, 0.2f), 0);
}

// Small holes on the sphere (radius 4 and 4.5 Fibonacci spacings, too shallow for a
// membrane): their rim curves hold 18–25 flagged points, which fill under 60 % of the 36
// sectors about the centre but close in their own loop order (session 6). Measured: the
// sector coverage alone misses 4 of these 12, the loop coverage finds all 12, and nothing else
// is reported (nor on the complete sphere, CompleteSphereHasNoHoles).
TEST(DetectHoles, SparseRimOfASmallHoleClosesInLoopOrder) {
  const std::size_t n = 8000;
  const float s = std::sqrt(4.0f * 3.14159f / float(n));  // Fibonacci spacing
  DetectOptions sectors_only;
  sectors_only.min_curve_loop_coverage = 0;
  int missed_by_sectors = 0;
  for (const float radius : {4.0f * s, 4.5f * s})
    for (const float noise : {0.0f, 0.3f})
      for (const std::uint32_t seed : {1u, 2u, 3u}) {
        PointCloud sphere = test::sample_sphere(n);
        const float t = float(seed);
        const Vec3f c = Vec3f(std::cos(t), std::sin(t), 0.3f * t - 0.6f).normalized();
        punch_ball_hole(sphere, c, radius);
        if (noise > 0) add_gaussian_noise(sphere, noise * s, seed + 10u);
        const auto r = detect_holes(sphere);
        ASSERT_EQ(r.holes.size(), 1u) << radius / s << " " << noise << " " << seed;
        EXPECT_EQ(match(r, c, radius), 0);
        const auto before = detect_holes(sphere, sectors_only);
        EXPECT_LE(before.holes.size(), 1u);
        if (match(before, c, radius) < 0) ++missed_by_sectors;
      }
  EXPECT_EQ(missed_by_sectors, 4);  // what the loop order fixes
}

TEST(DetectHoles, HoleWhoseMembraneLeavesTheBandIsStillAHole) {
  // A closed surface has no border: a hole whose membrane runs out of a narrow band (here 5
  // cells for a hole about 4 cells wide; on real models a large hole, or a rim next to a sharp
  // edge whose tangent wedge reaches into the air) is still a hole, because its rim's open fans
  // face its centre. The first version reported such gaps as `border`.
  PointCloud sphere = test::sample_sphere(8000);
  const Vec3f c = Vec3f(1, 1, 1).normalized();
  punch_ball_hole(sphere, c, 0.6f);
  DetectOptions opt;
  opt.max_band_cells = 4;
  const auto r = detect_holes(sphere, opt);
  EXPECT_GE(r.diagnostics.far_holes, 1u);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(match(r, c, 0.6f), 0);
  EXPECT_TRUE(r.border.empty());
}

TEST(DetectHoles, HoleCentreLiesOnTheMissingCap) {
  // The centre is lifted from the rim's plane onto the surface the hole removed (the rim's
  // tangent planes continued across as a paraboloid). On the unit sphere a hole of chord radius
  // 0.6 has its rim plane 1 − cos(asin 0.6) = 0.2 below the sphere; the cap's centre is on it.
  for (const float noise : {0.0f, 0.3f}) {
    PointCloud sphere = test::sample_sphere(8000);
    const Vec3f c = Vec3f(-1, 0.2f, -0.5f).normalized();
    punch_ball_hole(sphere, c, 0.6f);
    const float s = std::sqrt(4.0f * 3.14159f / 8000.0f);
    if (noise > 0) add_gaussian_noise(sphere, noise * s, 11u);
    const auto r = detect_holes(sphere);
    ASSERT_EQ(r.holes.size(), 1u) << "noise " << noise;
    const Hole& h = r.holes[0];
    EXPECT_NEAR(h.center.norm(), 1.0f, 0.08f) << "noise " << noise;  // rim plane: 0.2 off
    EXPECT_LT((h.center - c).norm(), 0.1f) << "noise " << noise;
  }
}

TEST(DetectHoles, SparselySampledRegionIsNeitherOutliersNorAHole) {
  // Non-uniform sampling: a polar cap sampled 6× more sparsely (2.4× the spacing), like a
  // coarsely tessellated face of a mesh. Its samples score far above the cloud's mean
  // neighbour distance, but not above their own neighbours': the neighbour-relative outlier
  // test (default) keeps them, so the cap is no point-set gap. The plain statistical filter
  // drops them.
  const PointCloud dense = test::sample_sphere(12000);
  PointCloud cloud;
  std::size_t in_cap = 0;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const bool cap = dense.positions[i].z() > 0.7f;
    if (cap && (in_cap++ % 6) != 0) continue;
    cloud.positions.push_back(dense.positions[i]);
  }
  const auto r = detect_holes(cloud);
  EXPECT_LT(r.diagnostics.outliers, 3u);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_TRUE(r.border.empty());
  DetectOptions plain;
  plain.outlier_neighbor_ratio = 0.0f;
  const auto p = detect_holes(cloud, plain);
  EXPECT_GT(p.diagnostics.outliers, 10u);
}

// A bumpy open patch: its border is `border`, never a hole; a punched hole inside is a hole.
PointCloud bumpy_plane(float spacing) {
  return test::sample_height_field(80, 80, spacing, [](float x, float y) {
    return 0.05f * std::sin(4.0f * x) * std::cos(3.0f * y);
  });
}

TEST(DetectHoles, OpenPatchBorderIsNotAHole) {
  const PointCloud plane = bumpy_plane(0.02f);
  const auto r = detect_holes(plane);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_GT(r.border.size(), 200u);  // 4 × 80 edge points
}

TEST(DetectHoles, HoleInABumpyPlane) {
  for (const float noise : {0.0f, 0.3f}) {
    PointCloud plane = bumpy_plane(0.02f);
    const Vec3f c(0.8f, 0.8f, 0.05f * std::sin(3.2f) * std::cos(2.4f));
    punch_ball_hole(plane, c, 0.2f);
    if (noise > 0) add_gaussian_noise(plane, noise * 0.02f, 3u);
    auto r = detect_holes(plane);
    ASSERT_EQ(r.holes.size(), 1u) << "noise " << noise;
    EXPECT_EQ(match(r, c, 0.2f), 0);
    EXPECT_GE(on_rim(plane, r.holes[0], c, 0.2f, 0.05f), 0.9);
    EXPECT_GT(r.border.size(), 200u);
    DetectOptions with_border;
    with_border.include_border = true;
    r = detect_holes(plane, with_border);
    EXPECT_GE(r.holes.size(), 2u);
  }
}

// The rim-curve pass must tell the outer border, whose open fans face away from its centre,
// from a hole, whose fans face inward, and must not find holes on a complete surface or count a
// membrane hole twice.
TEST(DetectHoles, RimCurvesTellTheBorderFromAHole) {
  DetectOptions curves;
  curves.rim_curve_holes = true;  // the default, stated: this test is about that pass
  EXPECT_TRUE(detect_holes(test::sample_sphere(6000), curves).holes.empty());
  const PointCloud open = bumpy_plane(0.02f);
  auto r = detect_holes(open, curves);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_GT(r.border.size(), 200u);
  PointCloud plane = bumpy_plane(0.02f);
  const Vec3f c(0.8f, 0.8f, 0.05f * std::sin(3.2f) * std::cos(2.4f));
  punch_ball_hole(plane, c, 0.2f);
  r = detect_holes(plane, curves);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(match(r, c, 0.2f), 0);
  EXPECT_GT(r.border.size(), 200u);
}

// A cap of the sphere sampled 12 times more sparsely than the rest (kept: outlier removal
// would drop its points and make it a real hole) has a ring of boundary points at its edge,
// with an inward-facing, closed, wide rim. It is no hole: its samples lie inside the ring. With
// the emptiness tests loosened the same ring is reported, so these tests are what decide.
TEST(DetectHoles, SparselySampledCapIsNotAHole) {
  const PointCloud sphere = test::sample_sphere(20000);
  std::vector<Index> keep;
  int in_cap = 0;
  for (Index i = 0; i < sphere.size(); ++i)
    if ((sphere.positions[i] - Vec3f(0, 0, 1)).norm() >= 0.4f || in_cap++ % 12 == 0)
      keep.push_back(i);
  const PointCloud cloud = select_points(sphere, keep);
  DetectOptions options;
  options.remove_outliers = false;
  auto r = detect_holes(cloud, options);
  EXPECT_TRUE(r.holes.empty());
  EXPECT_GE(r.diagnostics.rejected_curves, 1u);
  options.max_interior_samples = cloud.size();
  options.min_curve_empty_ratio = 0.0f;
  r = detect_holes(cloud, options);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(match(r, Vec3f(0, 0, 1), 0.4f), 0);
}

// Clouds of a handful of points: the kNN graph then holds fewer than 6 neighbours per point,
// which every per-point spacing must allow for (run under the sanitizers in CI).
TEST(DetectHoles, TinyCloudsAreHandled) {
  for (const std::size_t count : {1u, 2u, 5u, 7u, 12u, 40u}) {
    const PointCloud sphere = test::sample_sphere(count);
    const auto r = detect_holes(sphere);
    EXPECT_TRUE(r.holes.empty()) << count;
    EXPECT_EQ(r.oriented_normals.size(), count);
  }
}

TEST(DetectHoles, SameResultWhateverTheThreadCount) {
  PointCloud sphere = test::sample_sphere(6000);
  punch_ball_hole(sphere, Vec3f(0, 0, 1), 0.3f);
  add_gaussian_noise(sphere, 0.01f, 5u);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto a = detect_holes(sphere);
  omp_set_num_threads(std::max(2, threads));
  const auto b = detect_holes(sphere);
  omp_set_num_threads(threads);
  ASSERT_EQ(a.holes.size(), b.holes.size());
  for (std::size_t i = 0; i < a.holes.size(); ++i) {
    EXPECT_EQ(a.holes[i].boundary, b.holes[i].boundary);
    EXPECT_EQ(a.holes[i].loop_order, b.holes[i].loop_order);
    EXPECT_EQ(a.holes[i].center, b.holes[i].center);
  }
  EXPECT_EQ(a.oriented_normals, b.oriented_normals);
  EXPECT_EQ(a.border, b.border);
}

TEST(DetectHoles, IndicesReferToTheInputEvenWithOutliers) {
  PointCloud sphere = test::sample_sphere(6000);
  punch_ball_hole(sphere, Vec3f(0, 0, 1), 0.3f);
  const auto outliers = test::add_uniform_outliers(sphere, 30, 0.5f, 11u);
  const auto r = detect_holes(sphere);
  ASSERT_EQ(r.holes.size(), 1u);
  for (const Index i : r.holes[0].boundary) {
    ASSERT_LT(i, sphere.size());
    EXPECT_NEAR(sphere.positions[i].norm(), 1.0f, 0.05f);  // on the sphere, not an outlier
  }
  EXPECT_GE(r.diagnostics.outliers, 1u);
  // The neighbour-relative test keeps sparse regions but still drops isolated points.
  DetectOptions relative;
  relative.outlier_neighbor_ratio = 2.0f;
  const auto r2 = detect_holes(sphere, relative);
  ASSERT_EQ(r2.holes.size(), 1u);
  EXPECT_GE(r2.diagnostics.outliers, 1u);
}

// bunny_scan's real holes are the loops of its mesh's boundary edges. Not all 5 are found yet
// (4 of 5, docs/detect.md: the 22-vertex loop is missed); what is asserted is that what is
// found is real: at least the four measured holes, each lying on the mesh's boundary, and no
// border.
TEST(DetectHolesRealData, BunnyScanHolesLieOnItsMeshBoundary) {
  SCANMEND_REQUIRE_DATA(path, "bunny_scan.ply");
  const PointCloud cloud = read_ply(path).cloud;
  ASSERT_FALSE(cloud.triangles.empty());
  const auto r = detect_holes(cloud);
  std::map<std::pair<Index, Index>, int> edges;
  for (const auto& t : cloud.triangles)
    for (int e = 0; e < 3; ++e) {
      const Index a = t[std::size_t(e)], b = t[std::size_t((e + 1) % 3)];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<Vec3f> rim;
  for (const auto& [e, count] : edges)
    if (count == 1) {
      rim.push_back(cloud.positions[e.first]);
      rim.push_back(cloud.positions[e.second]);
    }
  ASSERT_FALSE(rim.empty());
  const KdTree rim_tree(rim);
  EXPECT_GE(r.holes.size(), 4u);
  EXPECT_LE(r.holes.size(), 5u);
  EXPECT_TRUE(r.border.empty());
  for (const Hole& h : r.holes) {
    std::size_t on = 0;
    for (const Index i : h.boundary)
      on += std::sqrt(rim_tree.nearest(cloud.positions[i]).sq_distance) <= 2.0f * r.mean_nn;
    EXPECT_GE(double(on), 0.9 * double(h.boundary.size())) << "hole " << h.id;
  }
}

TEST(DetectHolesRealData, ClosedModelsHaveNoHoles) {
  for (const char* name : {"bunny_closed.ply", "armadillo.ply", "rocker_arm.ply"}) {
    SCANMEND_REQUIRE_DATA(path, name);
    const auto r = detect_holes(read_ply(path).cloud);
    EXPECT_EQ(r.holes.size(), 0u) << name;
  }
}

// The chameleon point set (the paper's Fig. 17 model) is closed, but its dorsal crest, tail,
// feet and stick are thin parts sampled a few points across, whose open-fan gaps and far
// membranes look like an open scan's edge: 315 "border" points before the closed-surface rule.
// Its fronts' inside/outside labels decide 52 % of the points, so it has no border at all, and
// without the rule (a share above 1) the border is back.
TEST(DetectHolesRealData, ClosedPointSetWithThinPartsHasNoBorder) {
  SCANMEND_REQUIRE_DATA(path, "chameleon_rgb.ply");
  const PointCloud cloud = read_ply(path).cloud;
  const auto r = detect_holes(cloud);
  EXPECT_GE(double(r.diagnostics.oriented_by_labels),
            DetectOptions{}.closed_label_fraction * double(cloud.size()));
  EXPECT_TRUE(r.border.empty()) << r.border.size() << " border points";
  EXPECT_TRUE(r.holes.empty()) << r.holes.size() << " holes";
  DetectOptions open;
  open.closed_label_fraction = 1.5f;
  const auto without = detect_holes(cloud, open);
  EXPECT_GT(without.border.size(), 100u);
  EXPECT_GT(without.diagnostics.border_membranes, 0u);
}

// bunny_closed's flat bottom is a cap tessellated with few, large triangles. Its few inner
// vertices score more than twice the cloud's mean neighbour distance and are dropped as
// outliers, which leaves, as a point set, a ring of boundary points around an empty region; its
// rim points are sampled about twice as sparsely as the surface next to them (measured
// 1.74–2.47). The rim-density test rejects it; without it the cap is reported; with the
// neighbour-relative outlier test its vertices stay and there is no gap at all.
TEST(DetectHolesRealData, BunnyClosedSparseCapIsNotAHole) {
  SCANMEND_REQUIRE_DATA(path, "bunny_closed.ply");
  const PointCloud cloud = read_ply(path).cloud;  // no hole by default: ClosedModelsHaveNoHoles
  // With the plain statistical filter (outlier_neighbor_ratio 0, the default until 13 Dec) the
  // cap's sparse vertices are dropped and the cap becomes a gap, which only the rim-density
  // test rejects; with the neighbour-relative filter (now the default) they stay.
  DetectOptions options;
  options.max_rim_spacing_ratio = std::numeric_limits<float>::infinity();
  options.outlier_neighbor_ratio = 0.0f;
  const auto r = detect_holes(cloud, options);
  ASSERT_GE(r.holes.size(), 1u);
  for (const Hole& h : r.holes)
    EXPECT_LT(h.center.y(), -0.4f);  // on the bottom (y from −0.49)
  options.outlier_neighbor_ratio = 2.0f;
  const auto kept = detect_holes(cloud, options);
  EXPECT_TRUE(kept.holes.empty());
  EXPECT_LT(kept.diagnostics.outliers, r.diagnostics.outliers);
}

}  // namespace
}  // namespace scanmend
