// The copied patch glued into the hole (paper §6.2–6.3) and read at the hole's samples.
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "fill_internal.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/fill/laplace_warp.h"

namespace scanmend::fill_detail {
namespace {

/// The warped copy read at each sample: inverse-distance (squared) average of its 6 nearest
/// copied points in the hole's plane (docs/fill.md, step 7); samples the copy does not reach
/// stay uncovered.
void interpolate(const HoleSetup& h, std::span<const Vec3f> warped, std::span<const Vec3f> nrm,
                 std::span<const Vec3f> colors, std::vector<SampleValue>& values) {
  const LocalFrame& frame = h.frame;
  const float a = h.sample_spacing;
  const bool colored = !colors.empty();
  std::vector<Vec3f> flat(warped.size()), wl(warped.size());
  for (std::size_t i = 0; i < warped.size(); ++i) {
    wl[i] = frame.to_local(warped[i]);
    flat[i] = Vec3f(wl[i].x(), wl[i].y(), 0.f);
  }
  const KdTree flat_tree(flat);
  std::vector<Neighbor> nb;
  for (std::size_t k = 0; k < h.samples.size(); ++k) {
    const Vec3f q(h.samples[k].x(), h.samples[k].y(), 0.f);
    flat_tree.knn(q, 6, nb);
    SampleValue& v = values[k];
    if (nb.empty()) continue;
    if (std::sqrt(nb.front().sq_distance) > 2 * a) {
      v.color = colored ? colors[nb.front().index] : v.color;
      continue;  // beyond the copy: the smooth surface fills it
    }
    double wsum = 0, hh = 0;
    Eigen::Vector3d n = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
    for (const Neighbor& m : nb) {
      const double w = 1.0 / (m.sq_distance + 1e-4 * double(a) * a);
      wsum += w;
      hh += w * wl[m.index].z();
      n += w * nrm[m.index].cast<double>();
      if (colored) c += w * colors[m.index].cast<double>();
    }
    v.h = float(hh / wsum);
    const Vec3f nw = n.cast<float>();
    Vec3f nl(nw.dot(frame.u), nw.dot(frame.v), nw.dot(frame.w));
    if (nl.squaredNorm() == 0) nl = Vec3f::UnitZ();
    v.normal = nl.normalized();
    if (colored) v.color = (c / wsum).cast<float>();
    v.covered = true;
  }
}

// The copy's detail over the hole's smooth surface: each copied point's height above the
// copy's own thin-plate surface (fitted to its band points, where copy and rim overlap) is put
// above the hole's (h.spline). The displacement T_hole − T_copy is biharmonic, so unlike the
// harmonic warp it carries a difference of curvature between source and hole into the middle of
// the hole; on an exact copy it is ~0 and the copy is kept as it is.
void thin_plate_displace(const HoleSetup& h, std::vector<Vec3f>& pts,
                         std::span<const Index> band_idx, std::vector<Vec3f>& nrm,
                         const FillOptions& options) {
  const LocalFrame& f = h.frame;
  std::vector<Vec3f> band_local;
  band_local.reserve(band_idx.size());
  for (Index b : band_idx)
    band_local.push_back(f.to_local(pts[b]));
  // Over the whole copied band, unlike the hole's spline (near the rim only): the copy comes
  // from one source disc, and a fit to its near-rim points alone, which may leave sectors of the
  // annulus empty, swings inside the hole (bunny hole 2: 1.2 → 3-4.8 spacings, docs/fill.md).
  // Its smoothing is chosen by cross-validation: on a noisy scan a nearly interpolating copy
  // spline follows the copy band's noise, and T_hole − T_copy carries its swings into the hole
  // (noisy armadillo 1.36 → 1.26 spacings, docs/fill.md). The hole's own spline stays nearly
  // interpolating: any smoothing of it flattens the armadillo's dome (hole 0: 0.96 → 1.58 s
  // with the smoothing scale held below one spacing).
  const ThinPlateSpline copy_spline = fit_spline(band_local, options.max_spline_points,
                                                 h.band_outer, options.cross_validate_copy_spline);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3f l = f.to_local(pts[i]);
    const float dz = h.spline.height(l.x(), l.y()) - copy_spline.height(l.x(), l.y());
    pts[i] = f.to_world(Vec3f(l.x(), l.y(), l.z() + dz));
    // The height field's gradient changes by that of dz; the normal follows (when the copy's
    // normal is not edge-on to the plane).
    const Vec3f n(nrm[i].dot(f.u), nrm[i].dot(f.v), nrm[i].dot(f.w));
    if (n.z() < 0.1f) continue;
    const Eigen::Vector2f g = h.spline.gradient(l.x(), l.y()) - copy_spline.gradient(l.x(), l.y());
    const Vec3f m = Vec3f(n.x() / n.z() - g.x(), n.y() / n.z() - g.y(), 1.f).normalized();
    nrm[i] = (m.x() * f.u + m.y() * f.v + m.z() * f.w).normalized();
  }
}

/// Blends the covered samples within `width` of the rim (radially, in the hole's plane) from the
/// copy's height and normal into the hole's smooth surface, by a smoothstep of the depth. The
/// Dirichlet values fix the copied band onto the rim band, but the copied detail one or two
/// spacings inside it belongs to the source and steps against the rim's own; the smooth surface
/// is fitted to the rim band and meets it as the input does (docs/fill.md "Session 6").
void feather_into_rim(const HoleSetup& h, float width, std::vector<SampleValue>& values) {
  if (!(width > 0)) return;
  for (std::size_t k = 0; k < h.samples.size(); ++k) {
    SampleValue& v = values[k];
    if (!v.covered) continue;
    const float x = h.samples[k].x(), y = h.samples[k].y();
    const float depth = h.outline->radius(x, y) - std::hypot(x, y);
    const float t = std::clamp(depth / width, 0.f, 1.f);
    const float w = t * t * (3 - 2 * t);
    if (w >= 1) continue;
    v.h = w * v.h + (1 - w) * h.spline.height(x, y);
    const Eigen::Vector2f g = h.spline.gradient(x, y);
    const Vec3f smooth_normal = Vec3f(-g.x(), -g.y(), 1.f).normalized();
    const Vec3f n = w * v.normal + (1 - w) * smooth_normal;
    v.normal = n.squaredNorm() > 0 ? Vec3f(n.normalized()) : smooth_normal;
  }
}

constexpr int kBandSectors = 24, kMinBandSectors = 18;

constexpr std::size_t kRoughnessQueries = 512;
// Roughness below this many spacings is a plane to float precision (a synthetic flat copy): the
// warp's is compared with at least this, so that its rounding is no large ratio.
constexpr float kMinRoughnessSpacings = 0.01f;

/// How many times as rough the copied points are after the warp (`after`) as before it
/// (`before`, the rigidly placed copy), at its interior points (not in `band_idx`, increasing):
/// quadric_roughness, each set among its own points. A rigid motion keeps a copy's roughness,
/// and a displacement that bends it smoothly (a dome, a tilt) stays within the quadrics' reach;
/// one that swings within a few spacings does not (docs/fill.md "Session 16: warps that crumple
/// the copy").
double warp_roughening(std::span<const Vec3f> before, std::span<const Vec3f> after,
                       std::span<const Index> band_idx, float spacing) {
  std::vector<Vec3f> queries_before, queries_after;
  const std::size_t stride = subsample_stride(before.size() - band_idx.size(), kRoughnessQueries);
  for (std::size_t i = 0, b = 0, n = 0; i < before.size(); ++i) {
    if (b < band_idx.size() && band_idx[b] == Index(i)) {
      ++b;
      continue;
    }
    if (n++ % stride != 0) continue;
    queries_before.push_back(before[i]);
    queries_after.push_back(after[i]);
  }
  const KdTree tree_before(before), tree_after(after);
  const double rough_before = quadric_roughness(before, tree_before, queries_before);
  const double rough_after = quadric_roughness(after, tree_after, queries_after);
  return rough_after / std::max(rough_before, double(kMinRoughnessSpacings) * spacing);
}

/// In how many of kBandSectors directions around the hole's centre (in its plane) the copy's band
/// points `band_idx` (into `keep`, into `copied`) lie.
int band_sectors(const HoleSetup& h, std::span<const Vec3f> copied, std::span<const Index> keep,
                 std::span<const Index> band_idx) {
  std::array<char, kBandSectors> hit{};
  for (Index b : band_idx) {
    const Vec3f l = h.frame.to_local(copied[keep[b]]);
    const float a = std::atan2(l.y(), l.x()) + std::numbers::pi_v<float>;
    hit[std::min(kBandSectors - 1, int(a / (2 * std::numbers::pi_v<float>)*kBandSectors))] = 1;
  }
  return int(std::count(hit.begin(), hit.end(), 1));
}

}  // namespace

bool copy_fill(const FillPreparation::Impl& s, const HoleSetup& h, const PlacedPatch& geometry,
               std::span<const Vec3f> copy_colors, bool by_hand, const FillOptions& options,
               HoleFillReport& rep, std::vector<SampleValue>& values) {
  const PointCloud& cloud = s.cloud;
  const bool colored = !copy_colors.empty();
  const std::vector<Index>& src = geometry.source;
  std::vector<Vec3f> src_pos(src.size()), src_nrm(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    src_pos[i] = cloud.positions[src[i]];
    src_nrm[i] = cloud.normals[src[i]];
  }
  const std::vector<Vec3f> copied = transform_points(geometry.transform, src_pos);
  const std::vector<Vec3f> copied_nrm = transform_normals(geometry.transform, src_nrm);

  // Band: copied points outside the rim or on existing points; interior: the fill.
  std::vector<Index> keep, band_idx;
  std::vector<Vec3f> targets, target_colors;
  for (std::size_t i = 0; i < copied.size(); ++i) {
    const Vec3f l = h.frame.to_local(copied[i]);
    const float rho = std::hypot(l.x(), l.y());
    if (rho >= h.band_outer) continue;
    const Neighbor q = h.band_tree->nearest(copied[i]);
    const bool inside = rho < h.outline->radius(l.x(), l.y());
    const bool overlaps = std::sqrt(q.sq_distance) < options.overlap_distance * s.spacing;
    if (!inside || overlaps) {
      // Dirichlet value (§6.3): the nearest target rim point, along its normal so that the
      // sampling offset between the two bands does not jitter the warp tangentially.
      const Vec3f& qp = h.band_pos[q.index];
      const Vec3f& qn = h.band_nrm[q.index];
      band_idx.push_back(Index(keep.size()));
      targets.push_back(copied[i] + (qp - copied[i]).dot(qn) * qn);
      if (colored) target_colors.push_back(h.band_col[q.index]);
    }
    keep.push_back(Index(i));
  }
  const std::size_t interior = keep.size() - band_idx.size();
  if (interior == 0 || band_idx.size() < 3) {
    rep.reason = "the copied patch does not reach the hole";
    return false;
  }
  // The copy's smooth surface (its thin-plate spline) is fitted to its band points: when these
  // lie on one side of the hole only, the spline extrapolates across the hole and the
  // displacement T_hole − T_copy explodes (dragon donor, hole 1: p95 157 spacings).
  const int covered = band_sectors(h, copied, keep, band_idx);
  if (options.geometry_warp == GeometryWarp::ThinPlate && covered < kMinBandSectors) {
    std::ostringstream why;
    why << "the copied patch's rim band surrounds the hole in only " << covered << " of "
        << kBandSectors << " directions";
    rep.reason = why.str();
    return false;
  }
  std::vector<Vec3f> pts(keep.size()), nrm(keep.size()), cols;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    pts[i] = copied[keep[i]];
    nrm[i] = copied_nrm[keep[i]];
  }
  if (colored) {
    cols.resize(keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i)
      cols[i] = copy_colors[keep[i]];
  }
  // The Poisson warp (§6.2–6.3): geometry, then the colour correction.
  const WarpResult warp = warp_patch(pts, cols, band_idx, targets, target_colors);
  const std::span<const Vec3f> warped_colors =
      colored ? std::span<const Vec3f>(warp.colors) : std::span<const Vec3f>();
  const std::vector<Vec3f> placed = pts;
  if (options.geometry_warp == GeometryWarp::ThinPlate) {
    thin_plate_displace(h, pts, band_idx, nrm, options);
  } else {
    pts = warp.positions;
  }
  rep.warp_roughening = warp_roughening(placed, pts, band_idx, h.sample_spacing);
  if (!by_hand && options.max_warp_roughening > 0 &&
      rep.warp_roughening > options.max_warp_roughening) {
    std::ostringstream why;
    why << "the warp onto the rim makes the copy " << std::setprecision(2) << rep.warp_roughening
        << " times as rough (above " << options.max_warp_roughening << ")";
    rep.reason = why.str();
    return false;
  }
  // The solves and the copy's size are reported for a copy that is used only.
  rep.cg_iterations = warp.geometry.iterations;
  rep.cg_residual = warp.geometry.residual;
  rep.color_cg_iterations = warp.color.iterations;
  rep.color_cg_residual = warp.color.residual;
  rep.copied_points = keep.size();
  interpolate(h, pts, nrm, warped_colors, values);
  // At most a quarter of the hole's radius: a small hole is mostly rim, and blending it all
  // would replace the copy by the smooth surface.
  feather_into_rim(h, std::min(options.seam_feather_spacings * h.sample_spacing, 0.25f * h.radius),
                   values);
  return true;
}

}  // namespace scanmend::fill_detail
