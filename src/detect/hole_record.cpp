#include "hole_record.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scanmend/detect/boundary_curves.h"

namespace scanmend::detail {

void finish_hole(Hole& hole, std::span<const Vec3f> pts, const OpenFanResult& fan,
                 std::span<const Vec3f> oriented, const std::vector<Index>& boundary,
                 const PlaneFit& fit, float coverage, float saddle, bool two_sides) {
  double parallel = 0;
  Vec3f mean_normal = Vec3f::Zero();
  for (const Index p : boundary) {
    parallel += std::abs(fan.normals[p].dot(fit.normal));
    mean_normal += oriented[p];
  }
  if (mean_normal.dot(hole.normal) < 0) hole.normal = -hole.normal;
  const LoopOrder loop = order_boundary_loop(pts, boundary);
  hole.closed = loop.closed;
  // Area enclosed by the inner rim: the polygon through the point nearest the centre in each
  // of 36 angular sectors (the loop itself zig-zags between the rim's rows).
  {
    constexpr int sectors = 36;
    std::vector<int> inner(sectors, -1);
    std::vector<float> inner_d(sectors, 0.0f);
    for (std::size_t j = 0; j < boundary.size(); ++j) {
      const Vec3f d = pts[boundary[j]] - fit.center;
      const float a = std::atan2(d.dot(fit.v), d.dot(fit.u));
      const int sct =
          std::clamp(int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors),
                     0, sectors - 1);
      const float dn = d.norm();
      if (inner[std::size_t(sct)] < 0 || dn < inner_d[std::size_t(sct)]) {
        inner[std::size_t(sct)] = int(j);
        inner_d[std::size_t(sct)] = dn;
      }
    }
    std::vector<Vec3f> poly;
    for (const int j : inner)
      if (j >= 0) poly.push_back(pts[boundary[std::size_t(j)]] - fit.center);
    Vec3f area = Vec3f::Zero();
    for (std::size_t j = 0; j < poly.size(); ++j)
      area += 0.5f * poly[j].cross(poly[(j + 1) % poly.size()]);
    hole.area = area.norm();
  }
  hole.saddle_distance = saddle;
  hole.confidence =
      coverage * float(parallel / double(boundary.size())) * (two_sides ? 1.0f : 0.75f);
  hole.boundary = boundary;  // working indices; mapped to the input's at the end
  hole.loop_order = loop.order;
  // The hole's centre: the area centroid of its inner rim (refined once around itself). The
  // saddle, where the fronts stopped furthest from the samples, is the paper's centre, but on
  // a lattice of cells 1.5 spacings wide it lands up to half a cell off, which on holes of 3–5
  // cells is 0.4–0.5 of their radius (measured: one armadillo hole missed at 0.53).
  {
    InnerRim ir = inner_rim(pts, boundary, fit, hole.center);
    ir = inner_rim(pts, boundary, fit, ir.centroid);
    hole.center =
        ir.centroid + cap_height(pts, fan.normals, boundary, fit, ir.centroid) * fit.normal;
  }
  // The radius is the gap's inner radius: the 10th percentile of the boundary's distances to
  // the centre (the open-fan test also keeps a second row of points behind the rim).
  hole.radius = inner_radius(pts, boundary, hole.center);
}

float inner_radius(std::span<const Vec3f> pts, std::span<const Index> boundary,
                   const Vec3f& center) {
  std::vector<float> dists;
  for (const Index p : boundary)
    dists.push_back((pts[p] - center).norm());
  if (dists.empty()) return 0;
  std::nth_element(dists.begin(), dists.begin() + long(dists.size() / 10), dists.end());
  return dists[dists.size() / 10];
}

}  // namespace scanmend::detail
