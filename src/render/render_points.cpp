#include "scanmend/render/render_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "cloud_sample.h"
#include "scanmend/core/error.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

// Per-pixel accumulation of the blending pass. After resolving, (r, g, b) hold the final colour.
struct Accum {
  float w = 0, r = 0, g = 0, b = 0, nx = 0, ny = 0, nz = 0;
};

// Work is split into bands of rows; a band's pixels are written by one thread only and its
// splats are visited in point order, so the image does not depend on the thread count.
constexpr int kBandRows = 16;
// Points are binned in a fixed number of chunks (not one per thread) for the same reason.
constexpr std::ptrdiff_t kChunks = 64;
// Shallowest |n_z| used for tangent-plane depth: caps the slope of splats seen edge-on.
constexpr float kMinFacing = 0.3f;
// Smallest splat radius: a disc of this radius always covers its own pixel's centre.
constexpr float kMinRadiusPx = 0.75f;
// Adaptive splats grow at most this much over the median spacing (outliers stay small).
constexpr float kMaxGrowth = 3.0f;
constexpr std::size_t kLocalNeighbours = 16;
// Above this many points the local spacings cost more than the picture (about 3 µs each).
constexpr std::size_t kMaxAdaptive = 300'000;
// Longest gap, in pixels, that fill_gaps bridges on each side.
constexpr int kMaxGapReach = 10;
// Normals count as consistently oriented when fewer neighbour pairs than this disagree in sign.
constexpr double kMaxFlippedFraction = 0.1;

// A point projected to the screen: centre (pixels), depth, radius (pixels; 0 = not drawn), the
// depth slopes of its tangent plane (world units per pixel) and the same slopes in pixels per
// pixel, which shape the disc into the ellipse its tangent disc projects to.
struct Splat {
  float x, y, z, r, slope_x = 0, slope_y = 0, tilt_x = 0, tilt_y = 0;

  // (Distance / radius)² of the tangent-disc point seen at pixel offset (dx, dy); the disc of
  // kMinRadiusPx is kept too, so that a point seen edge-on still covers its own pixel.
  float coverage(float dx, float dy, float inv_r2) const {
    const float d2 = dx * dx + dy * dy;
    const float lift = tilt_x * dx + tilt_y * dy;
    return std::min((d2 + lift * lift) * inv_r2, d2 * (1.0f / (kMinRadiusPx * kMinRadiusPx)));
  }
};

// True when most normals are usable (finite, not zero): a file whose normals are mostly zeros
// (a writer that fills the attribute it lacks) is shaded from depth instead, not flat.
bool usable_normals(const std::vector<Vec3f>& normals) {
  std::size_t good = 0;
  for (const Vec3f& m : normals)
    good += m.allFinite() && m.squaredNorm() > 0.25f;
  return !normals.empty() && 2 * good >= normals.size();
}

// Area-weighted vertex normals of the triangles (zero for points on no triangle), for meshes
// read without normals. Orientation does not matter: lighting is two-sided.
std::vector<Vec3f> triangle_normals(const PointCloud& cloud) {
  std::vector<Vec3f> normals(cloud.size(), Vec3f::Zero());
  for (const auto& t : cloud.triangles) {
    const Vec3f& a = cloud.positions[t[0]];
    const Vec3f n = (cloud.positions[t[1]] - a).cross(cloud.positions[t[2]] - a);
    for (Index v : t)
      normals[v] += n;
  }
  for (Vec3f& n : normals) {
    const float len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

// Pixel rectangle [x0, x1] × [y0, y1] whose centres a disc may cover, clipped to the rows
// [row0, row1) and the width.
struct PixelRange {
  int x0, x1, y0, y1;
};
// A float clamped to [lo, hi] before it becomes an int: a point next to the camera plane
// projects millions of pixels away, where the cast itself would be undefined.
int clamped_int(float v, int lo, int hi) {
  return int(std::clamp(v, float(lo), float(hi)));
}

PixelRange disc_pixels(const Splat& s, int width, int row0, int row1) {
  return {clamped_int(std::ceil(s.x - s.r - 0.5f), 0, width),
          clamped_int(std::floor(s.x + s.r - 0.5f), -1, width - 1),
          clamped_int(std::ceil(s.y - s.r - 0.5f), row0, row1),
          clamped_int(std::floor(s.y + s.r - 0.5f), row0 - 1, row1 - 1)};
}

int band_of(float y, int bands) {
  return clamped_int(std::floor(y / float(kBandRows)), 0, bands - 1);
}

// Bins splats with r > 0 by the bands their discs touch. Returns, per band, the start of its
// list in `items` (size bands + 1); items hold splat indices in increasing order per band.
std::vector<std::size_t> bin_splats(const std::vector<Splat>& splats, int bands,
                                    std::vector<Index>& items) {
  const std::size_t n = splats.size();
  std::vector<std::size_t> counts(std::size_t(kChunks) * bands, 0);
  auto chunk_begin = [&](std::ptrdiff_t c) { return std::size_t(c) * n / std::size_t(kChunks); };
  // Calls visit(i, b) for every band b that splat i of chunk c touches, in increasing i.
  auto for_each_band = [&](std::ptrdiff_t c, auto&& visit) {
    for (std::size_t i = chunk_begin(c); i < chunk_begin(c + 1); ++i) {
      const Splat& s = splats[i];
      if (s.r <= 0) continue;
      for (int b = band_of(s.y - s.r, bands); b <= band_of(s.y + s.r, bands); ++b)
        visit(i, b);
    }
  };
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < kChunks; ++c) {
    std::size_t* row = &counts[std::size_t(c) * bands];
    for_each_band(c, [&](std::size_t, int b) { ++row[b]; });
  }
  std::vector<std::size_t> band_start(std::size_t(bands) + 1, 0);
  std::vector<std::size_t> cursor(counts.size());
  std::size_t total = 0;
  for (int b = 0; b < bands; ++b) {
    band_start[b] = total;
    for (std::ptrdiff_t c = 0; c < kChunks; ++c) {
      cursor[std::size_t(c) * bands + b] = total;
      total += counts[std::size_t(c) * bands + b];
    }
  }
  band_start[bands] = total;
  items.resize(total);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < kChunks; ++c) {
    std::size_t* next = &cursor[std::size_t(c) * bands];
    for_each_band(c, [&](std::size_t i, int b) { items[next[b]++] = Index(i); });
  }
  return band_start;
}

// Blending weight over the disc, q = (distance / radius)²: smooth, and never zero inside so that
// a lone splat still shows.
float splat_weight(float q) {
  return 0.95f * (1 - q) * (1 - q) + 0.05f;
}

// The surface normal facing the viewer (camera coordinates) from the blended depth image, by
// one-sided differences taken on the side with the smaller step, so that depth jumps at
// silhouettes do not tilt the normals of the surface in front. The differences span `step`
// pixels (about a splat radius) to average out the ripple of blended flat discs.
Vec3f normal_from_depth(const std::vector<Accum>& acc, const Camera& cam, int x, int y, int step) {
  const int w = cam.width, h = cam.height;
  auto depth = [&](int px, int py) { return acc[std::size_t(py) * w + px].nx; };
  auto covered = [&](int px, int py) {
    return px >= 0 && py >= 0 && px < w && py < h && acc[std::size_t(py) * w + px].w > 0;
  };
  const float d = depth(x, y);
  auto gradient = [&](int dx, int dy) {
    const bool back = covered(x - dx, y - dy), ahead = covered(x + dx, y + dy);
    const float g_back = back ? d - depth(x - dx, y - dy) : 0.0f;
    const float g_ahead = ahead ? depth(x + dx, y + dy) - d : 0.0f;
    if (back && ahead) return std::abs(g_back) < std::abs(g_ahead) ? g_back : g_ahead;
    return back ? g_back : g_ahead;
  };
  const float ppu = cam.projection == Projection::Orthographic
                        ? cam.scale
                        : cam.focal_px / std::max(d, cam.near_depth);
  // Z(X, Y) with X = px / ppu, Y = −py / ppu; the viewer-facing normal is (Z_X, Z_Y, −1).
  const float per_px = ppu / float(step);
  const Vec3f n(gradient(step, 0) * per_px, -gradient(0, step) * per_px, -1.0f);
  return n.normalized();
}

// Screen-space gap filling (after Grossman and Dally's point-sample rendering): a pixel that
// shows background, or a surface farther than `tolerance` behind, while nearer surface lies
// within `reach` pixels on both sides in at least 3 of 4 directions (horizontal, vertical, both
// diagonals) is a gap between splats; it takes the average of those nearer pixels. Silhouettes
// are left alone: outside them surface lies on one side only. Reads the input buffers, writes
// copies, so the result does not depend on the order of pixels. Returns the pixels filled.
std::size_t fill_gaps(std::vector<float>& zbuf, std::vector<Accum>& acc, int width, int height,
                      int reach, float tolerance) {
  const std::vector<float> z_in = zbuf;
  const std::vector<Accum> acc_in = acc;
  constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  std::size_t filled = 0;
#pragma omp parallel for schedule(static) reduction(+ : filled)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      const float limit = z_in[p] - tolerance;  // inf for background
      int enclosed = 0;
      Accum sum;
      float z_sum = 0, w_sum = 0;
      for (int d = 0; d < 4; ++d) {
        std::size_t found[2];
        int steps[2];
        bool both = true;
        for (int side = 0; side < 2 && both; ++side) {
          const int sx = side ? -kDirs[d][0] : kDirs[d][0], sy = side ? -kDirs[d][1] : kDirs[d][1];
          both = false;
          for (int step = 1; step <= reach; ++step) {
            const int qx = x + step * sx, qy = y + step * sy;
            if (qx < 0 || qy < 0 || qx >= width || qy >= height) break;
            const std::size_t q = std::size_t(qy) * width + qx;
            if (z_in[q] < limit) {
              found[side] = q, steps[side] = step, both = true;
              break;
            }
          }
        }
        if (!both) continue;
        ++enclosed;
        for (int side = 0; side < 2; ++side) {
          const Accum& a = acc_in[found[side]];
          const float w = 1.0f / (float(steps[side]) * a.w);
          sum.r += w * a.r, sum.g += w * a.g, sum.b += w * a.b;
          sum.nx += w * a.nx, sum.ny += w * a.ny, sum.nz += w * a.nz;
          z_sum += z_in[found[side]] / float(steps[side]);
          w_sum += 1.0f / float(steps[side]);
        }
      }
      if (enclosed < 3) continue;
      const float inv = 1.0f / w_sum;
      acc[p] = {1.0f,         sum.r * inv,  sum.g * inv, sum.b * inv,
                sum.nx * inv, sum.ny * inv, sum.nz * inv};
      zbuf[p] = z_sum * inv;
      ++filled;
    }
  }
  return filled;
}

void check_options(const PointCloud& cloud, const RenderOptions& o) {
  const std::size_t n = cloud.size();
  SCANMEND_CHECK(o.width > 0 && o.height > 0, "render size must be positive");
  SCANMEND_CHECK(o.supersampling >= 1 && o.supersampling <= 8, "supersampling must be in [1, 8]");
  SCANMEND_CHECK(
      std::size_t(o.width) * o.height * o.supersampling * o.supersampling <= (std::size_t(1) << 28),
      "render size is too large");
  SCANMEND_CHECK(cloud.normals.empty() || cloud.normals.size() == n,
                 "cloud.normals must be empty or hold one normal per point");
  SCANMEND_CHECK(cloud.colors.empty() || cloud.colors.size() == n,
                 "cloud.colors must be empty or hold one colour per point");
  SCANMEND_CHECK(o.colors.empty() || o.colors.size() == n,
                 "options.colors must be empty or hold one colour per point");
  SCANMEND_CHECK(o.point_radius_px >= 0, "point_radius_px must be >= 0");
  SCANMEND_CHECK(o.splat_scale > 0, "splat_scale must be > 0");
  SCANMEND_CHECK(!o.point_spacing || *o.point_spacing > 0, "point_spacing must be > 0");
  SCANMEND_CHECK(o.depth_tolerance >= 0, "depth_tolerance must be >= 0");
  SCANMEND_CHECK(o.ambient >= 0 && o.ambient <= 1, "ambient must be in [0, 1]");
  SCANMEND_CHECK(o.light_direction.norm() > 0, "light_direction must not be zero");
  for (const Highlight& h : o.highlights) {
    SCANMEND_CHECK(h.radius_scale > 0 && h.min_radius_px >= 0 && h.max_radius_px > 0 &&
                       h.min_radius_px <= h.max_radius_px,
                   "highlight radii must be > 0 with min_radius_px <= max_radius_px");
    for (Index i : h.indices)
      SCANMEND_CHECK(i < n, "highlight index out of range");
  }
}

}  // namespace

RenderResult render_points(const PointCloud& cloud, const RenderOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  check_options(cloud, o);
  const int ss = o.supersampling;
  const int width = o.width * ss, height = o.height * ss;
  const std::size_t n = cloud.size();

  RenderResult result;
  const Camera cam = make_camera(cloud.positions, o.view, width, height);

  std::vector<Vec3f> mesh_normals;
  const bool own_normals = o.use_normals && cloud.has_normals() && usable_normals(cloud.normals);
  if (o.use_normals && !own_normals && !cloud.triangles.empty())
    mesh_normals = triangle_normals(cloud);
  const Vec3f* normals = own_normals             ? cloud.normals.data()
                         : !mesh_normals.empty() ? mesh_normals.data()
                                                 : nullptr;
  const bool has_normals = normals != nullptr;
  render_detail::CloudSample sample;
  if (!o.point_spacing || has_normals)
    sample = render_detail::sample_cloud(cloud.positions, has_normals
                                                              ? std::span<const Vec3f>(normals, n)
                                                              : std::span<const Vec3f>());
  const float spacing = o.point_spacing ? *o.point_spacing : sample.spacing;
  result.point_spacing = spacing;
  // Two-sided lighting turns back-facing normals to the viewer. Negating them is right for
  // unoriented normals (a flipped sign is noise); for consistently oriented ones the back-facing
  // splats are those just past a silhouette, and mirroring keeps their tangential direction,
  // which negation would turn towards the light (a bright fringe along every outline).
  const bool mirror_back_faces = has_normals && sample.flipped_fraction < kMaxFlippedFraction;
  result.normals_oriented = mirror_back_faces;
  // Without a usable spacing (a single point) splats get one pixel of radius.
  const float fixed_px = o.point_radius_px > 0 ? o.point_radius_px * float(ss)
                         : spacing > 0         ? 0.0f
                                               : float(ss);
  const float world_radius = o.splat_scale * spacing;
  const float tolerance =
      spacing > 0 ? o.depth_tolerance * spacing : std::numeric_limits<float>::infinity();
  const Vec3f light = o.light_direction.normalized();
  const Vec3f* colors = !o.colors.empty()                    ? o.colors.data()
                        : o.use_colors && cloud.has_colors() ? cloud.colors.data()
                                                             : nullptr;

  // 1. Project: one splat per point; culled points get radius 0.
  std::vector<Splat> splats(n);
  std::vector<std::uint8_t> adapt(n, 0);
  std::size_t adapting = 0, nonfinite = 0;
  const bool adaptive = o.adaptive_radius && fixed_px == 0;
#pragma omp parallel for schedule(static) reduction(+ : adapting, nonfinite)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const ScreenPoint p = cam.project(cloud.positions[i]);
    Splat s{p.x, p.y, p.depth, 0};
    if (!is_usable_position(cloud.positions[i])) {
      ++nonfinite;
      splats[i] = s;
      continue;
    }
    if (!p.in_front) {
      splats[i] = s;
      continue;
    }
    s.r = fixed_px > 0 ? fixed_px : world_radius * p.pixels_per_unit;
    // Splats under half a pixel close the surface anyway; larger ones may grow where the
    // cloud is sparser than its median (and may then reach into the picture).
    if (adaptive && s.r >= 0.5f) {
      const float reach = kMaxGrowth * s.r;
      if (s.x + reach >= 0 && s.x - reach <= float(width) && s.y + reach >= 0 &&
          s.y - reach <= float(height)) {
        adapt[i] = 1;
        ++adapting;
      }
    }
    if (normals) {
      // Depth across the disc follows the tangent plane, so that overlapping splats of one
      // surface meet where the surfaces cross instead of at their centres.
      Vec3f nc = cam.to_camera_direction(normals[i]);
      if (nc.z() > 0) nc = -nc;
      const float nz = std::min(nc.z(), -kMinFacing);
      s.tilt_x = -nc.x() / nz;
      s.tilt_y = nc.y() / nz;
      s.slope_x = s.tilt_x / p.pixels_per_unit;
      s.slope_y = s.tilt_y / p.pixels_per_unit;
    }
    splats[i] = s;
  }
  // Gap filling alone keeps huge clouds fast; a kd-tree needs usable points (is_usable_position).
  if (adapting > kMaxAdaptive || nonfinite > 0) adapting = 0;
  if (adapting > 0) {
    // The local spacing, from the 16 nearest neighbours as in estimate_point_spacing, grows the
    // splats of sparse regions (never shrinks them: the median spacing already closes the rest).
    const KdTree tree(cloud.positions);
    const std::size_t k = std::min<std::size_t>(kLocalNeighbours + 1, n);
    const float to_spacing = std::sqrt(std::numbers::pi_v<float> / float(k - 1));
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      if (!adapt[i]) continue;
      Index idx[kLocalNeighbours + 1];
      float d2[kLocalNeighbours + 1];
      const std::size_t found = tree.knn(cloud.positions[i], k, idx, d2);
      const float local = found > 1 ? std::sqrt(d2[found - 1]) * to_spacing : spacing;
      splats[i].r *= std::clamp(local / spacing, 1.0f, kMaxGrowth);
    }
  }
  // Caps the cost of points right in front of a perspective camera.
  const float max_radius = 0.25f * float(std::max(width, height));
  std::size_t drawn = 0;
#pragma omp parallel for schedule(static) reduction(+ : drawn)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    Splat& s = splats[i];
    if (s.r <= 0) continue;
    s.r = std::clamp(s.r, kMinRadiusPx, max_radius);
    if (s.x + s.r < 0 || s.x - s.r > float(width) || s.y + s.r < 0 || s.y - s.r > float(height))
      s.r = 0;
    drawn += s.r > 0 ? 1 : 0;
  }
  result.points_drawn = drawn;
  result.adapted_points = adapting;
  if (fixed_px == 0 && o.view.projection == Projection::Orthographic)
    result.point_radius_px = std::max(kMinRadiusPx, world_radius * cam.scale) / float(ss);
  else
    result.point_radius_px = std::max(kMinRadiusPx, fixed_px) / float(ss);

  // 2. Bin by bands of rows.
  const int bands = (height + kBandRows - 1) / kBandRows;
  std::vector<Index> items;
  const std::vector<std::size_t> band_start = bin_splats(splats, bands, items);

  // 3. Per band: nearest tangent-plane depth per pixel, then the weighted blend of the splats
  // within the depth tolerance of it.
  const std::size_t pixels = std::size_t(width) * height;
  std::vector<float> zbuf(pixels, std::numeric_limits<float>::infinity());
  std::vector<Accum> acc(pixels);
#pragma omp parallel for schedule(dynamic, 1)
  for (int band = 0; band < bands; ++band) {
    const int row0 = band * kBandRows, row1 = std::min(height, row0 + kBandRows);
    const Index* first = items.data() + band_start[band];
    const Index* last = items.data() + band_start[band + 1];
    for (const Index* it = first; it != last; ++it) {
      const Splat& s = splats[*it];
      const PixelRange px = disc_pixels(s, width, row0, row1);
      const float inv_r2 = 1.0f / (s.r * s.r);
      for (int y = px.y0; y <= px.y1; ++y) {
        const float dy = float(y) + 0.5f - s.y;
        for (int x = px.x0; x <= px.x1; ++x) {
          const float dx = float(x) + 0.5f - s.x;
          if (s.coverage(dx, dy, inv_r2) > 1.0f) continue;
          float& z = zbuf[std::size_t(y) * width + x];
          z = std::min(z, s.z + s.slope_x * dx + s.slope_y * dy);
        }
      }
    }
  }

  // Oriented normals may all point inwards: then most visible splats face away from the viewer
  // and every normal is negated before mirroring.
  float orientation = 1.0f;
  if (mirror_back_faces) {
    std::size_t facing = 0, away = 0;
#pragma omp parallel for schedule(static) reduction(+ : facing, away)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      const Splat& s = splats[i];
      if (s.r <= 0) continue;
      if (!(s.x >= 0 && s.y >= 0 && s.x < float(width) && s.y < float(height))) continue;
      const int cx = std::min(width - 1, int(s.x)), cy = std::min(height - 1, int(s.y));
      if (s.z > zbuf[std::size_t(cy) * width + cx] + tolerance) continue;
      const float nz = normals[i].dot(cam.forward);
      facing += nz < 0 ? 1 : 0;
      away += nz > 0 ? 1 : 0;
    }
    if (away > facing) orientation = -1.0f;
  }

#pragma omp parallel for schedule(dynamic, 1)
  for (int band = 0; band < bands; ++band) {
    const int row0 = band * kBandRows, row1 = std::min(height, row0 + kBandRows);
    const Index* first = items.data() + band_start[band];
    const Index* last = items.data() + band_start[band + 1];
    for (const Index* it = first; it != last; ++it) {
      const Index i = *it;
      const Splat& s = splats[i];
      const PixelRange px = disc_pixels(s, width, row0, row1);
      const float inv_r2 = 1.0f / (s.r * s.r);
      const Vec3f albedo = colors ? colors[i] : o.base_color;
      Vec3f normal = Vec3f::Zero();
      if (has_normals) {
        normal = orientation * cam.to_camera_direction(normals[i]);
        if (normal.z() > 0) {
          if (mirror_back_faces)
            normal.z() = -normal.z();
          else
            normal = -normal;
        }
      }
      for (int y = px.y0; y <= px.y1; ++y) {
        const float dy = float(y) + 0.5f - s.y;
        for (int x = px.x0; x <= px.x1; ++x) {
          const float dx = float(x) + 0.5f - s.x;
          const float q = s.coverage(dx, dy, inv_r2);
          if (q > 1.0f) continue;
          const std::size_t p = std::size_t(y) * width + x;
          const float z = s.z + s.slope_x * dx + s.slope_y * dy;
          if (z > zbuf[p] + tolerance) continue;
          const float w = splat_weight(q);
          Accum& a = acc[p];
          a.w += w;
          a.r += w * albedo.x(), a.g += w * albedo.y(), a.b += w * albedo.z();
          if (has_normals) {
            a.nx += w * normal.x(), a.ny += w * normal.y(), a.nz += w * normal.z();
          } else {
            a.nx += w * z;  // blended depth, for normals from the depth image
          }
        }
      }
    }
  }

  if (o.fill_gaps) {
    const float r_px =
        fixed_px > 0 ? fixed_px : world_radius * cam.project(cam.look_at).pixels_per_unit;
    // 1.5 radii a side bridges gaps between splats (< 1 radius) but not holes in the scan
    // wider than about 3.6 spacings.
    const int reach = clamped_int(std::ceil(1.5f * r_px), 2, kMaxGapReach);
    result.filled_pixels = fill_gaps(zbuf, acc, width, height, reach, tolerance);
  }

  // 4. Resolve: normalize the blend, shade. Colours go to (r, g, b) of a separate buffer, since
  // normals from depth read the neighbours' blended depth.
  std::vector<Vec3f> color(pixels, o.background);
  std::size_t covered = 0;
  if (!has_normals) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t p = 0; p < std::ptrdiff_t(pixels); ++p)
      if (acc[p].w > 0) acc[p].nx /= acc[p].w;
  }
  const float typical_r =
      fixed_px > 0 ? fixed_px : world_radius * cam.project(cam.look_at).pixels_per_unit;
  const int depth_step = clamped_int(std::round(typical_r), 1, 4);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      const Accum& a = acc[p];
      if (a.w <= 0) continue;
      Vec3f c(a.r / a.w, a.g / a.w, a.b / a.w);
      if (o.shading) {
        Vec3f normal;
        if (has_normals) {
          normal = Vec3f(a.nx, a.ny, a.nz);
          const float len = normal.norm();
          normal = len > 1e-6f ? Vec3f(normal / len) : Vec3f(0, 0, -1);
        } else {
          normal = normal_from_depth(acc, cam, x, y, depth_step);
        }
        c *= o.ambient + (1 - o.ambient) * std::max(0.0f, normal.dot(light));
      }
      color[p] = c;
    }
  }

  // 5. Highlights: flat discs over the shaded surface, nearest first among themselves; a point
  // hidden behind the surface at its centre is left out unless the set is drawn on top.
  if (!o.highlights.empty()) {
    std::vector<Splat> marks;
    std::vector<Vec3f> mark_color;
    for (const Highlight& h : o.highlights) {
      for (Index i : h.indices) {
        const ScreenPoint p = cam.project(cloud.positions[i]);
        if (!p.in_front) continue;
        const float base_r = std::max({kMinRadiusPx, splats[i].r,
                                       fixed_px > 0 ? fixed_px : world_radius * p.pixels_per_unit});
        Splat m{p.x, p.y, p.depth,
                std::clamp(base_r * h.radius_scale, h.min_radius_px * float(ss),
                           h.max_radius_px * float(ss))};
        if (m.x + m.r < 0 || m.x - m.r > float(width) || m.y + m.r < 0 || m.y - m.r > float(height))
          continue;
        if (!h.on_top) {
          if (p.x >= 0 && p.y >= 0 && p.x < float(width) && p.y < float(height)) {
            const int cx = std::min(width - 1, int(p.x)), cy = std::min(height - 1, int(p.y));
            // A rim point lies on the surface; the nearest tangent plane at its pixel may be up
            // to a splat radius times the steepest slope nearer.
            const float slack = tolerance + world_radius / kMinFacing;
            if (p.depth > zbuf[std::size_t(cy) * width + cx] + slack) continue;
          }
        }
        marks.push_back(m);
        mark_color.push_back(h.color);
      }
    }
    std::vector<Index> mark_items;
    const std::vector<std::size_t> mark_start = bin_splats(marks, bands, mark_items);
    std::vector<float> mark_z(pixels, std::numeric_limits<float>::infinity());
#pragma omp parallel for schedule(dynamic, 1)
    for (int band = 0; band < bands; ++band) {
      const int row0 = band * kBandRows, row1 = std::min(height, row0 + kBandRows);
      for (std::size_t k = mark_start[band]; k < mark_start[band + 1]; ++k) {
        const Splat& m = marks[mark_items[k]];
        const PixelRange px = disc_pixels(m, width, row0, row1);
        for (int y = px.y0; y <= px.y1; ++y) {
          const float dy = float(y) + 0.5f - m.y;
          for (int x = px.x0; x <= px.x1; ++x) {
            const float dx = float(x) + 0.5f - m.x;
            if (dx * dx + dy * dy > m.r * m.r) continue;
            const std::size_t p = std::size_t(y) * width + x;
            if (m.z < mark_z[p]) {
              mark_z[p] = m.z;
              color[p] = mark_color[mark_items[k]];
            }
          }
        }
      }
    }
  }

  // 6. Average the supersamples into the output bytes.
  result.image = make_image(o.width, o.height, o.background);
  const float inv = 1.0f / float(ss * ss);
#pragma omp parallel for schedule(static) reduction(+ : covered)
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) {
      Vec3f sum = Vec3f::Zero();
      bool any = false;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const std::size_t p = std::size_t(y * ss + sy) * width + std::size_t(x * ss + sx);
          sum += color[p];
          any = any || acc[p].w > 0;
        }
      to_bytes(sum * inv, result.image.pixel(x, y));
      covered += any ? 1 : 0;
    }
  }
  result.covered_pixels = covered;

  // The camera at the output size, for callers projecting their own points.
  result.camera = cam;
  result.camera.width = o.width;
  result.camera.height = o.height;
  result.camera.scale /= float(ss);
  result.camera.focal_px /= float(ss);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace scanmend
