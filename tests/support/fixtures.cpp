#include "support/fixtures.h"

#include <cmath>
#include <numbers>
#include <random>

namespace scanmend::test {

PointCloud sample_sphere(std::size_t n, float radius, const Vec3f& center) {
  PointCloud c;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (double(i) + 0.5) / double(n);
    const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * double(i);
    const Vec3f u(float(rxy * std::cos(phi)), float(rxy * std::sin(phi)), float(z));
    c.positions.push_back(center + radius * u);
    c.normals.push_back(u);
  }
  return c;
}

PointCloud sample_torus(int nu, int nv, float R, float r) {
  PointCloud c;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * std::numbers::pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double v = 2 * std::numbers::pi * j / nv;
      const Vec3f n(float(std::cos(v) * std::cos(u)), float(std::cos(v) * std::sin(u)),
                    float(std::sin(v)));
      const Vec3f ring(float(R * std::cos(u)), float(R * std::sin(u)), 0.f);
      c.positions.push_back(ring + r * n);
      c.normals.push_back(n);
    }
  }
  return c;
}

PointCloud sample_cylinder(int n_around, int n_along, float r, float height) {
  PointCloud c;
  for (int j = 0; j < n_along; ++j) {
    const float z = n_along > 1 ? height * float(j) / float(n_along - 1) : 0.f;
    for (int i = 0; i < n_around; ++i) {
      const double a = 2 * std::numbers::pi * i / n_around;
      const Vec3f n(float(std::cos(a)), float(std::sin(a)), 0.f);
      c.positions.push_back(Vec3f(r * n.x(), r * n.y(), z));
      c.normals.push_back(n);
    }
  }
  return c;
}

PointCloud sample_height_field(int nx, int ny, float spacing,
                               const std::function<float(float, float)>& h) {
  PointCloud c;
  const float e = spacing * 1e-2f;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const float x = spacing * float(i), y = spacing * float(j);
      c.positions.emplace_back(x, y, h(x, y));
      const float hx = (h(x + e, y) - h(x - e, y)) / (2 * e);
      const float hy = (h(x, y + e) - h(x, y - e)) / (2 * e);
      c.normals.push_back(Vec3f(-hx, -hy, 1.f).normalized());
    }
  }
  return c;
}

PointCloud punch_ball_hole(PointCloud& cloud, const Vec3f& center, float radius) {
  std::vector<Index> keep, removed;
  for (Index i = 0; i < cloud.size(); ++i)
    ((cloud.positions[i] - center).norm() < radius ? removed : keep).push_back(i);
  PointCloud hole = select_points(cloud, removed);
  cloud = select_points(cloud, keep);
  return hole;
}

void add_gaussian_noise(PointCloud& cloud, float sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, sigma);
  for (auto& p : cloud.positions)
    p += Vec3f(noise(rng), noise(rng), noise(rng));
}

void add_height_noise(PointCloud& cloud, float sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&] { return (float(rng()) + 0.5f) / 4294967296.f; };
  for (Vec3f& p : cloud.positions) {
    const float radius = std::sqrt(-2 * std::log(uniform()));
    const float angle = 2 * std::numbers::pi_v<float> * uniform();
    p.z() += sigma * radius * std::cos(angle);
  }
}

std::vector<Index> add_uniform_outliers(PointCloud& cloud, std::size_t count, float margin,
                                        std::uint32_t seed) {
  const auto box = bounding_box(cloud);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  PointCloud extra;
  for (std::size_t i = 0; i < count; ++i) {
    Vec3f p;
    for (int d = 0; d < 3; ++d)
      p[d] = box.min()[d] - margin + unit(rng) * (box.sizes()[d] + 2 * margin);
    extra.positions.push_back(p);
    if (cloud.has_normals()) extra.normals.push_back(Vec3f::UnitZ());
  }
  std::vector<Index> idx;
  for (std::size_t i = 0; i < count; ++i)
    idx.push_back(Index(cloud.size() + i));
  append_points(cloud, extra);
  return idx;
}

Vec3f depth_frame_ray(int width, int height, float pitch, float col, float row) {
  return {(col - 0.5f * float(width)) * pitch, (row - 0.5f * float(height)) * pitch, 1.0f};
}

PointCloud sample_depth_frame(int width, int height, float pitch,
                              const std::function<float(int, int)>& depth,
                              const std::function<bool(int, int)>& keep) {
  PointCloud c;
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col)
      if (keep(col, row))
        c.positions.push_back(depth(col, row) *
                              depth_frame_ray(width, height, pitch, float(col), float(row)));
  return c;
}

}  // namespace scanmend::test
