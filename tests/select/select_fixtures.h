#pragma once
// Fixtures of the select tests: height fields with known relief and colour, their analytic
// principal curvatures, a punched hole described as a HoleRegion, and the world-space reading
// of a candidate's (rotation, mirror) so that a test can check it against the known answer.

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "scanmend/select/hole_region.h"
#include "scanmend/select/rank_candidates.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "support/fixtures.h"

namespace scanmend::test {

using HeightFn = std::function<float(float, float)>;
using ColorFn = std::function<Vec3f(float, float)>;

/// A height field with its analytic principal curvatures (sign: convex toward +z positive, as
/// with outward normals) and optional colours.
struct Scene {
  PointCloud cloud;
  std::vector<float> k1, k2;
};

inline Scene make_scene(int nx, int ny, float spacing, const HeightFn& h,
                        const ColorFn& color = {}) {
  Scene s;
  s.cloud = sample_height_field(nx, ny, spacing, h);
  const float e = spacing * 0.05f;
  for (const Vec3f& p : s.cloud.positions) {
    const double x = p.x(), y = p.y();
    const double hx = (h(x + e, y) - h(x - e, y)) / (2 * e);
    const double hy = (h(x, y + e) - h(x, y - e)) / (2 * e);
    const double hxx = (h(x + e, y) - 2 * h(x, y) + h(x - e, y)) / (e * e);
    const double hyy = (h(x, y + e) - 2 * h(x, y) + h(x, y - e)) / (e * e);
    const double hxy =
        (h(x + e, y + e) - h(x + e, y - e) - h(x - e, y + e) + h(x - e, y - e)) / (4 * e * e);
    const double g = std::sqrt(1 + hx * hx + hy * hy);
    Eigen::Matrix2d first, second;
    first << 1 + hx * hx, hx * hy, hx * hy, 1 + hy * hy;
    second << hxx / g, hxy / g, hxy / g, hyy / g;
    const Eigen::Matrix2d shape = -(first.inverse() * second);
    const Eigen::Vector2cd ev = shape.eigenvalues();
    const double a = ev[0].real(), b = ev[1].real();
    s.k1.push_back(float(std::max(a, b)));
    s.k2.push_back(float(std::min(a, b)));
    if (color) s.cloud.colors.push_back(color(float(x), float(y)));
  }
  return s;
}

/// Removes the points within `radius` (in the plane) of (cx, cy) and returns the hole region
/// with its rim: the remaining points within radius + rim_width.
inline HoleRegion punch_hole(Scene& s, float cx, float cy, float radius, float rim_width,
                             const HeightFn& h) {
  std::vector<Index> keep;
  for (Index i = 0; i < s.cloud.size(); ++i)
    if (std::hypot(s.cloud.positions[i].x() - cx, s.cloud.positions[i].y() - cy) >= radius)
      keep.push_back(i);
  PointCloud kept = select_points(s.cloud, keep);
  std::vector<float> k1, k2;
  for (Index i : keep)
    k1.push_back(s.k1[i]), k2.push_back(s.k2[i]);
  s.cloud = std::move(kept);
  s.k1 = std::move(k1), s.k2 = std::move(k2);
  HoleRegion hole;
  hole.center = Vec3f(cx, cy, h(cx, cy));
  hole.normal = Vec3f::UnitZ();
  hole.radius = radius;
  for (Index i = 0; i < s.cloud.size(); ++i)
    if (std::hypot(s.cloud.positions[i].x() - cx, s.cloud.positions[i].y() - cy) <
        radius + rim_width)
      hole.boundary.push_back(i);
  return hole;
}

/// Exclusion mask: the hole's rim band and the scan's border (within `border` of the box).
inline std::vector<std::uint8_t> exclusion_mask(const PointCloud& cloud, const HoleRegion& hole,
                                                float rim_band, float border) {
  const Eigen::AlignedBox3f box = bounding_box(cloud);
  std::vector<std::uint8_t> mask(cloud.size(), 0);
  for (Index i = 0; i < cloud.size(); ++i) {
    const Vec3f& p = cloud.positions[i];
    const bool near_border = p.x() < box.min().x() + border || p.x() > box.max().x() - border ||
                             p.y() < box.min().y() + border || p.y() > box.max().y() - border;
    const bool near_hole =
        std::hypot(p.x() - hole.center.x(), p.y() - hole.center.y()) < hole.radius + rim_band;
    mask[i] = near_border || near_hole;
  }
  return mask;
}

/// The in-plane (xy) linear part of the map candidate → hole, read in world coordinates: the
/// world direction d near the candidate goes to M d near the hole. For a correct copy of a
/// translated copy M is the identity; of a mirrored copy, a reflection.
inline Eigen::Matrix2f world_map(const Candidate& c, const LocalFrame& hole_frame) {
  Eigen::Matrix2f m;
  for (int axis = 0; axis < 2; ++axis) {
    const Vec3f d = axis == 0 ? Vec3f::UnitX() : Vec3f::UnitY();
    const Vec3f l(d.dot(c.frame.u), d.dot(c.frame.v), 0.f);
    const Vec3f t = candidate_to_hole(l, c.rotation, c.mirrored);
    const Vec3f world = t.x() * hole_frame.u + t.y() * hole_frame.v;
    m.col(axis) = Eigen::Vector2f(world.x(), world.y());
  }
  return m;
}

/// Angle in degrees between M and the target linear map (both nearly orthogonal 2 × 2).
inline float map_angle_error(const Eigen::Matrix2f& m, const Eigen::Matrix2f& target) {
  const Eigen::Matrix2f r = target.transpose() * m;  // ≈ rotation when the handedness agrees
  if (r.determinant() < 0) return 180.f;
  return float(std::abs(std::atan2(r(1, 0) - r(0, 1), r(0, 0) + r(1, 1))) * 180.0 /
               std::numbers::pi);
}

/// Distance of a - b to the nearest point of the lattice period·Z².
inline float lattice_offset(const Vec3f& a, const Vec3f& b, float period) {
  const float dx = std::remainder(a.x() - b.x(), period);
  const float dy = std::remainder(a.y() - b.y(), period);
  return std::hypot(dx, dy);
}

/// Builds the spatial structures a SelectContext points at and keeps them alive.
struct ContextHolder {
  KdTree tree;
  KnnGraph graph;
  std::vector<std::uint8_t> excluded;
  SelectContext ctx;
  ContextHolder(const Scene& s, std::vector<std::uint8_t> mask, std::size_t k = 8)
      : tree(s.cloud.positions), graph(build_knn_graph(tree, k)), excluded(std::move(mask)) {
    ctx.tree = &tree;
    ctx.graph = &graph;
    ctx.k1 = s.k1;
    ctx.k2 = s.k2;
    ctx.excluded = excluded;
    ctx.spacing = 1.f;  // every scene here is a unit grid
  }
};

}  // namespace scanmend::test
