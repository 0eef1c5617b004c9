// A depth camera's quantised depths (docs/fill.md, "Session 11: a depth frame's depth levels").
// Structured-light and RGB-D sensors store depth as integers (millimetres, disparity steps), so
// a frame's points lie on a few hundred depth levels; seen obliquely, a smooth surface becomes a
// staircase whose risers are the frame's "detail" at the spacing scale.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "fill_internal.h"

namespace scanmend::fill_detail {
namespace {

// A frame is quantised when its points share their depths: at least this many per distinct
// value on average (the Kinect frame: 241 407 points on 508 depths; a frame with continuous
// depths has about one point per value).
constexpr std::size_t kMinPointsPerLevel = 16;

/// The levels lo ≤ z < hi around z, or nothing outside their range.
std::optional<std::pair<float, float>> levels_around(std::span<const float> levels, float z) {
  const auto hi = std::upper_bound(levels.begin(), levels.end(), z);
  if (hi == levels.begin() || hi == levels.end()) return std::nullopt;
  return std::make_pair(*(hi - 1), *hi);
}

}  // namespace

std::vector<float> depth_levels(std::span<const Vec3f> pts) {
  std::vector<float> z;
  z.reserve(pts.size());
  for (const Vec3f& p : pts)
    z.push_back(p.z());
  std::sort(z.begin(), z.end());
  z.erase(std::unique(z.begin(), z.end()), z.end());
  if (z.size() < 2 || z.size() * kMinPointsPerLevel > pts.size()) return {};
  return z;
}

float level_step(std::span<const float> levels, float z) {
  const auto around = levels_around(levels, z);
  return around ? around->second - around->first : std::numeric_limits<float>::infinity();
}

float snap_to_level(std::span<const float> levels, float z, float max_step) {
  const auto around = levels_around(levels, z);
  // Levels farther apart are a depth range the frame does not show, not one step.
  if (!around || around->second - around->first > max_step) return z;
  const auto [lo, up] = *around;
  return z - lo <= up - z ? lo : up;
}

float median_level_step(std::span<const float> levels, std::span<const Vec3f> pts) {
  std::vector<float> steps;
  steps.reserve(pts.size());
  for (const Vec3f& p : pts) {
    const float step = level_step(levels, p.z());
    if (std::isfinite(step)) steps.push_back(step);
  }
  return steps.empty() ? 0.f : median(std::move(steps));
}

void snap_to_depth_levels(std::span<const float> levels, float max_step, HoleOutput& out) {
  for (Vec3f& p : out.positions) {
    if (!(p.z() > 0)) continue;
    // Along the point's ray from the camera: a point on a pixel's ray stays on it.
    p *= snap_to_level(levels, p.z(), max_step) / p.z();
  }
}

}  // namespace scanmend::fill_detail
