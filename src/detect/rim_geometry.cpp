#include "rim_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace scanmend::detail {

namespace {
// Rim spread about its plane, over the cone lift, below which the paraboloid is used and above
// which the cone is (cap_height).
constexpr double kPlanarRimSpread = 0.25;
constexpr double kBentRimSpread = 0.45;
}  // namespace

PlaneFit fit_plane(std::span<const Vec3f> pts, std::span<const Index> ids) {
  Vec3d mean = Vec3d::Zero();
  for (const Index i : ids)
    mean += pts[i].cast<double>();
  mean /= double(std::max<std::size_t>(1, ids.size()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Index i : ids) {
    const Vec3d d = pts[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  PlaneFit fit;
  fit.center = mean.cast<float>();
  fit.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  fit.u = solver.eigenvectors().col(2).cast<float>().normalized();
  fit.v = fit.normal.cross(fit.u);
  return fit;
}

float angular_coverage(std::span<const Vec3f> pts, std::span<const Index> ids,
                       const PlaneFit& fit) {
  constexpr int sectors = 36;
  char hit[sectors] = {};
  for (const Index i : ids) {
    const Vec3f d = pts[i] - fit.center;
    const float a = std::atan2(d.dot(fit.v), d.dot(fit.u));
    const int s = int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors);
    hit[std::clamp(s, 0, sectors - 1)] = 1;
  }
  return float(std::count(hit, hit + sectors, 1)) / float(sectors);
}

float loop_coverage(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit,
                    float max_step) {
  if (ids.size() < 3) return 0.0f;
  struct Corner {
    float angle, x, y;
  };
  std::vector<Corner> ring;
  ring.reserve(ids.size());
  for (const Index i : ids) {
    const Vec3f d = pts[i] - fit.center;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    ring.push_back({std::atan2(y, x), x, y});
  }
  std::sort(ring.begin(), ring.end(),
            [](const Corner& a, const Corner& b) { return a.angle < b.angle; });
  double length = 0, covered = 0;
  for (std::size_t j = 0; j < ring.size(); ++j) {
    const Corner& a = ring[j];
    const Corner& b = ring[(j + 1) % ring.size()];
    const double side = std::hypot(double(b.x - a.x), double(b.y - a.y));
    length += side;
    if (side <= max_step) covered += side;
  }
  return length > 0 ? float(covered / length) : 0.0f;
}

int sector_of(float a) {
  return std::clamp(int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*36), 0,
                    35);
}

InnerRim inner_rim(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit,
                   const Vec3f& center) {
  constexpr int sectors = 36;
  InnerRim rim;
  int best[sectors];
  std::fill(best, best + sectors, -1);
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const Vec3f d = pts[ids[j]] - center;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    const float a = std::atan2(y, x);
    const int s =
        std::clamp(int((a + std::numbers::pi_v<float>) / (2 * std::numbers::pi_v<float>)*sectors),
                   0, sectors - 1);
    const float rho = std::hypot(x, y);
    if (best[s] < 0 || rho < rim.radius[s]) {
      best[s] = int(j);
      rim.radius[s] = rho;
    }
  }
  std::vector<Vec3f> poly;
  for (int s = 0; s < sectors; ++s)
    if (best[s] >= 0) poly.push_back(pts[ids[std::size_t(best[s])]]);
  rim.filled = int(poly.size());
  if (poly.size() < 3) {
    rim.centroid = center;
    return rim;
  }
  // Area centroid of the polygon in the plane (a plain mean would lean towards dense sides);
  // the height above the plane is the polygon points' mean.
  double area = 0, cx = 0, cy = 0, hz = 0;
  for (std::size_t j = 0; j < poly.size(); ++j) {
    const Vec3f a = poly[j] - center, b = poly[(j + 1) % poly.size()] - center;
    const double ax = a.dot(fit.u), ay = a.dot(fit.v), bx = b.dot(fit.u), by = b.dot(fit.v);
    const double cross = ax * by - bx * ay;
    area += cross;
    cx += (ax + bx) * cross;
    cy += (ay + by) * cross;
    hz += a.dot(fit.normal);
  }
  if (std::abs(area) < 1e-20) {
    rim.centroid = center;
    return rim;
  }
  cx /= 3 * area;
  cy /= 3 * area;
  hz /= double(poly.size());
  rim.centroid = center + float(cx) * fit.u + float(cy) * fit.v + float(hz) * fit.normal;
  return rim;
}

std::vector<Index> trim_to_inner_rim(std::span<const Vec3f> pts, std::span<const Index> ids,
                                     const PlaneFit& fit, float band) {
  const InnerRim inner = inner_rim(pts, ids, fit, fit.center);
  std::vector<Index> out;
  for (const Index p : ids) {
    const Vec3f d = pts[p] - fit.center;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    if (std::hypot(x, y) <= inner.radius[sector_of(std::atan2(y, x))] + band) out.push_back(p);
  }
  return out;
}

float cap_height(std::span<const Vec3f> pts, std::span<const Vec3f> normals,
                 std::span<const Index> ids, const PlaneFit& fit, const Vec3f& center) {
  std::vector<float> heights;
  heights.reserve(ids.size());
  double z_sum = 0, z_sq = 0;
  for (const Index p : ids) {
    const double z = (pts[p] - center).dot(fit.normal);
    z_sum += z;
    z_sq += z * z;
    Vec3f ni = normals[p];
    const float up = ni.dot(fit.normal);
    if (up < 0) ni = -ni;
    Vec3f radial = center - pts[p];
    radial -= radial.dot(fit.normal) * fit.normal;
    const float rho = radial.norm();
    if (!(rho > 0)) continue;
    // dz/dρ towards the centre; steep tangents (|n_i · n| < 0.3) are capped there.
    const float slope = -ni.dot(radial / rho) / std::max(std::abs(up), 0.3f);
    heights.push_back(0.5f * slope * rho);
  }
  if (heights.empty()) return 0.0f;
  std::nth_element(heights.begin(), heights.begin() + long(heights.size() / 2), heights.end());
  const float paraboloid = heights[heights.size() / 2];
  // Paraboloid or cone. The paraboloid (m ρ / 2) is right on a curved cap, whose rim lies in
  // its plane; across a bend between flat faces the faces' tangent planes continue straight to
  // the centre (the cone, m ρ, twice as high), and the rim leaves its plane, dipping on the
  // faces and rising along the bend. So the rim's spread about its plane, over the cone's lift,
  // blends the two: ≤ 0.25 paraboloid, ≥ 0.45 cone, linear between. Measured on the
  // benchmark's 24 true rims (docs/detect.md): 0.06–0.29 where the paraboloid is within 0.12
  // radii of the true centre, 0.37–1.37 where more lift is needed (rims across creases of the
  // rocker arm, a knob of the armadillo); a sharp roof gives 0.43–0.49, a cylinder 0.35.
  const double n_ids = double(ids.size());
  const double spread = std::sqrt(std::max(0.0, z_sq / n_ids - (z_sum / n_ids) * (z_sum / n_ids)));
  const double cone = 2.0 * double(paraboloid);
  if (!(std::abs(cone) > 0)) return paraboloid;
  const double t = std::clamp(
      (spread / std::abs(cone) - kPlanarRimSpread) / (kBentRimSpread - kPlanarRimSpread), 0.0, 1.0);
  return float((1.0 + t) * double(paraboloid));
}

std::vector<float> local_spacings(const KnnGraph& graph) {
  std::vector<float> out(graph.size(), 0.0f);
  if (graph.k == 0) return out;
  const std::size_t rank = std::min<std::size_t>(5, graph.k - 1);
  for (std::size_t p = 0; p < out.size(); ++p)
    out[p] = std::sqrt(graph.sq_distances[p * graph.k + rank]);
  return out;
}

RimCurveEvidence rim_curve_evidence(std::span<const Vec3f> pts, const KdTree& tree,
                                    const KnnGraph& graph, std::span<const float> local6,
                                    const OpenFanResult& fan, const std::vector<Index>& rim,
                                    const PlaneFit& fit, float spacing,
                                    std::vector<Neighbor>& found) {
  RimCurveEvidence ev;
  // The centre: the area centroid of the inner rim, refined once around itself (the mean of
  // the points leans towards the rim's densely flagged side).
  InnerRim inner = inner_rim(pts, rim, fit, fit.center);
  inner = inner_rim(pts, rim, fit, inner.centroid);
  ev.centre = inner.centroid;
  PlaneFit cfit = fit;
  cfit.center = ev.centre;
  ev.coverage = angular_coverage(pts, rim, cfit);
  ev.centre_gap = std::sqrt(tree.nearest(ev.centre).sq_distance);
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<float> local, around;
  for (const Index p : rim) {
    local.push_back(local6[p]);
    for (const Index q : graph.neighbors(p))
      if (!fan.boundary[q]) around.push_back(local6[q]);
  }
  ev.rim_spacing = median(local);
  if (!around.empty()) ev.spacing_ratio = ev.rim_spacing / median(around);
  // Samples well inside the inner rim (1.5 rim spacings in from it), within a slab around the
  // rim's plane so that the far side of a curved or thin part, which projects inside, does not
  // count.
  float rmax = 0;
  for (const float r : inner.radius)
    rmax = std::max(rmax, r);
  tree.radius(ev.centre, rmax, found);
  for (const Neighbor& nb : found) {
    if (std::binary_search(rim.begin(), rim.end(), nb.index)) continue;
    const Vec3f d = pts[nb.index] - ev.centre;
    const float x = d.dot(fit.u), y = d.dot(fit.v);
    const float r = inner.radius[sector_of(std::atan2(y, x))];
    if (r > 0 && std::hypot(x, y) < r - 1.5f * ev.rim_spacing &&
        std::abs(d.dot(fit.normal)) < std::max(3.0f * spacing, 0.25f * r))
      ++ev.interior;
  }
  return ev;
}

}  // namespace scanmend::detail
