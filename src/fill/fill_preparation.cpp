#include "scanmend/fill/fill_preparation.h"

#include <algorithm>

#include "fill_internal.h"
#include "scanmend/core/error.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend {
namespace {

// Oriented normals (§5.2.1 needs them for the curvature signs and the patch frames). The given
// ones (`holes.oriented_normals`: the detector's, or a donor merge's) keep their directions, but
// their signs are made consistent along the MST (Hoppe): the detector's inside/outside labels
// leave whole regions of scans with holes turned over (agreement with the mesh's normals:
// bunny_scan 0.67, dragon 0.73, noisy punched bunny 0.65 against 1.0, 0.996, 1.0 by the MST;
// docs/fill.md "Session 7: normals"). Points without a given normal are estimated (PCA). The
// input's own normals are kept (or turned over as a whole) when they agree with those on more
// than 90 % (10 %) of the points, or when nothing was given to compare them with.
std::vector<Vec3f> oriented_normals(const PointCloud& cloud, const HoleDetectionResult& holes,
                                    const KnnGraph& graph, bool& measured) {
  const std::size_t n = cloud.size();
  const bool given = holes.oriented_normals.size() == n;
  measured = cloud.has_normals();
  if (measured && !given) return cloud.normals;
  std::vector<Vec3f> normals;
  if (given) {
    normals = holes.oriented_normals;
    std::vector<Vec3f> estimated;
    for (std::size_t i = 0; i < n; ++i)
      if (normals[i].squaredNorm() == 0) {
        if (estimated.empty()) estimated = estimate_normals(cloud, graph).normals;
        normals[i] = estimated[i];
      }
  } else {
    normals = estimate_normals(cloud, graph).normals;
  }
  orient_normals_mst(cloud, graph, normals);
  if (!measured) return normals;
  std::size_t agree = 0, compared = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float d = cloud.normals[i].dot(normals[i]);
    if (d == 0) continue;
    ++compared;
    agree += d > 0;
  }
  // An input oriented the other way throughout is still consistent; a mixed one is not.
  if (compared == 0 || agree > 0.9 * compared) return cloud.normals;
  if (agree < 0.1 * compared) {
    std::vector<Vec3f> flipped = cloud.normals;
    for (Vec3f& v : flipped)
      v = -v;
    return flipped;
  }
  measured = false;
  return normals;
}

// Fills `s` in place: its SelectContext points into its own members.
void build_shared(const PointCloud& input, const HoleDetectionResult& holes,
                  FillPreparation::Impl& s) {
  s.input = &input;
  s.holes = &holes;
  s.cloud.positions = input.positions;
  s.cloud.colors = input.colors;
  s.tree = std::make_unique<KdTree>(s.cloud.positions);
  s.graph = build_knn_graph(*s.tree, 16);
  s.cloud.normals = oriented_normals(input, holes, s.graph, s.measured_normals);
  // Once per preparation: `scanmend serve` fills one hole per call.
  s.frame = recover_range_image(s.cloud.positions, s.graph);
  if (s.frame) s.depth_levels = fill_detail::depth_levels(s.cloud.positions);
  for (Vec3f& v : s.cloud.normals) {
    const float l = v.norm();
    v = l > 0 ? Vec3f(v / l) : Vec3f(Vec3f::UnitZ());
  }
  // A depth frame's camera, at the origin, sees each of its points: their normals face it. The
  // MST's outward rule turns a concave sheet's away from it, and its sign propagation can cross
  // depth jumps (docs/fill.md, session 9). An input's own normals are kept as they are.
  if (s.frame && !s.measured_normals) face_the_camera(s.cloud.positions, s.cloud.normals);
  // From the graph rather than new tree queries: the same neighbours, so the same values.
  s.curvatures = s.graph.k >= CurvatureOptions{}.k
                     ? estimate_principal_curvatures(s.cloud, s.graph)
                     : estimate_principal_curvatures(s.cloud, *s.tree);
  s.spacing = holes.spacing > 0 ? holes.spacing : estimate_spacing(*s.tree).median_kth;
  if (!(s.spacing > 0)) s.spacing = 1;
  // Patches must not contain points near any hole's rim or the border: their neighbourhoods
  // are one-sided and their curvatures and heights are not those of the surface.
  s.excluded.assign(input.size(), 0);
  std::vector<Neighbor> nb;
  const auto mark = [&](Index i) {
    s.tree->radius(s.cloud.positions[i], 2 * s.spacing, nb);
    for (const Neighbor& q : nb)
      s.excluded[q.index] = 1;
  };
  for (const Hole& h : holes.holes)
    for (Index i : h.boundary)
      mark(i);
  for (Index i : holes.border)
    mark(i);
  s.ctx.tree = s.tree.get();
  s.ctx.graph = &s.graph;
  s.ctx.k1 = s.curvatures.k1;
  s.ctx.k2 = s.curvatures.k2;
  s.ctx.excluded = s.excluded;
  s.ctx.spacing = s.spacing;
}

bool same_compare(const PolarCompareOptions& a, const PolarCompareOptions& b) {
  return a.min_weight == b.min_weight && a.min_overlap == b.min_overlap &&
         a.height_floor == b.height_floor && a.curvature_floor == b.curvature_floor &&
         a.color_floor == b.color_floor && a.curvature_weight == b.curvature_weight &&
         a.remove_tilt == b.remove_tilt;
}

}  // namespace

bool same_candidate_options(const CandidateOptions& a, const CandidateOptions& b) {
  return a.cover_factor == b.cover_factor && a.max_centers == b.max_centers &&
         a.context_factor == b.context_factor && a.min_center_distance == b.min_center_distance &&
         a.rings == b.rings && a.rerank_count == b.rerank_count && a.top == b.top &&
         a.angle_steps == b.angle_steps && a.refine_count == b.refine_count &&
         a.dense_rerank == b.dense_rerank && a.allow_mirror == b.allow_mirror &&
         a.min_fill_fraction == b.min_fill_fraction &&
         a.max_relative_rms_height == b.max_relative_rms_height &&
         a.min_normal_dot == b.min_normal_dot && a.geometry_weights == b.geometry_weights &&
         a.color_weights == b.color_weights && a.sensitivity == b.sensitivity &&
         a.max_patch_points == b.max_patch_points && same_compare(a.compare, b.compare);
}

std::shared_ptr<const CandidateRanking> FillPreparation::Impl::ranking(
    const Hole& hole, const CandidateOptions& options) const {
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = rankings.find(hole.id);
    if (it != rankings.end() && same_candidate_options(it->second.options, options))
      return it->second.ranking;
  }
  // Computed outside the lock: two threads asking for the same hole compute the same ranking
  // (it is deterministic) and the later one replaces the earlier.
  CandidateOptions co = options;
  co.progress = {};
  auto r = std::make_shared<const CandidateRanking>(
      rank_candidates(cloud, ctx, fill_detail::region_of(hole, cloud), co));
  const std::lock_guard<std::mutex> lock(mutex);
  rankings[hole.id] = {co, r};
  return r;
}

FillPreparation::FillPreparation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FillPreparation::~FillPreparation() = default;

const PointCloud& FillPreparation::input() const {
  return *impl_->input;
}
const HoleDetectionResult& FillPreparation::holes() const {
  return *impl_->holes;
}
const PointCloud& FillPreparation::oriented() const {
  return impl_->cloud;
}
float FillPreparation::spacing() const {
  return impl_->spacing;
}

const Hole& FillPreparation::hole(int hole_id) const {
  const auto& hs = impl_->holes->holes;
  const auto it =
      std::find_if(hs.begin(), hs.end(), [&](const Hole& h) { return h.id == hole_id; });
  SCANMEND_CHECK(it != hs.end(), "fill: no hole with id " + std::to_string(hole_id));
  return *it;
}

std::shared_ptr<const FillPreparation> prepare_fill(const PointCloud& cloud,
                                                    const HoleDetectionResult& holes,
                                                    const FillOptions& options) {
  cloud.validate();  // every per-point array is read, at the cloud's indices
  ProgressReporter progress(options.progress, "fill prepare", 1);
  auto impl = std::make_unique<FillPreparation::Impl>();
  build_shared(cloud, holes, *impl);
  progress.finish();
  return std::make_shared<const FillPreparation>(std::move(impl));
}

CandidateRanking rank_hole_candidates(const FillPreparation& prep, int hole_id,
                                      const CandidateOptions& options) {
  return *prep.impl().ranking(prep.hole(hole_id), options);
}

namespace fill_detail {

HoleRegion region_of(const Hole& hole, const PointCloud& cloud) {
  HoleRegion r;
  r.center = hole.center;
  r.normal = hole.normal;
  r.boundary = hole.boundary;
  float rmax = 0;
  for (Index i : hole.boundary)
    rmax = std::max(rmax, (cloud.positions[i] - hole.center).norm());
  r.radius = std::max(rmax, hole.radius);
  return r;
}

float median(std::vector<float> v) {
  if (v.empty()) return 0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

}  // namespace fill_detail
}  // namespace scanmend
