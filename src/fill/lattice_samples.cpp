// A depth frame's new points on its pixel lattice (docs/fill.md, "Session 8: depth frames").
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fill_internal.h"

namespace scanmend::fill_detail {
namespace {

// A pixel is filled when one of the hole's new points lies within this many pixels of its
// centre in the image (it lies inside the fill, not beyond its edge).
constexpr float kReach = 1.0f;

}  // namespace

void resample_on_lattice(const RangeImage& image, std::vector<char>& claimed, HoleOutput& out) {
  const std::size_t n = out.positions.size();
  if (n == 0) return;
  const bool colors = out.colors.size() == n;
  const std::int64_t w = image.width, h = image.height;
  // Each new point's image coordinates, and the points bucketed by their nearest pixel.
  std::vector<Eigen::Vector2f> at(n);
  std::vector<std::pair<std::int64_t, std::size_t>> bucket;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& p = out.positions[i];
    if (!(p.z() > 0)) continue;
    at[i] = image.pixel_of(p);
    const std::int64_t c = std::lround(at[i].x()), r = std::lround(at[i].y());
    if (c >= 0 && r >= 0 && c < w && r < h) bucket.emplace_back(r * w + c, i);
  }
  std::sort(bucket.begin(), bucket.end());
  // Candidate pixels: those the new points fall in and their 4-neighbours, empty in the input
  // (nothing is stacked on an input point) and not taken by an earlier hole.
  std::vector<std::int64_t> pixels;
  for (const auto& [key, i] : bucket) {
    const std::int64_t r = key / w, c = key % w;
    const std::int64_t nb[5][2] = {{c, r}, {c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
    for (const auto& q : nb)
      if (q[0] >= 0 && q[1] >= 0 && q[0] < w && q[1] < h) pixels.push_back(q[1] * w + q[0]);
  }
  std::sort(pixels.begin(), pixels.end());
  pixels.erase(std::unique(pixels.begin(), pixels.end()), pixels.end());

  HoleOutput lattice;
  for (const std::int64_t key : pixels) {
    if (image.pixels[std::size_t(key)] != kNoPixelPoint || claimed[std::size_t(key)]) continue;
    const std::int64_t r = key / w, c = key % w;
    const Eigen::Vector2f centre{float(c), float(r)};
    // The new point nearest the pixel's centre in the image (the buckets of the pixels at
    // most one away hold every point within a pixel of it).
    std::size_t best = n;
    float best_d = kReach;
    for (std::int64_t y = std::max<std::int64_t>(r - 1, 0); y <= std::min(r + 1, h - 1); ++y) {
      const auto lo = std::lower_bound(
          bucket.begin(), bucket.end(),
          std::make_pair(y * w + std::max<std::int64_t>(c - 1, 0), std::size_t(0)));
      for (auto it = lo; it != bucket.end() && it->first <= y * w + std::min(c + 1, w - 1); ++it) {
        const float d = (at[it->second] - centre).norm();
        if (d <= best_d) best_d = d, best = it->second;
      }
    }
    if (best == n) continue;  // beyond the fill's edge
    // The fill's surface along the pixel's ray: the tangent plane of that point, whose normal
    // and colour the pixel takes (an average of several smoothed the copied relief, detail
    // 0.40 → 0.21 on the Kinect case, and blurred its colour); straight along z where the ray
    // grazes the plane.
    const Vec3f& p = out.positions[best];
    const Vec3f& normal = out.normals[best];
    const Vec3f ray = image.ray(float(c), float(r));
    const float along = normal.dot(ray);
    const float t = std::abs(along) > 0.1f * ray.norm() ? normal.dot(p) / along : p.z();
    if (!(t > 0)) continue;
    claimed[std::size_t(key)] = 1;
    lattice.positions.push_back(t * ray);
    lattice.normals.push_back(normal);
    if (colors) lattice.colors.push_back(out.colors[best]);
  }
  out.positions = std::move(lattice.positions);
  out.normals = std::move(lattice.normals);
  if (colors) out.colors = std::move(lattice.colors);
  out.report.points_added = out.positions.size();
  out.report.on_lattice = true;
}

}  // namespace scanmend::fill_detail
