// Covering what one height field leaves open (docs/fill.md, "Covering the remainder"): a ball
// hole punched across the edge of a thin plate removes parts of its top, side and bottom faces,
// which no single plane sees all of.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "scanmend/fill/fill_holes.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

/// The surface of the box [0, lx] × [0, ly] × [0, lz] sampled on a unit grid per face, with
/// outward normals (edge points once, on the first face that has them).
PointCloud box_surface(int lx, int ly, int lz) {
  PointCloud c;
  auto add = [&](const Vec3f& p, const Vec3f& n) {
    c.positions.push_back(p);
    c.normals.push_back(n);
  };
  for (int x = 0; x <= lx; ++x)
    for (int y = 0; y <= ly; ++y) {
      add(Vec3f(x, y, lz), Vec3f::UnitZ());
      add(Vec3f(x, y, 0), -Vec3f::UnitZ());
    }
  for (int z = 1; z < lz; ++z) {
    for (int y = 0; y <= ly; ++y) {
      add(Vec3f(lx, y, z), Vec3f::UnitX());
      add(Vec3f(0, y, z), -Vec3f::UnitX());
    }
    for (int x = 1; x < lx; ++x) {
      add(Vec3f(x, ly, z), Vec3f::UnitY());
      add(Vec3f(x, 0, z), -Vec3f::UnitY());
    }
  }
  return c;
}

struct EdgeHole {
  PointCloud cloud;
  std::vector<Vec3f> removed;
  HoleDetectionResult holes;
};

/// A plate 40 × 40 × `thickness` with a ball of `radius` punched at the middle of its x = 40
/// edge, at mid-height: described as the detector would (rim = the remaining points within 1.2
/// spacings of the ball).
EdgeHole edge_hole(int thickness, float radius) {
  const PointCloud box = box_surface(40, 40, thickness);
  const Vec3f center(40.f, 20.f, 0.5f * float(thickness));
  EdgeHole e;
  Hole hole;
  hole.id = 0;
  hole.center = center;
  hole.radius = radius;
  hole.normal = Vec3f::UnitX();
  for (std::size_t i = 0; i < box.size(); ++i) {
    const float d = (box.positions[i] - center).norm();
    if (d < radius) {
      e.removed.push_back(box.positions[i]);
      continue;
    }
    if (d < radius + 1.2f) hole.boundary.push_back(Index(e.cloud.size()));
    e.cloud.positions.push_back(box.positions[i]);
    e.cloud.normals.push_back(box.normals[i]);
  }
  e.holes.holes.push_back(hole);
  return e;
}

/// Fraction of `removed` farther than `dist` from every point of `input` and `added`.
double uncovered(const EdgeHole& e, const PointCloud& added, float dist) {
  std::vector<Vec3f> all = e.cloud.positions;
  all.insert(all.end(), added.positions.begin(), added.positions.end());
  const KdTree tree(all);
  std::size_t miss = 0;
  for (const Vec3f& p : e.removed)
    miss += std::sqrt(tree.nearest(p).sq_distance) > dist;
  return double(miss) / double(e.removed.size());
}

/// Smallest distance from a new point to an input point, and between two new points.
std::pair<float, float> closest(const EdgeHole& e, const PointCloud& added) {
  const KdTree input(e.cloud.positions), self(added.positions);
  float to_input = 1e9f, to_new = 1e9f;
  std::vector<Neighbor> nb;
  for (const Vec3f& p : added.positions) {
    to_input = std::min(to_input, std::sqrt(input.nearest(p).sq_distance));
    self.knn(p, 2, nb);
    if (nb.size() == 2) to_new = std::min(to_new, std::sqrt(nb[1].sq_distance));
  }
  return {to_input, to_new};
}

TEST(CoverRemainder, HoleAcrossAThinPlatesEdgeIsCoveredOnAllThreeFaces) {
  // Thickness 4, ball radius 6 at the edge: the hole takes a half disc of radius 6 from the side
  // face and discs of radius ≈ 5.7 from the top and bottom faces. The rim's mean normal is +x,
  // so the top and bottom faces are edge-on to the first round's plane.
  const EdgeHole e = edge_hole(4, 6.f);
  ASSERT_GT(e.removed.size(), 100u);
  FillOptions one;
  one.method = FillMethod::Smooth;
  one.cover_rounds = 1;
  FillOptions rounds = one;
  rounds.cover_rounds = 3;
  const FillResult first = fill_holes(e.cloud, e.holes, one);
  const FillResult all = fill_holes(e.cloud, e.holes, rounds);
  ASSERT_EQ(all.holes.size(), 1u);
  const double miss_first = uncovered(e, first.added, 1.5f);
  const double miss_all = uncovered(e, all.added, 1.5f);
  const HoleFillReport& r = all.holes[0];
  std::cout << "plate edge: uncovered (> 1.5 spacings) one round " << miss_first << ", " << r.rounds
            << " rounds " << miss_all << " (" << r.remainder_patches << " patches, "
            << r.remainder_points << " of " << r.points_added << " points)\n";
  EXPECT_EQ(first.holes[0].rounds, 1);
  EXPECT_EQ(first.holes[0].remainder_points, 0u);
  EXPECT_GT(miss_first, 0.2);  // one height field cannot see the top and bottom faces
  EXPECT_GE(r.rounds, 2);
  EXPECT_GT(r.remainder_points, 0u);
  EXPECT_EQ(r.points_added, all.added.size());
  EXPECT_LT(miss_all, 0.05);
  // The first round's points are kept as they were, in order, but for those a remainder patch
  // lies over or under (replaced_points); the remainder comes after them.
  ASSERT_EQ(all.added.size(), first.added.size() - r.replaced_points + r.remainder_points);
  std::size_t j = 0;
  for (std::size_t i = 0; i < first.added.size() - r.replaced_points; ++i, ++j) {
    while (j < first.added.size() && first.added.positions[j] != all.added.positions[i])
      ++j;
    ASSERT_LT(j, first.added.size()) << "first-round point " << i << " changed or out of order";
  }
  // Nothing stacked on the scan or on each other (the density rule, 0.6 spacing).
  const auto [to_input, to_new] = closest(e, all.added);
  EXPECT_GE(to_input, 0.55f);
  EXPECT_GE(to_new, 0.55f);
  // No point beyond the punched ball (the remainder cannot run away over the plate).
  const Vec3f c = e.holes.holes[0].center;
  for (const Vec3f& p : all.added.positions)
    EXPECT_LT((p - c).norm(), 6.f + 2.f);
}

TEST(CoverRemainder, DeterministicWhateverTheThreadCount) {
  // Two edge holes, filled in parallel: the rounds of each read only the input and its own
  // points, so one thread and two give the same points in the same order.
  EdgeHole e = edge_hole(4, 6.f);
  Hole second = e.holes.holes[0];
  second.id = 1;
  second.center = Vec3f(20.f, 40.f, 2.f);  // the middle of the y = 40 edge
  second.normal = Vec3f::UnitY();
  second.boundary.clear();
  PointCloud kept;
  constexpr Index kRemoved = std::numeric_limits<Index>::max();
  std::vector<Index> old_to_new(e.cloud.size(), kRemoved);
  for (std::size_t i = 0; i < e.cloud.size(); ++i) {
    if ((e.cloud.positions[i] - second.center).norm() < 6.f) continue;
    old_to_new[i] = Index(kept.size());
    kept.positions.push_back(e.cloud.positions[i]);
    kept.normals.push_back(e.cloud.normals[i]);
  }
  std::vector<Index> first_rim;
  for (Index i : e.holes.holes[0].boundary)
    if (old_to_new[i] != kRemoved) first_rim.push_back(old_to_new[i]);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const float d = (kept.positions[i] - second.center).norm();
    if (d < 7.2f) second.boundary.push_back(Index(i));
  }
  HoleDetectionResult holes;
  holes.holes.push_back(e.holes.holes[0]);
  holes.holes[0].boundary = first_rim;
  holes.holes.push_back(second);
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const FillResult one = fill_holes(kept, holes, opt);
  omp_set_num_threads(2);
  const FillResult two = fill_holes(kept, holes, opt);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.holes.size(), 2u);
  EXPECT_GE(one.holes[0].rounds, 2);
  EXPECT_GE(one.holes[1].rounds, 2);
  ASSERT_EQ(one.added.size(), two.added.size());
  for (std::size_t i = 0; i < one.added.size(); ++i) {
    ASSERT_EQ(one.added.positions[i], two.added.positions[i]);
    ASSERT_EQ(one.added.normals[i], two.added.normals[i]);
  }
  EXPECT_EQ(one.added_hole_id, two.added_hole_id);
}

TEST(CoverRemainder, FlatHoleNeedsOneRound) {
  // A hole in the middle of the top face: one height field covers it, nothing remains open.
  const PointCloud box = box_surface(30, 30, 8);
  const Vec3f center(15.f, 15.f, 8.f);
  PointCloud cloud;
  Hole hole;
  hole.id = 0;
  hole.center = center;
  hole.radius = 5.f;
  hole.normal = Vec3f::UnitZ();
  for (std::size_t i = 0; i < box.size(); ++i) {
    const float d = (box.positions[i] - center).norm();
    if (d < 5.f) continue;
    if (d < 6.2f) hole.boundary.push_back(Index(cloud.size()));
    cloud.positions.push_back(box.positions[i]);
    cloud.normals.push_back(box.normals[i]);
  }
  HoleDetectionResult holes;
  holes.holes.push_back(hole);
  FillOptions opt;
  opt.method = FillMethod::Smooth;
  const FillResult r = fill_holes(cloud, holes, opt);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(r.holes[0].rounds, 1);
  EXPECT_EQ(r.holes[0].remainder_patches, 0u);
  EXPECT_GT(r.added.size(), 50u);
}

}  // namespace
}  // namespace scanmend
