#include "rim_curves.h"

#include <cmath>

#include "hole_record.h"
#include "rim_geometry.h"
#include "scanmend/detect/boundary_curves.h"

namespace scanmend::detail {

void add_rim_curve_holes(std::span<const Vec3f> pts, const KdTree& tree, const KnnGraph& graph,
                         std::span<const float> local6, const OpenFanResult& fan,
                         std::span<const Vec3f> oriented, float spacing, float r_curve,
                         const DetectOptions& options, std::vector<Hole>& holes,
                         std::vector<char>& in_border, DetectDiagnostics& diag) {
  const std::size_t n = pts.size();
  std::vector<Neighbor> found;
  std::vector<char> in_hole(n, 0);
  for (const Hole& hole : holes)
    for (const Index p : hole.boundary)
      in_hole[p] = 1;
  // The §5.4 tolerance follows the local sampling (curve_link_spacings × a point's
  // 6th-neighbour distance, at least the global r): the punched holes of the rocker arm lie
  // in its coarsely tessellated parts, where one rim's points are several global spacings
  // apart and the global r breaks the rim into pieces of 8–10 points.
  std::vector<float> link(fan.boundary_points.size());
  for (std::size_t j = 0; j < link.size(); ++j)
    link[j] = options.curve_link_spacings * local6[fan.boundary_points[j]];
  for (const auto& curve : separate_boundary_curves(pts, fan.boundary_points, r_curve, link)) {
    if (curve.size() < options.min_hole_points) continue;
    std::size_t claimed = 0;
    for (const Index p : curve)
      claimed += in_hole[p] ? 1 : 0;
    if (2 * claimed >= curve.size()) continue;
    std::vector<Index> boundary;
    for (const Index p : curve)
      if (!in_hole[p]) boundary.push_back(p);
    if (boundary.size() < options.min_hole_points) continue;
    // Narrow-gap points (open_fan.h) complete a rim the long probe flags in part; a curve made
    // mostly of them is a gap of the sampling itself, which the vrip dragon has in numbers
    // (measured: the punched holes they helped find hold 3 %–15 % of them, the dragon's two
    // false rims 47 % and 94 %).
    {
      std::size_t narrow = 0;
      for (const Index p : boundary)
        narrow += fan.narrow[p] ? 1 : 0;
      if (double(narrow) > options.max_curve_narrow_fraction * double(boundary.size())) {
        ++diag.rejected_curves;
        continue;
      }
    }
    // The tests, each a property of a gap in one sheet of the surface:
    // - its rim's open fans face the centre (an open scan's outer border faces away);
    // - its rim lies in the sheet (tangent planes agree with the curve's plane; a ring of
    //   false boundary points around a limb or a crease around a tube has them across);
    // - the rim goes around (angular sectors covered);
    // - it is empty: the centre is far from every sample and nothing lies well inside;
    // - it is wide for the sampling there: radius ≥ min_gap_spacings rim spacings (rings of
    //   9–11 flagged points around locally sparse spots of bunny_closed are 1.3–1.8 wide,
    //   the punched holes ≥ 2.26);
    // - its rim is sampled like the surface next to it (the vertex-poor bottom cap of
    //   bunny_closed, a density fall-off, has sparser rim points: ratio 1.7–2.5 vs 1.2–1.5).
    // sheet: the tests a spur upsets (fans, tangent planes, coverage about a shifted centre);
    // gap: those it does not (an empty, wide gap, sampled like the surface around it).
    struct Verdict {
      bool sheet = false, empty = false, gap = false;
      PlaneFit fit;
      PlaneFit centred;  // fit about ev.centre (the inner rim's centroid), the hole's plane
      float mean_radius = 0;
      RimCurveEvidence ev;
    };
    auto classify = [&](const std::vector<Index>& rim, bool loop_order) {
      Verdict v;
      v.fit = fit_plane(pts, rim);
      double radius = 0;
      double parallel = 0;
      std::size_t inward = 0;
      for (const Index p : rim) {
        const Vec3f to_center = v.fit.center - pts[p];
        radius += to_center.norm();
        parallel += std::abs(fan.normals[p].dot(v.fit.normal));
        if (fan.gap_direction[p].dot(to_center) > 0) ++inward;
      }
      parallel /= double(rim.size());
      v.mean_radius = float(radius / double(rim.size()));
      if (!(v.mean_radius > 0) || v.mean_radius > options.max_hole_radius) return v;
      v.ev = rim_curve_evidence(pts, tree, graph, local6, fan, rim, v.fit, spacing, found);
      v.centred = v.fit;
      v.centred.center = v.ev.centre;
      // The rim goes around: 36 sectors about the centre, or (session 6) its own loop order,
      // which a sparse rim of n < 36 flagged points can fill (punched holes of bunny_closed and
      // armadillo with rims of 18–22 points: sectors 0.44–0.56, loop 1.00). Not on the second
      // try: a spur-trimmed curve's loop closes over what the trim cut (a false hole on the
      // Kinect frame's sparse background, loop 0.71 → 1.00 after the trim).
      bool around = v.ev.coverage >= options.min_curve_coverage;
      if (!around && loop_order && options.min_curve_loop_coverage > 0) {
        around = loop_coverage(pts, rim, v.centred, options.curve_loop_step * v.ev.rim_spacing) >=
                 options.min_curve_loop_coverage;
      }
      v.sheet = double(inward) >= options.min_inward_fraction * double(rim.size()) &&
                parallel >= options.min_rim_parallel && around;
      v.empty = v.ev.centre_gap >= options.min_curve_empty_ratio * v.mean_radius;
      v.gap = v.ev.interior <= options.max_interior_samples &&
              v.mean_radius >= options.min_gap_spacings * v.ev.rim_spacing &&
              v.ev.spacing_ratio <= options.max_rim_spacing_ratio;
      return v;
    };
    Verdict verdict = classify(boundary, true);
    bool accept = verdict.sheet && verdict.empty && verdict.gap;
    if (!accept && verdict.empty && verdict.gap && options.curve_spur_spacings > 0) {
      // Second chance without spurs, for a curve that bounds an empty, wide gap but fails the
      // sheet tests: a crease of boundary points that ends at the hole (a sharp fold, a depth
      // step) joins its curve; its points face along or away from the centre, tilt the curve's
      // plane and pull the centre off. Only the inner rim is the hole's: keep the points within
      // curve_spur_spacings rim spacings behind it, sector by sector, and test the sheet again
      // (and the centre's emptiness, the centre having moved).
      std::vector<Index> trimmed = trim_to_inner_rim(
          pts, boundary, verdict.centred, options.curve_spur_spacings * verdict.ev.rim_spacing);
      if (trimmed.size() >= options.min_hole_points && trimmed.size() < boundary.size()) {
        Verdict inner = classify(trimmed, false);
        accept = inner.sheet && inner.empty;
        if (accept) boundary = std::move(trimmed), verdict = std::move(inner);
      }
    }
    if (!accept) {
      ++diag.rejected_curves;
      continue;
    }
    const RimCurveEvidence& ev = verdict.ev;
    Hole hole;
    hole.center = ev.centre;
    hole.normal = verdict.fit.normal;
    hole.radius = verdict.mean_radius;
    // No saddle from the fronts: the centre's distance to the samples is the field's value.
    detail::finish_hole(hole, pts, fan, oriented, boundary, verdict.centred, ev.coverage,
                        ev.centre_gap, false);
    for (const Index p : boundary) {
      in_hole[p] = 1;
      in_border[p] = 0;
    }
    holes.push_back(std::move(hole));
    ++diag.curve_holes;
  }
}

}  // namespace scanmend::detail
