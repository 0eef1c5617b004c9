#include "image_holes.h"

#include <algorithm>
#include <cmath>

#include "hole_record.h"
#include "rim_geometry.h"
#include "scanmend/detect/range_image.h"

namespace scanmend::detail {
namespace {

// A hole of a depth frame is seen as missing pixels. One the field or the §5.4 curves found
// behind a nearer surface (the pixel of its centre holds a point more than a depth jump in
// front of it) is the region that surface hides: an occlusion, not a hole. Removes those from
// `holes`, counts them in `dropped` and returns their boundary points.
std::vector<Index> drop_occluded_holes(const RangeImage& image, std::span<const Vec3f> pts,
                                       float jump_length, std::vector<Hole>& holes,
                                       std::size_t& dropped) {
  const auto occluded = [&](const Hole& h) {
    if (!(h.center.z() > 0)) return false;
    const Eigen::Vector2f px = image.pixel_of(h.center);
    const long c = std::lround(px.x()), r = std::lround(px.y());
    if (c < 0 || r < 0 || c >= image.width || r >= image.height) return false;
    const Index p = image.at(int(c), int(r));
    return p != kNoPixelPoint && pts[p].norm() < h.center.norm() - jump_length;
  };
  std::vector<Index> rims;
  std::vector<Hole> kept;
  for (Hole& h : holes) {
    if (occluded(h)) {
      ++dropped;
      rims.insert(rims.end(), h.boundary.begin(), h.boundary.end());
    } else {
      kept.push_back(std::move(h));
    }
  }
  holes = std::move(kept);
  return rims;
}

}  // namespace

void add_image_holes(const RangeImage& image, std::span<const Vec3f> pts, const OpenFanResult& fan,
                     std::span<const Vec3f> oriented, float median_nn, const DetectOptions& options,
                     std::vector<Hole>& holes, std::vector<char>& in_border,
                     DetectDiagnostics& diag) {
  const float jump_length = options.depth_jump_spacings * median_nn;
  std::vector<Index> shadow_rims =
      drop_occluded_holes(image, pts, jump_length, holes, diag.image_occlusions);
  const std::size_t found_before = holes.size();
  for (const ImageGap& gap : find_image_gaps(image, pts, jump_length)) {
    if (gap.rim.size() < std::max<std::size_t>(options.min_hole_points, 3)) {
      ++diag.rejected_small;
      continue;
    }
    if (gap.jump_share >= options.max_image_jump_share) {
      ++diag.image_occlusions;
      shadow_rims.insert(shadow_rims.end(), gap.rim.begin(), gap.rim.end());
      continue;
    }
    std::vector<Index> boundary = gap.rim;
    std::sort(boundary.begin(), boundary.end());
    const PlaneFit fit = fit_plane(pts, boundary);
    float mean_radius = 0;
    for (const Index p : boundary)
      mean_radius += (pts[p] - fit.center).norm();
    mean_radius /= float(boundary.size());
    if (mean_radius > options.max_hole_radius) continue;
    // A hole the field or the rim curves found already (they come first: their boundaries
    // include the open-fan test's second rows): the same gap when it shares rim points or
    // either centre lies inside the other's rim.
    const bool known =
        std::any_of(holes.begin(), holes.begin() + long(found_before), [&](const Hole& h) {
          const float d = (h.center - fit.center).norm();
          if (d < std::max(h.radius, mean_radius)) return true;
          for (const Index p : boundary)
            if (std::binary_search(h.boundary.begin(), h.boundary.end(), p)) return true;
          return false;
        });
    if (known) continue;
    Hole hole;
    hole.center = fit.center;
    hole.normal = fit.normal;
    finish_hole(hole, pts, fan, oriented, boundary, fit, angular_coverage(pts, boundary, fit), 0.0f,
                false);
    // The lattice gives the centre and the loop exactly: the centroid of the gap's pixels on
    // the rim's plane (the inner rim's centroid, which finish_hole takes, is a polygon's
    // through 36 sectors, coarse on rims of 10–20 points), and the rim in its order around it.
    const Vec3f ray = image.ray(gap.center_col, gap.center_row);
    const float along = ray.dot(fit.normal);
    if (std::abs(along) > 1e-6f * ray.norm()) {
      hole.center = ray * (fit.center.dot(fit.normal) / along);
      hole.radius = inner_radius(pts, boundary, hole.center);
    }
    hole.loop_order = gap.rim;
    hole.closed = true;
    holes.push_back(std::move(hole));
    ++diag.image_holes;
  }
  // The frame's border is where its surface ends without a hole: its outline on the lattice
  // and the rims of its occlusion shadows (the surface is cut there; the filler keeps its
  // patches away from both). The membranes and §5.4 curves found those only in part: on the
  // Kinect frame 37 % of their border lay within 2 s of the outline, and border recall was
  // 0.606 against the lattice's 0.998.
  std::fill(in_border.begin(), in_border.end(), 0);
  for (const Index p : frame_outline(image))
    in_border[p] = 1;
  for (const Index p : shadow_rims)
    in_border[p] = 1;
  for (const Hole& h : holes)
    for (const Index p : h.boundary)
      in_border[p] = 0;
}

}  // namespace scanmend::detail
