#pragma once
// Synthetic scenes of the fill tests: a repeated relief and a striped colour pattern on a height
// field, and a unit sphere, with holes punched and described as the detector would describe them.

#include <cmath>
#include <functional>
#include <vector>

#include "scanmend/detect/detect_holes.h"
#include "support/fixtures.h"
#include "support/relief.h"

namespace scanmend::test {

// Vertical stripes of period 8: red and blue bands with a sharp edge.
inline Vec3f stripes(float x, float /*y*/) {
  const float t = std::remainder(x, 8.f);
  return std::abs(t) < 2.f ? Vec3f(0.9f, 0.1f, 0.1f) : Vec3f(0.1f, 0.2f, 0.9f);
}

/// The hole a ball of `radius` at `center` leaves in `cloud`, described as the detector would:
/// its rim is the remaining points within `reach` of the ball.
inline Hole ball_hole(const PointCloud& cloud, int id, const Vec3f& center, float radius,
                      float reach) {
  Hole hole;
  hole.id = id;
  hole.center = center;
  hole.radius = radius;
  for (Index i = 0; i < cloud.size(); ++i)
    if ((cloud.positions[i] - center).norm() < radius + reach) hole.boundary.push_back(i);
  return hole;
}

/// Punches holes (planar radius `radius` around each centre) into a height field and describes
/// them as the detector would: rim = the remaining points within 1.2 spacings of the cut,
/// border = points within 1.5 of the grid's edge.
struct Punched {
  PointCloud cloud;
  HoleDetectionResult holes;
};

inline Punched punch(PointCloud cloud, const std::vector<Eigen::Vector2f>& centers, float radius,
                     const std::function<float(float, float)>& h) {
  std::vector<Index> keep;
  for (Index i = 0; i < cloud.size(); ++i) {
    bool inside = false;
    for (const auto& c : centers)
      inside = inside ||
               std::hypot(cloud.positions[i].x() - c.x(), cloud.positions[i].y() - c.y()) < radius;
    if (!inside) keep.push_back(i);
  }
  Punched p;
  p.cloud = select_points(cloud, keep);
  const Eigen::AlignedBox3f box = bounding_box(p.cloud);
  for (std::size_t k = 0; k < centers.size(); ++k) {
    Hole hole;
    hole.id = int(k);
    hole.center = Vec3f(centers[k].x(), centers[k].y(), h(centers[k].x(), centers[k].y()));
    hole.radius = radius;
    for (Index i = 0; i < p.cloud.size(); ++i)
      if (std::hypot(p.cloud.positions[i].x() - centers[k].x(),
                     p.cloud.positions[i].y() - centers[k].y()) < radius + 1.2f)
        hole.boundary.push_back(i);
    p.holes.holes.push_back(hole);
  }
  for (Index i = 0; i < p.cloud.size(); ++i) {
    const Vec3f& q = p.cloud.positions[i];
    if (q.x() < box.min().x() + 1.5f || q.x() > box.max().x() - 1.5f ||
        q.y() < box.min().y() + 1.5f || q.y() > box.max().y() - 1.5f)
      p.holes.border.push_back(i);
  }
  return p;
}

inline float rms_height_error(const PointCloud& added,
                              const std::function<float(float, float)>& h) {
  double sum = 0;
  for (const Vec3f& p : added.positions)
    sum += std::pow(p.z() - h(p.x(), p.y()), 2);
  return float(std::sqrt(sum / std::max<std::size_t>(added.size(), 1)));
}

inline float mean_color_error(const PointCloud& added) {
  double sum = 0;
  for (std::size_t i = 0; i < added.size(); ++i)
    sum += (added.colors[i] - stripes(added.positions[i].x(), added.positions[i].y())).norm();
  return float(sum / std::max<std::size_t>(added.size(), 1));
}

inline Punched relief_scene(const std::vector<Eigen::Vector2f>& centers) {
  return punch(sample_height_field(80, 80, 1.f, relief), centers, 5.f, relief);
}

/// A unit sphere of 6000 points with a ball hole of radius 0.3 at the north pole; the hole's
/// boundary is every remaining point within 0.35 of the pole.
inline Punched sphere_cap_scene() {
  Punched p;
  p.cloud = sample_sphere(6000, 1.f);
  const Vec3f pole(0, 0, 1);
  punch_ball_hole(p.cloud, pole, 0.3f);
  Hole hole;
  hole.center = Vec3f(0, 0, 0.955f);
  hole.normal = Vec3f::UnitZ();
  hole.radius = 0.3f;
  for (Index i = 0; i < p.cloud.size(); ++i)
    if ((p.cloud.positions[i] - pole).norm() < 0.3f + 0.05f) hole.boundary.push_back(i);
  p.holes.holes.push_back(hole);
  return p;
}

}  // namespace scanmend::test
