// One hole's rim band, frame, outline and sample lattice (docs/fill.md, steps 3 and 7).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>

#include "fill_internal.h"

namespace scanmend::fill_detail {
namespace {

// The rim splines' smoothing: nearly interpolating (the middle of a dome is an extrapolation of
// the rim band's curvature, which smoothing takes away; docs/fill.md).
constexpr double kRimSplineLambda = 1e-4;

/// Points within `radius` of `center` whose normal faces `up` (the hole's sheet, not a fold or
/// the far side of a thin part), increasing.
std::vector<Index> sheet_ball(const FillPreparation::Impl& s, const Vec3f& center, float radius,
                              const Vec3f& up) {
  std::vector<Neighbor> nb;
  s.tree->radius(center, radius, nb);
  std::vector<Index> out;
  for (const Neighbor& q : nb)
    if (s.cloud.normals[q.index].dot(up) > 0.2f) out.push_back(q.index);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<Index> sheet_component(const FillPreparation::Impl& s, std::span<const Index> seeds,
                                   const Vec3f& center, float radius, const Vec3f& up,
                                   float max_geodesic) {
  const std::vector<Index> ball = sheet_ball(s, center, radius, up);
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::vector<char> in_ball(s.cloud.size(), 0);
  std::vector<float> dist(s.cloud.size(), inf);
  for (Index i : ball)
    in_ball[i] = 1;
  // Dijkstra along kNN-graph edges (Euclidean lengths) inside the ball: a second sheet the ball
  // cuts through is reachable only over the fold or wall joining it, which is longer than the
  // band is wide (rocker arm: a parallel face 13 spacings below the rim, joined by a wall).
  using Item = std::pair<float, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (Index i : seeds)
    if (in_ball[i] && dist[i] > 0) dist[i] = 0, heap.emplace(0.f, i);
  std::vector<Index> out;
  while (!heap.empty()) {
    const auto [d, i] = heap.top();
    heap.pop();
    if (d > dist[i]) continue;
    out.push_back(i);
    const std::span<const Index> nb = s.graph.neighbors(i);
    const std::span<const float> sq = s.graph.sq_distances_of(i);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const Index j = nb[k];
      const float dj = d + std::sqrt(sq[k]);
      if (in_ball[j] && dj <= max_geodesic && dj < dist[j]) dist[j] = dj, heap.emplace(dj, j);
    }
  }
  std::sort(out.begin(), out.end());
  // Seeds outside the ball (or none on the sheet): keep the plain ball rather than nothing.
  return out.size() >= 3 ? out : ball;
}

ThinPlateSpline fit_spline(std::span<const Vec3f> local, std::size_t max_points, float scale,
                           bool cross_validated) {
  std::vector<Vec3f> pts;
  const std::size_t stride = subsample_stride(local.size(), max_points);
  for (std::size_t i = 0; i < local.size(); i += stride)
    pts.push_back(local[i]);
  return ThinPlateSpline(
      pts, scale, cross_validated ? gcv_lambda(pts, scale, kRimSplineLambda) : kRimSplineLambda);
}

ThinPlateSpline fit_rim_spline(std::span<const Vec3f> local, std::span<const Vec3f> normals,
                               std::size_t max_points, float scale, float slope_step) {
  if (slope_step <= 0 || normals.size() != local.size())
    return fit_spline(local, max_points, scale, false);
  // Half the budget for the band points, half for their slope points: the system stays as
  // large as the plain fit's (max_points), so the fill costs what it did.
  const std::size_t stride = subsample_stride(local.size(), max_points / 2);
  // A slope point only where there are no heights: one landing on the band adds nothing there
  // but a conflict, and across a crease (a point of the far face, whose tangent plane cuts
  // through the near one) a wrong height (FillHoles.SmoothSurfaceIsFittedNearTheRimNotOverAnEdge).
  std::vector<Vec3f> flat(local.size());
  for (std::size_t i = 0; i < local.size(); ++i)
    flat[i] = Vec3f(local[i].x(), local[i].y(), 0.f);
  const KdTree flat_tree(flat);
  const float clearance = kSlopePointClearance * slope_step;
  std::vector<Vec3f> pts;
  for (std::size_t i = 0; i < local.size(); i += stride) {
    pts.push_back(local[i]);
    const Vec3f& p = local[i];
    const Vec3f& n = normals[i];
    const float rho = std::hypot(p.x(), p.y());
    // A normal near edge-on to the plane has no usable slope; a point at the centre no
    // inward direction.
    if (n.z() < kMinSlopeNormalZ || rho <= slope_step) continue;
    // One step toward the hole's centre along the tangent plane of the point's normal: the
    // first-order Taylor height h + ∇h·d with ∇h = −(n_x, n_y) / n_z.
    const float dx = -slope_step * p.x() / rho, dy = -slope_step * p.y() / rho;
    const Vec3f at(p.x() + dx, p.y() + dy, 0.f);
    if (flat_tree.nearest(at).sq_distance < clearance * clearance) continue;
    pts.emplace_back(p.x() + dx, p.y() + dy, p.z() - (n.x() * dx + n.y() * dy) / n.z());
  }
  return ThinPlateSpline(pts, scale, kRimSplineLambda);
}

std::vector<Index> HoleSetup::near_rim_indices(std::span<const Vec3f> world) const {
  std::vector<Index> out;
  for (std::size_t i = 0; i < world.size() && rim_tree->size() > 0; ++i)
    if (rim_tree->nearest(world[i]).sq_distance <= spline_reach * spline_reach)
      out.push_back(Index(i));
  // Too few near the rim (a sparse rim): the whole band rather than a degenerate fit.
  if (out.size() < 12) {
    out.resize(world.size());
    std::iota(out.begin(), out.end(), Index(0));
  }
  return out;
}

bool HoleSetup::in_band(const Vec3f& world, float spacing) const {
  const Vec3f l = frame.to_local(world);
  const float rho = std::hypot(l.x(), l.y());
  return rho >= outline->radius(l.x(), l.y()) + 0.5f * spacing && rho < band_outer;
}

void setup_hole(const FillPreparation::Impl& s, const Hole& hole, const CandidateRanking* ranking,
                const FillOptions& options, HoleSetup& h) {
  const PointCloud& cloud = s.cloud;
  h.hole = &hole;
  h.region = region_of(hole, cloud);
  h.r_max = std::max(h.region.radius, s.spacing);
  const bool framed = ranking && ranking->hole_context_points >= 10;

  // The hole's plane and rim band.
  h.up = mean_normal(cloud.normals, hole.boundary);
  if (h.up.squaredNorm() == 0) h.up = hole.normal;
  h.up.normalize();
  h.band_outer =
      h.r_max + std::max(options.band_spacings * s.spacing, options.band_radius_fraction * h.r_max);
  if (framed && ranking->context_radius > 0)
    h.band_outer =
        std::max(std::min(h.band_outer, ranking->context_radius), h.r_max + 2 * s.spacing);
  // The band is an annulus on the surface: no farther from the rim along it than the annulus is
  // wide (with a quarter for the zig-zag of graph paths), plus a spacing for sparse rims.
  const float inner = hole.radius > 0 ? std::min(hole.radius, h.r_max) : h.r_max;
  const float band_geodesic = 1.25f * (h.band_outer - inner) + s.spacing;
  h.band = sheet_component(s, hole.boundary, hole.center, h.band_outer, h.up, band_geodesic);
  if (h.band.size() < 3) h.band = hole.boundary;
  // The selector's frame is the one its candidate transforms map into; without one (smooth
  // method, or a context too small to rank), the band's own plane.
  const LocalFrame band_frame =
      recenter_frame(fit_local_frame(cloud.positions, h.band, h.up), hole.center);
  h.select_frame = framed ? ranking->hole_frame : band_frame;
  // The height field's plane is normal to the rim's mean normal, not the least-squares plane of
  // a context disc: on a curved hole it keeps the most of the rim facing the plane (punched
  // models, mean dist/s 0.88 -> 0.78, docs/fill.md).
  h.frame = band_frame;
  Vec3f u = band_frame.u - band_frame.u.dot(h.up) * h.up;
  if (u.norm() < 0.1f) u = band_frame.v - band_frame.v.dot(h.up) * h.up;  // u almost along up
  h.frame.w = h.up;
  h.frame.u = u.normalized();
  h.frame.v = h.up.cross(h.frame.u).normalized();

  const std::size_t nb = h.band.size();
  h.band_pos.resize(nb);
  h.band_nrm.resize(nb);
  h.band_local.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    h.band_pos[i] = cloud.positions[h.band[i]];
    h.band_nrm[i] = cloud.normals[h.band[i]];
    h.band_local[i] = h.frame.to_local(h.band_pos[i]);
  }
  if (cloud.has_colors())
    for (Index i : h.band)
      h.band_col.push_back(cloud.colors[i]);
  h.band_tree = std::make_unique<KdTree>(h.band_pos);

  std::vector<Eigen::Vector2f> rim_xy;
  // Every rim point bounds the outline, also those seen edge-on from the plane or turned past it
  // (a hole over an edge or a crease): left out, their sectors were interpolated from the
  // facing rim and the surface ran on past the edge into the air (docs/fill.md, session 10).
  for (Index i : hole.boundary) {
    const Vec3f l = h.frame.to_local(cloud.positions[i]);
    rim_xy.emplace_back(l.x(), l.y());
  }
  h.radius = hole.radius > 0 ? hole.radius : h.r_max;
  h.outline.emplace(rim_xy, h.radius);

  // The rim's own nearest-neighbour spacing sets the new samples' spacing (§ density).
  std::vector<float> nn;
  std::vector<Neighbor> q;
  for (const Vec3f& p : h.band_pos) {
    h.band_tree->knn(p, 4, q);
    for (const Neighbor& m : q)
      if (m.sq_distance > 0) {
        nn.push_back(std::sqrt(m.sq_distance));
        break;
      }
  }
  h.sample_spacing = nn.size() >= 3 ? median(nn) : s.spacing;
  for (Index i : hole.boundary)
    h.rim_pos.push_back(cloud.positions[i]);
  h.rim_tree = std::make_unique<KdTree>(h.rim_pos);
  // The smooth surface is fitted near the rim only (FillOptions::spline_band_spacings).
  const float sb = options.spline_band_spacings;
  const float unit = std::max(s.spacing, h.sample_spacing);
  h.spline_reach = sb > 0 ? sb * unit : std::numeric_limits<float>::infinity();
  const std::vector<Index> fit = h.near_rim_indices(h.band_pos);
  std::vector<Vec3f> fit_local;
  for (Index i : fit)
    fit_local.push_back(h.band_local[i]);
  // A depth frame's quantisation steps are the sensor's: the interpolating spline would carry
  // the band's steps into the hole (docs/fill.md, "Session 11: a depth frame's depth levels").
  h.depth_step = 0;
  if (options.depth_levels && !s.depth_levels.empty()) {
    const float step = median_level_step(s.depth_levels, h.band_pos) / h.sample_spacing;
    if (step >= kMinDepthStepSpacings) h.depth_step = step;
  }
  h.spline = fit_spline(fit_local, options.max_spline_points, h.band_outer,
                        options.cross_validate_hole_spline || h.depth_step > 0);
  // With the input's own normals, the smooth fill also fits the band's slopes (FillOptions::
  // rim_slope_spacings; docs/fill.md "Session 5: shape under domes"): the heights of a band 3
  // spacings wide fix the rim's slope only loosely, and the middle of a dome is an extrapolation
  // of it. Estimated normals are computed from the same heights (one-sided at the rim) and add
  // no information: with them the slopes helped some cases and hurt others. A copied fill keeps
  // the heights-only T_hole: T_hole − T_copy must stay ~0 on an exact copy
  // (FillChoice.AdjustmentChangesTheFill), and slopes in the copy's spline too made the Kinect
  // scan's copies worse (docs/fill.md).
  h.slope_spline.reset();
  if (s.measured_normals && options.rim_slope_spacings > 0) {
    std::vector<Vec3f> fit_normals;
    for (Index i : fit) {
      const Vec3f& n = h.band_nrm[i];
      fit_normals.emplace_back(n.dot(h.frame.u), n.dot(h.frame.v), n.dot(h.frame.w));
    }
    h.slope_spline = fit_rim_spline(fit_local, fit_normals, options.max_spline_points, h.band_outer,
                                    options.rim_slope_spacings * unit);
  }
  // No sample lies farther from the centre than the farthest rim point: where the sheet curves
  // away from the plane, the outline's sectors can open wider than the hole.
  h.samples.clear();
  for (const Eigen::Vector2f& p :
       hex_samples(*h.outline, h.sample_spacing, 0.25f * h.sample_spacing))
    if (p.norm() < h.r_max) h.samples.push_back(p);
  if (options.implicit_surface) follow_rim_implicit(s, h);
}

}  // namespace scanmend::fill_detail
