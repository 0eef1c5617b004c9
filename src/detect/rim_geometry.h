#pragma once
// Private to the detect module: the geometry of a hole's rim (docs/detect.md, steps 8–9): its
// best-fit plane, angular coverage, inner rim and centre, the height of the missing cap, and
// the evidence a §5.4 curve of boundary points gives about the gap it may bound.

#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/detect/open_fan.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend::detail {

struct PlaneFit {
  Vec3f center;
  Vec3f normal;
  Vec3f u, v;
};

// Best-fit plane of the points `ids` (PCA): centre, normal (least variance), in-plane axes.
PlaneFit fit_plane(std::span<const Vec3f> pts, std::span<const Index> ids);

// Fraction of 36 angular sectors around `fit.center` in the fitted plane holding a point.
float angular_coverage(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit);

// Fraction of a rim's length covered by its points in their own loop order: the points ordered
// by angle about `fit.center` in the plane make a closed polygon, and its sides longer than
// `max_step` are stretches with no rim point. Unlike the 36 sectors about the centre, which a
// rim of n points fills at most n of, this does not undercount sparse rims, and an elongated
// rim's ends weigh by their length, not by the angle they subtend.
float loop_coverage(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit,
                    float max_step);

// The one of 36 angular sectors holding angle `a` (radians, −π..π).
int sector_of(float a);

// The inner rim of a boundary curve around a centre in its plane: in each of 36 angular sectors
// the point nearest the centre (the open-fan test also keeps second rows behind the rim).
struct InnerRim {
  float radius[36] = {};  // per sector; 0 where no point falls
  int filled = 0;
  Vec3f centroid = Vec3f::Zero();  // area centroid of the polygon through the inner points
};

InnerRim inner_rim(std::span<const Vec3f> pts, std::span<const Index> ids, const PlaneFit& fit,
                   const Vec3f& center);

// The points of `ids` lying at most `band` behind the inner rim around `fit.center` (in each
// of the 36 sectors, radius ≤ the sector's innermost radius + band): the rim without the spurs
// of boundary points (a crease ending at the hole) that run outward from it.
std::vector<Index> trim_to_inner_rim(std::span<const Vec3f> pts, std::span<const Index> ids,
                                     const PlaneFit& fit, float band);

// Height above the rim's plane of the surface missing from a hole, at `center` (in that plane).
// The paraboloid z = k ρ² continuing the rim's tangent planes across the gap: a rim point at
// distance ρ whose surface rises towards the centre with slope m implies k = m / (2ρ), i.e. a
// height m ρ / 2 at the centre (the median over the rim is robust to stray points); right on a
// curved cap, whose rim lies in its plane. A rim that leaves its plane (spread about it ≥ 0.45
// of m ρ) lies across a bend between flat faces, whose tangent planes continue straight to the
// centre: the cone, m ρ; the two are blended between spreads 0.25 and 0.45. On a curved surface
// the rim's plane cuts the missing cap's chord, 0.25–0.45 radii from the cap itself (measured on
// the benchmark's punched holes, whose centres lie on the removed surface).
float cap_height(std::span<const Vec3f> pts, std::span<const Vec3f> normals,
                 std::span<const Index> ids, const PlaneFit& fit, const Vec3f& center);

// Each point's local sampling spacing: the distance to its 6th neighbour (the k-th when the
// graph holds fewer), the same rank as the global spacing s6.
std::vector<float> local_spacings(const KnnGraph& graph);

// What a §5.4 curve of boundary points says about the gap it may bound (its plane `fit`);
// `local6` holds local_spacings(graph).
struct RimCurveEvidence {
  Vec3f centre = Vec3f::Zero();  // area centroid of the inner rim
  float coverage = 0;            // angular sectors around the centre holding rim points
  float centre_gap = 0;          // distance from the centre to the nearest sample
  std::size_t interior = 0;      // samples well inside the inner rim, near its plane
  float rim_spacing = 0;         // median 6th-neighbour distance of the rim points
  float spacing_ratio = 0;       // rim_spacing ÷ that of the ordinary samples next to the rim
};

RimCurveEvidence rim_curve_evidence(std::span<const Vec3f> pts, const KdTree& tree,
                                    const KnnGraph& graph, std::span<const float> local6,
                                    const OpenFanResult& fan, const std::vector<Index>& rim,
                                    const PlaneFit& fit, float spacing,
                                    std::vector<Neighbor>& found);

}  // namespace scanmend::detail
