#pragma once
// The virtual camera of the offscreen renderer: an orbit around a look-at point given by azimuth
// and elevation, orthographic or perspective, framed on the cloud or on a close-up ball.
//
// Conventions (docs/render.md): `up` is the world's up axis (+y by default, as most scans and
// the Stanford models are stored). The reference "front" direction is front0 = normalize(x × up)
// (+z for y-up, −y for z-up), and the camera's reference right is right0 = up × front0 (+x for
// both). At azimuth 0 and elevation 0 the camera sits on the +front0 side looking back at the
// look-at point, with +x to the right of the picture and `up` upwards. A positive azimuth moves
// the camera towards right0 (counter-clockwise seen from above); a positive elevation lifts it
// towards `up` (looking down on the model).

#include <optional>
#include <span>

#include "scanmend/core/types.h"

namespace scanmend {

enum class Projection { Orthographic, Perspective };

struct ViewOptions {
  float azimuth_deg = 30.0f;    ///< rotation about `up`, degrees
  float elevation_deg = 20.0f;  ///< above the horizon, degrees, in [−90, 90]
  Vec3f up = Vec3f(0, 1, 0);    ///< world up axis (normalized internally; must be non-zero)
  Projection projection = Projection::Orthographic;
  float fov_deg = 30.0f;  ///< perspective only: full field of view across min(width, height)
  /// Look-at point (the centre of the picture). Default: the centre of the points' bounding box.
  std::optional<Vec3f> look_at;
  /// Radius of the world ball around look_at that fills min(width, height) less the margin
  /// (a close-up of one hole). Default: frame all points of the cloud.
  std::optional<float> view_radius;
  float margin = 0.04f;  ///< fraction of min(width, height) kept free on each side
};

/// A point in screen space: pixel coordinates (x right, y down, pixel centres at +0.5), depth
/// along the viewing direction (larger is farther) and the local pixels per world unit.
struct ScreenPoint {
  float x = 0, y = 0, depth = 0;
  float pixels_per_unit = 0;
  bool in_front = true;  ///< false when behind the perspective camera's near plane
};

struct Camera {
  int width = 0, height = 0;
  Projection projection = Projection::Orthographic;
  Vec3f right = Vec3f::UnitX();     ///< picture +x in world space
  Vec3f up = Vec3f::UnitY();        ///< picture up (−y in pixels) in world space
  Vec3f forward = -Vec3f::UnitZ();  ///< viewing direction in world space
  /// Orthographic: the world point drawn at the picture centre (depth 0 there).
  /// Perspective: the eye.
  Vec3f origin = Vec3f::Zero();
  Vec3f look_at = Vec3f::Zero();  ///< the orbit centre
  float scale = 1.0f;             ///< orthographic: pixels per world unit
  float focal_px = 1.0f;          ///< perspective: focal length in pixels
  float near_depth = 1e-3f;       ///< perspective: points nearer than this are not drawn

  ScreenPoint project(const Vec3f& p) const;
  /// A world direction in camera coordinates (x right, y up, z = forward).
  Vec3f to_camera_direction(const Vec3f& d) const {
    return Vec3f(d.dot(right), d.dot(up), d.dot(forward));
  }
};

/// The camera looking at `positions` (#P by 3) with `options`, for a width × height picture.
/// Without view_radius it frames the projected extent of all points (centred on that extent, so
/// the look-at point then only sets the orbit centre). Throws PreconditionError for non-positive
/// sizes, non-finite angles, up vector or look-at point, a zero up vector or a non-positive or
/// infinite view_radius, a fov outside (0, 180).
Camera make_camera(std::span<const Vec3f> positions, const ViewOptions& options, int width,
                   int height);

}  // namespace scanmend
