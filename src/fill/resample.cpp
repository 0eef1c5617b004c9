#include "scanmend/fill/resample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace scanmend {
namespace {

constexpr float kTwoPi = 2.f * std::numbers::pi_v<float>;

float angle_of(float x, float y) {
  const float a = std::atan2(y, x);
  return a < 0 ? a + kTwoPi : a;
}

}  // namespace

RimOutline::RimOutline(std::span<const Eigen::Vector2f> rim_xy, float fallback_radius,
                       int sectors) {
  const int n = std::max(sectors, 4);
  const float inf = std::numeric_limits<float>::infinity();
  radius_.assign(n, inf);
  for (const Eigen::Vector2f& p : rim_xy) {
    const float r = p.norm();
    if (!(r > 0)) continue;
    const int s = std::min(n - 1, int(angle_of(p.x(), p.y()) / kTwoPi * n));
    radius_[s] = std::min(radius_[s], r);
  }
  // Empty sectors (gaps in a sparse rim): interpolate around the circle between the nearest
  // filled sectors on either side.
  std::vector<float> filled = radius_;
  bool any = false;
  for (float r : radius_)
    any = any || r < inf;
  for (int s = 0; s < n; ++s) {
    if (!any) {
      filled[s] = fallback_radius;
      continue;
    }
    if (radius_[s] < inf) continue;
    int a = 1, b = 1;
    while (radius_[((s - a) % n + n) % n] == inf)
      ++a;
    while (radius_[(s + b) % n] == inf)
      ++b;
    const float ra = radius_[((s - a) % n + n) % n], rb = radius_[(s + b) % n];
    filled[s] = (ra * b + rb * a) / float(a + b);
  }
  radius_ = std::move(filled);
}

float RimOutline::radius(float x, float y) const {
  const int n = int(radius_.size());
  const float t = angle_of(x, y) / kTwoPi * n - 0.5f;  // sector centres at s + 0.5
  const float f = std::floor(t);
  const int s0 = ((int(f) % n) + n) % n, s1 = (s0 + 1) % n;
  const float w = t - f;
  return radius_[s0] * (1 - w) + radius_[s1] * w;
}

float RimOutline::max_radius() const {
  return *std::max_element(radius_.begin(), radius_.end());
}

std::vector<Eigen::Vector2f> hex_samples(const RimOutline& outline, float spacing, float margin) {
  std::vector<Eigen::Vector2f> out;
  if (!(spacing > 0)) return out;
  const float row = spacing * std::sqrt(3.f) / 2;
  const float extent = outline.max_radius() + margin;
  const int rows = int(std::ceil(extent / row)), cols = int(std::ceil(extent / spacing)) + 1;
  for (int j = -rows; j <= rows; ++j) {
    const float y = j * row, shift = (j & 1) ? 0.5f * spacing : 0.f;
    for (int i = -cols; i <= cols; ++i) {
      const float x = i * spacing + shift;
      const float r = std::hypot(x, y);
      if (r < outline.radius(x, y) + margin) out.emplace_back(x, y);
    }
  }
  return out;
}

}  // namespace scanmend
