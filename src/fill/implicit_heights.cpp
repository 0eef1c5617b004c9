// The hole's smooth surface bent onto the rim band's implicit surface (docs/fill.md, "Session
// 12: the rim as an implicit surface").
#include <algorithm>

#include "fill_internal.h"
#include "scanmend/fill/rim_implicit.h"
#include "scanmend/spatial/thin_evenly.h"

namespace scanmend::fill_detail {
namespace {

// Sizes chosen so the implicit's dense system (3 × band cells + 4 unknowns) and the correction
// spline cost about what the hole's own spline does.
constexpr std::size_t kBandCells = 300;
constexpr std::size_t kInteriorHeights = 300;
constexpr std::size_t kRimZeros = 100;
constexpr std::size_t kRoughnessQueries = 200;
// The off-surface points' distance, in spacings: f's slope is that of a signed distance over
// more than a spacing's noise, and the points stay on this side of all but thin parts.
constexpr float kOffsetSpacings = 2.0f;
// A band within this many spacings (RMS) of its plane is a plane to the scan's resolution:
// the heights fix it, and the implicit would add only its normals' error, which a wide hole
// multiplies (room walls 0.12–0.22 → 0.24–0.44 s; docs/fill.md).
constexpr float kMinBandRelief = 1.0f;
// From this rim roughness (spacings; quadric_roughness, as match_scan_noise) the implicit is
// smoothed: its exact fit follows the noise of the points and of their normals (noisy bunny
// holes 0 and 3: 0.35 → 0.84, 0.36 → 1.75 s exact). The clean meshes measure 0.01–0.24 at
// their rims, the noisy scans 0.26–0.42.
constexpr float kSmoothFromRoughness = 0.2f;
constexpr double kNoisySmoothing = 1e-2;
// The correction spline's smoothing, as the hole's own spline's (nearly interpolating).
constexpr double kCorrectionLambda = 1e-4;

/// The scan's roughness at the rim: quadric_roughness at up to kRoughnessQueries band points
/// within `reach` of the rim.
double rim_roughness(const FillPreparation::Impl& s, const HoleSetup& h, float reach) {
  std::vector<Vec3f> near;
  for (const Vec3f& p : h.band_pos)
    if (h.rim_tree->nearest(p).sq_distance <= reach * reach) near.push_back(p);
  std::vector<Vec3f> queries;
  for (std::size_t i = 0; i < near.size(); i += subsample_stride(near.size(), kRoughnessQueries))
    queries.push_back(near[i]);
  return quadric_roughness(s.cloud.positions, *s.tree, queries);
}

}  // namespace

void follow_rim_implicit(const FillPreparation::Impl& s, HoleSetup& h) {
  if (h.samples.empty() || h.band_pos.size() < 4 || h.rim_pos.empty()) return;
  // A quantised depth frame's normals are its steps' (HoleSetup::depth_step): the surface under
  // the steps is the cross-validated spline's, and an implicit through those normals turns
  // with the steps (Kinect hole 3 with its detected rim: 1.62 s from the truth with it, 0.57
  // without; docs/fill.md "Session 13: no implicit on a quantised frame").
  if (h.depth_step > 0) return;
  const float unit = std::max(s.spacing, h.sample_spacing);
  if (!(h.frame.rms_height >= kMinBandRelief * unit)) return;
  const double smoothing =
      rim_roughness(s, h, h.spline_reach) >= kSmoothFromRoughness * unit ? kNoisySmoothing : 0;
  // Even coverage of the band, each normal averaged over its cell (spatial/thin_evenly.h).
  const ThinnedSample band = thin_evenly(h.band_pos, h.band_nrm, kBandCells);
  const RimImplicit f(band.positions, band.normals, kOffsetSpacings * unit, h.frame.origin,
                      h.band_outer, smoothing);
  if (!f.ok()) return;

  // Each interior height moves along w to the implicit's zero nearest the spline's surface;
  // where there is none within the hole's radius (a fold the line crosses the other way, or
  // not at all) the correction interpolates its neighbours'.
  std::vector<Vec3f> moves;
  const std::size_t sample_stride = subsample_stride(h.samples.size(), kInteriorHeights);
  for (std::size_t k = 0; k < h.samples.size(); k += sample_stride) {
    const float x = h.samples[k].x(), y = h.samples[k].y();
    const Vec3f on_spline = h.frame.to_world(Vec3f(x, y, h.spline.height(x, y)));
    float t = 0;
    if (f.root_along(on_spline, h.frame.w, h.r_max, 0.5f * unit, t)) moves.emplace_back(x, y, t);
  }
  if (moves.size() < 3) return;
  const std::size_t rim_stride = subsample_stride(h.rim_pos.size(), kRimZeros);
  for (std::size_t i = 0; i < h.rim_pos.size(); i += rim_stride) {
    const Vec3f l = h.frame.to_local(h.rim_pos[i]);
    moves.emplace_back(l.x(), l.y(), 0.f);
  }
  if (h.spline.add(ThinPlateSpline(moves, h.band_outer, kCorrectionLambda))) h.slope_spline.reset();
}

}  // namespace scanmend::fill_detail
