#pragma once
// Offscreen software point-splat renderer (no GPU, no display): the pictures of the benchmark
// report and of `scanmend render`. Each point is drawn as its tangent disc projected to the
// screen, blended with its neighbours on the visible surface (two-pass surface splatting:
// visibility, then weighted accumulation within a depth tolerance), lit by a two-sided Lambert
// key light plus ambient, in the scan's own colours; gaps between splats are closed by an
// adaptive radius and a screen-space gap filler. Hole rims and other point sets can be
// highlighted on top. The output does not depend on the thread count. docs/render.md has the
// conventions and measurements.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/render/camera.h"
#include "scanmend/render/image.h"

namespace scanmend {

/// A set of points drawn on top of the surface as flat discs of one colour, e.g. the rim of a
/// detected hole.
struct Highlight {
  std::vector<Index> indices;             ///< points of the cloud (each < #P)
  Vec3f color = Vec3f(0.9f, 0.1f, 0.1f);  ///< RGB in [0, 1]
  /// Disc radius: radius_scale × the point's splat radius, clamped to [min, max] output pixels,
  /// so that rims stay visible over sub-pixel splats and stay thin lines in close-ups.
  float radius_scale = 0.75f;
  float min_radius_px = 2.0f;
  float max_radius_px = 5.0f;
  /// false: a point is drawn only when its centre is not hidden behind the surface (rims on the
  /// far side stay hidden); true: drawn whatever is in front.
  bool on_top = false;
};

struct RenderOptions {
  int width = 1024;  ///< picture size in pixels
  int height = 768;
  ViewOptions view;  ///< camera orbit, projection and framing (scanmend/render/camera.h)

  /// Splat radius in pixels; 0: automatic, splat_scale × the cloud's spacing projected to the
  /// screen, so that the surface looks closed at any zoom.
  float point_radius_px = 0.0f;
  float splat_scale = 1.2f;  ///< automatic radius in units of the spacing
  /// Automatic radius only: splats of half a pixel or more grow (up to 3×) where the cloud is
  /// locally sparser than its median spacing (16-neighbour density of each point), so that unevenly
  /// sampled scans look closed too. Costs a kd-tree over the cloud and a query per drawn point;
  /// skipped when more than 300k points would need it (the gap filler then does the work).
  bool adaptive_radius = true;
  /// Fills pixels between splats that show background or a surface behind while nearer surface
  /// encloses them within 1.5 splat radii a side (screen-space, cost independent of #P); real
  /// holes wider than about 3.6 spacings stay open.
  bool fill_gaps = true;
  /// Sampling spacing of the cloud (world units, 1 / sqrt(points per unit area)); default:
  /// estimated from the 16 nearest neighbours of a random sample of points.
  std::optional<float> point_spacing;
  /// Splats farther than this (in spacings) behind the nearest surface at a pixel are hidden;
  /// those within it are blended.
  float depth_tolerance = 1.0f;

  Vec3f background = Vec3f(1, 1, 1);              ///< RGB in [0, 1]
  Vec3f base_color = Vec3f(0.78f, 0.76f, 0.72f);  ///< clay, for clouds without colours
  bool use_colors = true;                         ///< use cloud.colors when present
  /// Empty, or #P RGB colours in [0, 1] used instead of cloud.colors (e.g. new points tinted).
  std::span<const Vec3f> colors;

  /// Lambert shading from the normals: cloud.normals (oriented or not: lighting is two-sided;
  /// ignored when mostly zero), else the triangles' area-weighted normals, else the blended
  /// depth image's screen-space gradient (a fallback: faint terracing). false: flat colours.
  bool shading = true;
  /// false: shade from the depth image even when the cloud has normals or triangles, so that
  /// clouds with and without normals (a scan and its repair) are drawn alike.
  bool use_normals = true;
  float ambient = 0.3f;  ///< shade = ambient + (1 − ambient) × max(0, n · light)
  /// Key light direction in camera coordinates (x right, y up, z away from the viewer):
  /// from the upper left, in front.
  Vec3f light_direction = Vec3f(-0.4f, 0.55f, -1.0f);

  std::vector<Highlight> highlights;  ///< drawn in order over the shaded surface

  /// Renders at supersampling × the size and averages down (anti-aliased silhouettes);
  /// costs supersampling² the time.
  int supersampling = 1;
};

struct RenderResult {
  Image image;
  Camera camera;                   ///< at the output size (project hole centres for labels)
  float point_spacing = 0;         ///< used, world units
  float point_radius_px = 0;       ///< splat radius used at the output size (orthographic)
  std::size_t points_drawn = 0;    ///< points inside the picture
  std::size_t adapted_points = 0;  ///< points whose local spacing was measured (adaptive_radius)
  std::size_t filled_pixels = 0;   ///< gaps filled (fill_gaps), at the supersampled size
  /// The normals were found consistently oriented (< 10 % of sampled neighbour pairs disagree),
  /// so back-facing splats were mirrored to the viewer instead of negated (docs/render.md).
  bool normals_oriented = false;
  std::size_t covered_pixels = 0;  ///< output pixels showing the surface
  double seconds = 0;              ///< wall time of the call
};

/// Renders `cloud` (#P points with optional normals and colours) with `options`.
/// Throws PreconditionError when the sizes are not positive, a per-point array or highlight
/// index does not match the cloud, or the options are out of range.
RenderResult render_points(const PointCloud& cloud, const RenderOptions& options = {});

/// The sampling spacing render_points estimates (1 / sqrt of the points per unit area, from the
/// 16-nearest-neighbour radius of up to 4096 random points of a random subsample of at most
/// 100k points). Deterministic. 0 for fewer than 2 distinct points.
float estimate_point_spacing(std::span<const Vec3f> positions);

}  // namespace scanmend
