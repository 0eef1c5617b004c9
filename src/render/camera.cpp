#include "scanmend/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"

namespace scanmend {
namespace {

float radians(float degrees) {
  return degrees * float(std::numbers::pi / 180.0);
}

}  // namespace

ScreenPoint Camera::project(const Vec3f& p) const {
  const Vec3f d = p - origin;
  const float cx = d.dot(right), cy = d.dot(up), cz = d.dot(forward);
  ScreenPoint s;
  s.depth = cz;
  if (projection == Projection::Orthographic) {
    s.pixels_per_unit = scale;
  } else {
    s.in_front = cz > near_depth;
    s.pixels_per_unit = s.in_front ? focal_px / cz : 0.0f;
  }
  s.x = 0.5f * float(width) + s.pixels_per_unit * cx;
  s.y = 0.5f * float(height) - s.pixels_per_unit * cy;
  return s;
}

Camera make_camera(std::span<const Vec3f> positions, const ViewOptions& options, int width,
                   int height) {
  SCANMEND_CHECK(width > 0 && height > 0, "picture size must be positive");
  // A NaN angle or axis would reach the splatting as NaN pixel coordinates.
  SCANMEND_CHECK(std::isfinite(options.azimuth_deg) && std::isfinite(options.elevation_deg),
                 "view angles must be finite");
  SCANMEND_CHECK(options.up.allFinite() && (!options.look_at || options.look_at->allFinite()),
                 "up vector and look-at point must be finite");
  SCANMEND_CHECK(options.up.norm() > 0, "up vector must not be zero");
  SCANMEND_CHECK(
      !options.view_radius || (*options.view_radius > 0 && std::isfinite(*options.view_radius)),
      "view_radius must be > 0 and finite");
  SCANMEND_CHECK(options.fov_deg > 0 && options.fov_deg < 180, "fov_deg must be in (0, 180)");
  SCANMEND_CHECK(options.margin >= 0 && options.margin < 0.5f, "margin must be in [0, 0.5)");

  const Vec3f up = options.up.normalized();
  const Vec3f ref = std::abs(up.x()) < 0.9f ? Vec3f::UnitX() : Vec3f::UnitY();
  const Vec3f front0 = ref.cross(up).normalized();
  const Vec3f right0 = up.cross(front0);
  const float az = radians(options.azimuth_deg);
  const float el = radians(std::clamp(options.elevation_deg, -90.0f, 90.0f));
  // Direction from the look-at point to the eye, and the picture's right, which stays horizontal
  // (taken from the azimuth alone, so that looking straight down is well defined).
  const Vec3f horizontal = std::cos(az) * front0 + std::sin(az) * right0;
  const Vec3f to_eye = std::cos(el) * horizontal + std::sin(el) * up;

  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.projection = options.projection;
  cam.forward = -to_eye.normalized();
  cam.right = (std::cos(az) * right0 - std::sin(az) * front0).normalized();
  cam.up = cam.right.cross(cam.forward).normalized();

  Eigen::AlignedBox3f box;
  for (const Vec3f& p : positions)
    if (is_usable_position(p)) box.extend(p);
  const Vec3f center = box.isEmpty() ? Vec3f(Vec3f::Zero()) : Vec3f(box.center());
  const Vec3f look_at = options.look_at.value_or(center);
  cam.look_at = look_at;
  const float half_px = 0.5f * float(std::min(width, height)) * (1.0f - 2.0f * options.margin);

  if (options.projection == Projection::Perspective) {
    // The ball (view_radius, or the bounding sphere of the box) just fits the field of view.
    float radius = options.view_radius.value_or(0.0f);
    if (!options.view_radius) {
      for (const Vec3f& p : positions)
        if (is_usable_position(p)) radius = std::max(radius, (p - look_at).norm());
      if (radius <= 0) radius = 1.0f;
    }
    const float half_fov = 0.5f * radians(options.fov_deg);
    cam.focal_px = half_px / std::tan(half_fov);
    const float distance = radius / std::sin(half_fov);
    cam.origin = look_at - distance * cam.forward;
    cam.near_depth = 1e-3f * distance;
    return cam;
  }

  if (options.view_radius) {
    cam.origin = look_at;
    cam.scale = half_px / *options.view_radius;
    return cam;
  }
  // Frame the projected extent of the points; its centre becomes the picture centre.
  float lo_x = std::numeric_limits<float>::max(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (const Vec3f& p : positions) {
    if (!is_usable_position(p)) continue;
    const Vec3f d = p - look_at;
    const float x = d.dot(cam.right), y = d.dot(cam.up);
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  if (lo_x > hi_x) lo_x = hi_x = lo_y = hi_y = 0;  // no finite point
  cam.origin = look_at + 0.5f * (lo_x + hi_x) * cam.right + 0.5f * (lo_y + hi_y) * cam.up;
  const float avail_w = float(width) * (1.0f - 2.0f * options.margin);
  const float avail_h = float(height) * (1.0f - 2.0f * options.margin);
  const float ext_w = hi_x - lo_x, ext_h = hi_y - lo_y;
  float scale = std::numeric_limits<float>::max();
  if (ext_w > 0) scale = std::min(scale, avail_w / ext_w);
  if (ext_h > 0) scale = std::min(scale, avail_h / ext_h);
  cam.scale = scale == std::numeric_limits<float>::max() ? 1.0f : scale;
  return cam;
}

}  // namespace scanmend
