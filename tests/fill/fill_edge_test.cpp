// A hole that wraps over an edge: most of its rim faces its plane, the rest lies on a wall seen
// edge-on from it (docs/fill.md, "Session 10: holes over an edge").
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "scanmend/fill/fill_holes.h"

namespace scanmend {
namespace {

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

// A ball 6 spacings from the edge, of radius 8, takes a disc off the top and a smaller one off
// the wall. The wall's rim points face across the hole's plane; when the outline ignored them,
// its sectors over the wall were interpolated from the top's rim, and the smooth surface ran on
// past the edge into the air (docs/fill.md, session 10).
TEST(FillEdge, AHoleOverAnEdgeStaysOnTheSurface) {
  const PointCloud full = top_and_wall();
  const Vec3f center(kEdgeX - 6.f, 30.f, 0.f);
  const float radius = 8.f;
  std::vector<Index> keep;
  std::vector<Vec3f> removed;
  for (Index i = 0; i < full.size(); ++i) {
    if ((full.positions[i] - center).norm() < radius)
      removed.push_back(full.positions[i]);
    else
      keep.push_back(i);
  }
  const PointCloud cloud = select_points(full, keep);
  HoleDetectionResult holes;
  Hole hole;
  hole.id = 0;
  hole.center = center;
  hole.radius = radius;
  for (Index i = 0; i < cloud.size(); ++i)
    if ((cloud.positions[i] - center).norm() < radius + 1.2f) hole.boundary.push_back(i);
  holes.holes.push_back(hole);

  FillOptions options;
  options.method = FillMethod::Smooth;
  options.match_noise = false;
  const FillResult r = fill_holes(cloud, holes, options);
  ASSERT_GT(r.added.size(), 50u);
  std::size_t off = 0;
  double sum = 0;
  for (const Vec3f& p : r.added.positions) {
    const float d = surface_distance(p);
    sum += d;
    if (d > 1.f) ++off;
  }
  const double mean = sum / double(r.added.size());
  std::cout << r.added.size() << " new points for " << removed.size() << " removed; mean distance "
            << mean << ", " << off << " farther than a spacing\n";
  // Measured 0.123 and 7.0 % (21 of 300); with the wall's rim left out of the outline 0.345
  // and 12.7 % (41 of 324).
  EXPECT_LT(mean, 0.2);
  EXPECT_LT(double(off), 0.1 * double(r.added.size()));
}

}  // namespace
}  // namespace scanmend
