// A hole that wraps over an edge: most of its rim faces its plane, the rest lies on a wall seen
// edge-on from it (docs/fill.md, "Session 10: holes over an edge").
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/core/hash_random.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

using test::ball_hole;

constexpr float kEdgeX = 40.f, kWallDepth = 14.f;
// The wall leans back under the top (an overhang, as at the rocker arm's creases): its normal
// turns away from the top's (n·z = −0.62), so its rim points face away from the hole's plane.
const Vec3f kWallDown = Vec3f(-0.8f, 0.f, -1.f).normalized();
const Vec3f kWallNormal = Vec3f(1.f, 0.f, -0.8f).normalized();

/// A flat top (z = 0, x ≤ kEdgeX) and the wall below its edge on a unit lattice, with their
/// exact normals.
PointCloud top_and_wall() {
  PointCloud c;
  for (int y = 0; y < 60; ++y) {
    const float shift = (y & 1) ? 0.5f : 0.f;
    for (int i = 0; float(i) + shift <= kEdgeX - 0.5f; ++i)
      c.positions.emplace_back(float(i) + shift, float(y), 0.f),
          c.normals.push_back(Vec3f::UnitZ());
    for (int k = 0; float(k) + shift + 0.5f <= kWallDepth; ++k)
      c.positions.push_back(Vec3f(kEdgeX, float(y), 0.f) + (float(k) + shift + 0.5f) * kWallDown),
          c.normals.push_back(kWallNormal);
  }
  return c;
}

/// Distance from `p` to the top and wall surface.
float surface_distance(const Vec3f& p) {
  const Vec3f e(kEdgeX, p.y(), 0.f);  // the nearest point of the edge line
  const float to_edge = (p - e).norm();
  const float top = p.x() <= kEdgeX ? std::abs(p.z()) : to_edge;
  const float wall = (p - e).dot(kWallDown) >= 0 ? std::abs((p - e).dot(kWallNormal)) : to_edge;
  return std::min(top, wall);
}

/// The smooth fill, its surface scored without the scan's noise continued on it.
FillOptions smooth_fill() {
  FillOptions options;
  options.method = FillMethod::Smooth;
  options.match_noise = false;
  return options;
}

/// The top and wall with a ball of radius 8 punched 6 spacings from the edge: a disc off the
/// top and a smaller one off the wall.
struct EdgeHole {
  PointCloud cloud;
  HoleDetectionResult holes;
  std::size_t removed = 0;
};

EdgeHole ball_over_the_edge() {
  const PointCloud full = top_and_wall();
  const Vec3f center(kEdgeX - 6.f, 30.f, 0.f);
  const float radius = 8.f;
  std::vector<Index> keep;
  for (Index i = 0; i < full.size(); ++i)
    if ((full.positions[i] - center).norm() >= radius) keep.push_back(i);
  EdgeHole e;
  e.cloud = select_points(full, keep);
  e.removed = full.size() - keep.size();
  e.holes.holes.push_back(ball_hole(e.cloud, 0, center, radius, 1.2f));
  return e;
}

// The wall's rim points face across the hole's plane; when the outline ignored them, its sectors
// over the wall were interpolated from the top's rim, and the smooth surface ran on past the
// edge into the air (docs/fill.md, session 10).
TEST(FillEdge, AHoleOverAnEdgeStaysOnTheSurface) {
  const EdgeHole e = ball_over_the_edge();
  const FillResult r = fill_holes(e.cloud, e.holes, smooth_fill());
  ASSERT_GT(r.added.size(), 50u);
  std::size_t off = 0;
  double sum = 0;
  for (const Vec3f& p : r.added.positions) {
    const float d = surface_distance(p);
    sum += d;
    if (d > 1.f) ++off;
  }
  const double mean = sum / double(r.added.size());
  std::cout << r.added.size() << " new points for " << e.removed << " removed; mean distance "
            << mean << ", " << off << " farther than a spacing\n";
  // Measured 0.122 and 7.5 % (21 of 279; 0.123 and 21 of 300 before the first fill's points
  // under the wall's patch were dropped); with the wall's rim left out of the outline 0.345
  // and 12.7 % (41 of 324).
  EXPECT_LT(mean, 0.2);
  EXPECT_LT(double(off), 0.1 * double(r.added.size()));
}

/// Pairs of `pts` (unit `normals`) within `reach` of each other of which one lies over or under
/// the other: less than `tangential` from its normal's line, more than `normal` along it.
std::size_t stacked_pairs(const std::vector<Vec3f>& pts, const std::vector<Vec3f>& normals,
                          float reach, float tangential, float normal) {
  const KdTree tree(pts);
  std::vector<Neighbor> nb;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    tree.radius(pts[i], reach, nb);
    for (const Neighbor& q : nb) {
      if (q.index <= i) continue;
      const Vec3f d = pts[q.index] - pts[i];
      const float along = d.dot(normals[i]);
      pairs += std::abs(along) > normal &&
               (d - along * normals[i]).squaredNorm() < tangential * tangential;
    }
  }
  return pairs;
}

// The same scene: the remainder's patch on the wall overlaps the first height field's edge over
// it, and the first fill's points under it go (docs/fill.md, "Session 11: one layer where
// patches overlap").
TEST(FillEdge, PatchesOverlappingAtAnEdgeLeaveOneLayer) {
  const EdgeHole e = ball_over_the_edge();
  const FillResult r = fill_holes(e.cloud, e.holes, smooth_fill());
  ASSERT_EQ(r.holes.size(), 1u);
  const HoleFillReport& h = r.holes[0];
  const float a = h.sample_spacing;
  const std::size_t stacked =
      stacked_pairs(r.added.positions, r.added.normals, 2 * a, 0.7f * a, 0.3f * a);
  std::cout << h.points_added << " points, " << h.remainder_points << " of the remainder, "
            << h.replaced_points << " first-fill points replaced; stacked pairs " << stacked
            << '\n';
  EXPECT_GT(h.replaced_points, 0u);
  EXPECT_EQ(stacked, 0u);
}

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3f closest_on_triangle(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const float denom = 1.f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Distance from p to a mesh: the nearest of the triangles around its 8 nearest vertices.
float mesh_distance(const PointCloud& mesh, const KdTree& tree,
                    const std::vector<std::vector<std::size_t>>& faces_of, const Vec3f& p) {
  std::vector<Neighbor> nb;
  tree.knn(p, 8, nb);
  float best = std::numeric_limits<float>::infinity();
  for (const Neighbor& v : nb)
    for (const std::size_t f : faces_of[v.index]) {
      const auto& t = mesh.triangles[f];
      const Vec3f q =
          closest_on_triangle(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
      best = std::min(best, (p - q).norm());
    }
  return best;
}

// The rocker arm's two crease holes of the benchmark (its punched case, holes 1 and 3), with
// Gaussian noise of 0.3 spacings: what the first height field leaves on the crease's far face
// is covered by remainder patches, whose planes must face the scan's rim there, not the first
// patch's edge (docs/fill.md, session 10). Scored against the clean mesh.
TEST(FillEdgeRealData, NoisyCreaseHolesAreCoveredNearTheSurface) {
  SCANMEND_REQUIRE_DATA(path, "rocker_arm.ply");
  const PointCloud clean = read_ply(path).cloud;
  ASSERT_FALSE(clean.triangles.empty());
  const KdTree clean_tree(clean.positions);
  std::vector<std::vector<std::size_t>> faces_of(clean.size());
  for (std::size_t f = 0; f < clean.triangles.size(); ++f)
    for (const Index v : clean.triangles[f])
      faces_of[v].push_back(f);
  const float s = estimate_spacing(clean_tree).mean_nn;
  const std::vector<std::pair<Vec3f, float>> balls = {
      {Vec3f(-0.151096f, -0.0412949f, 0.198445f), 0.0784317f},
      {Vec3f(0.149694f, 0.117002f, -0.075325f), 0.0763312f}};
  PointCloud noisy;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const Vec3f& p = clean.positions[i];
    bool removed = false;
    for (const auto& [c, r] : balls)
      removed = removed || (p - c).norm() < r;
    if (removed) continue;
    Vec3f q = p;
    for (int axis = 0; axis < 3; ++axis) {
      const double u1 = 1.0 - unit_hash(3 * i + std::size_t(axis));
      const double u2 = unit_hash(splitmix64(3 * i + std::size_t(axis)));
      q[axis] +=
          0.3f * s * float(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
    }
    noisy.positions.push_back(q);
  }
  HoleDetectionResult holes;
  for (std::size_t k = 0; k < balls.size(); ++k)
    holes.holes.push_back(ball_hole(noisy, int(k), balls[k].first, balls[k].second, 1.2f * s));
  const FillResult r = fill_holes(noisy, holes, smooth_fill());
  ASSERT_EQ(r.holes.size(), 2u);
  std::vector<double> mean;
  for (const HoleFillReport& h : r.holes) {
    // The hole's new points, in order: its first fill, then the remainder's.
    std::vector<std::size_t> own;
    for (std::size_t i = 0; i < r.added.size(); ++i)
      if (r.added_hole_id[i] == h.hole_id) own.push_back(i);
    ASSERT_EQ(own.size(), h.points_added);
    const std::size_t first = h.points_added - h.remainder_points;
    double all = 0, remainder = 0;
    for (std::size_t k = 0; k < own.size(); ++k) {
      const double d = mesh_distance(clean, clean_tree, faces_of, r.added.positions[own[k]]) / s;
      all += d;
      if (k >= first) remainder += d;
    }
    std::cout << "hole " << h.hole_id << ": " << h.points_added << " points, mean distance to the "
              << "clean mesh " << all / double(h.points_added) << " spacings; remainder "
              << h.remainder_points << " points, "
              << remainder / double(std::max<std::size_t>(h.remainder_points, 1)) << '\n';
    mean.push_back(all / double(h.points_added));
  }
  // Measured 1.51 (remainder 2.47) and 0.982 (1.66 and 0.955 while the first fill's points
  // under remainder patches stayed, session 10); with the planes of the loops' mean normal over
  // all their points, 1.93 (remainder 3.10) and 0.954.
  EXPECT_LT(mean[0], 1.8);
  EXPECT_LT(mean[1], 1.1);
}

}  // namespace
}  // namespace scanmend
