#include "scanmend/fill/fill_holes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "scanmend/align/colored_icp.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/laplace_warp.h"
#include "scanmend/fill/resample.h"
#include "scanmend/fill/smooth_fill.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/select/principal_curvatures.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// What every hole of one call reads: the cloud with oriented normals, its kd-tree, graph,
/// curvatures and the exclusion mask of rank_candidates.
struct Shared {
  PointCloud cloud;  // positions and colours of the input, oriented normals
  std::unique_ptr<KdTree> tree;
  KnnGraph graph;
  PrincipalCurvatures curvatures;
  std::vector<std::uint8_t> excluded;
  float spacing = 0;
  SelectContext ctx;
};

// Oriented normals (§5.2.1 needs them for the curvature signs and the patch frames): the
// input's when it has them and they agree with the detector's orientation (or the detector gave
// none), the detector's otherwise, estimated and MST-oriented as a last resort.
std::vector<Vec3f> oriented_normals(const PointCloud& cloud, const HoleDetectionResult& holes,
                                    const KnnGraph& graph) {
  const std::size_t n = cloud.size();
  const bool have_detect = holes.oriented_normals.size() == n;
  if (cloud.has_normals()) {
    if (!have_detect) return cloud.normals;
    std::size_t agree = 0, compared = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float d = cloud.normals[i].dot(holes.oriented_normals[i]);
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
  }
  std::vector<Vec3f> estimated;
  const auto estimate = [&] {
    if (!estimated.empty()) return;
    estimated = estimate_normals(cloud, graph).normals;
    orient_normals_mst(cloud, graph, estimated);
  };
  if (!have_detect) {
    estimate();
    return estimated;
  }
  std::vector<Vec3f> normals = holes.oriented_normals;
  for (std::size_t i = 0; i < n; ++i)
    if (normals[i].squaredNorm() == 0) {
      estimate();
      normals[i] = estimated[i];
    }
  return normals;
}

// Fills `s` in place: its SelectContext points into its own members.
void build_shared(const PointCloud& input, const HoleDetectionResult& holes, Shared& s) {
  s.cloud.positions = input.positions;
  s.cloud.colors = input.colors;
  s.tree = std::make_unique<KdTree>(s.cloud.positions);
  s.graph = build_knn_graph(*s.tree, 16);
  s.cloud.normals = oriented_normals(input, holes, s.graph);
  for (Vec3f& v : s.cloud.normals) {
    const float l = v.norm();
    v = l > 0 ? Vec3f(v / l) : Vec3f(Vec3f::UnitZ());
  }
  s.curvatures = estimate_principal_curvatures(s.cloud, *s.tree);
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

/// Points of `positions` within `radius` of `center` whose normal faces `up` (the hole's sheet,
/// not a fold or the far side of a thin part), increasing.
std::vector<Index> sheet_ball(const Shared& s, const Vec3f& center, float radius, const Vec3f& up) {
  std::vector<Neighbor> nb;
  s.tree->radius(center, radius, nb);
  std::vector<Index> out;
  for (const Neighbor& q : nb)
    if (s.cloud.normals[q.index].dot(up) > 0.2f) out.push_back(q.index);
  std::sort(out.begin(), out.end());
  return out;
}

/// The points of `sheet_ball` reachable from `seeds` along kNN-graph edges inside the ball: the
/// hole's own sheet, without a second sheet the ball cuts through (a thin part, the other side
/// of an ear) whose normals happen to face the same way.
std::vector<Index> sheet_component(const Shared& s, std::span<const Index> seeds,
                                   const Vec3f& center, float radius, const Vec3f& up) {
  const std::vector<Index> ball = sheet_ball(s, center, radius, up);
  std::vector<char> in_ball(s.cloud.size(), 0), seen(s.cloud.size(), 0);
  for (Index i : ball)
    in_ball[i] = 1;
  std::vector<Index> stack, out;
  for (Index i : seeds)
    if (in_ball[i] && !seen[i]) seen[i] = 1, stack.push_back(i);
  while (!stack.empty()) {
    const Index i = stack.back();
    stack.pop_back();
    out.push_back(i);
    for (Index j : s.graph.neighbors(i))
      if (in_ball[j] && !seen[j]) seen[j] = 1, stack.push_back(j);
  }
  std::sort(out.begin(), out.end());
  // Seeds outside the ball (or none on the sheet): keep the plain ball rather than nothing.
  return out.size() >= 3 ? out : ball;
}

/// The new points of one hole and its report.
struct HoleOutput {
  std::vector<Vec3f> positions, normals, colors;
  HoleFillReport report;
};

/// One sample's interpolated surface: height, normal (frame coordinates) and colour.
struct SampleValue {
  float h = 0;
  Vec3f normal = Vec3f::UnitZ();
  Vec3f color = Vec3f::Constant(0.5f);
  bool covered = false;
};

ChosenPatch chosen(const Candidate& c) {
  ChosenPatch p;
  p.used = true;
  p.candidate = c;
  return p;
}

HoleOutput fill_one(const Shared& s, const Hole& hole, const FillOptions& options) {
  const auto t0 = Clock::now();
  HoleOutput out;
  HoleFillReport& rep = out.report;
  rep.hole_id = hole.id;
  const PointCloud& cloud = s.cloud;
  const bool colored = cloud.has_colors();
  const HoleRegion region = region_of(hole, cloud);
  const float r_max = std::max(region.radius, s.spacing);

  // Selection first: its hole frame is the frame the candidate transform maps into.
  CandidateRanking ranking;
  bool ranked = false;
  if (options.method == FillMethod::Context) {
    CandidateOptions co = options.candidates;
    co.progress = {};
    ranking = rank_candidates(cloud, s.ctx, region, co);
    ranked = true;
    rep.top_geometry = ranking.geometry;
    rep.top_color = ranking.color;
  }

  // The hole's plane and rim band.
  Vec3f up = mean_normal(cloud.normals, hole.boundary);
  if (up.squaredNorm() == 0) up = hole.normal;
  up.normalize();
  float band_outer =
      r_max + std::max(options.band_spacings * s.spacing, options.band_radius_fraction * r_max);
  if (ranked && ranking.context_radius > 0)
    band_outer = std::max(std::min(band_outer, ranking.context_radius), r_max + 2 * s.spacing);
  std::vector<Index> band = sheet_component(s, hole.boundary, hole.center, band_outer, up);
  if (band.size() < 3) band = hole.boundary;
  LocalFrame frame;
  if (ranked) {
    frame = ranking.hole_frame;
  } else {
    frame = recenter_frame(fit_local_frame(cloud.positions, band, up), hole.center);
  }
  rep.band_points = band.size();

  std::vector<Vec3f> band_pos(band.size()), band_nrm(band.size()), band_col;
  std::vector<Vec3f> band_local(band.size());
  for (std::size_t i = 0; i < band.size(); ++i) {
    band_pos[i] = cloud.positions[band[i]];
    band_nrm[i] = cloud.normals[band[i]];
    band_local[i] = frame.to_local(band_pos[i]);
  }
  if (colored)
    for (Index i : band)
      band_col.push_back(cloud.colors[i]);
  const KdTree band_tree(band_pos);

  std::vector<Eigen::Vector2f> rim_xy;
  for (Index i : hole.boundary) {
    if (cloud.normals[i].dot(up) <= 0.2f) continue;
    const Vec3f l = frame.to_local(cloud.positions[i]);
    rim_xy.emplace_back(l.x(), l.y());
  }
  const RimOutline outline(rim_xy, hole.radius > 0 ? hole.radius : r_max);

  // The rim's own nearest-neighbour spacing sets the new samples' spacing (§ density).
  std::vector<float> nn;
  {
    std::vector<Neighbor> nb;
    for (const Vec3f& p : band_pos) {
      band_tree.knn(p, 4, nb);
      for (const Neighbor& q : nb)
        if (q.sq_distance > 0) {
          nn.push_back(std::sqrt(q.sq_distance));
          break;
        }
    }
  }
  const float a = nn.size() >= 3 ? median(nn) : s.spacing;
  rep.sample_spacing = a;
  // No sample lies farther from the centre than the farthest rim point: where the sheet curves
  // away from the plane, the outline's sectors can open wider than the hole.
  std::vector<Eigen::Vector2f> samples;
  for (const Eigen::Vector2f& q : hex_samples(outline, a, 0.25f * a))
    if (q.norm() < r_max) samples.push_back(q);

  // The smooth surface: the fallback, and the filler of samples a copy does not reach.
  std::vector<Vec3f> spline_pts;
  const std::size_t stride = band.size() / std::max<std::size_t>(options.max_spline_points, 1) + 1;
  for (std::size_t i = 0; i < band_local.size(); i += stride)
    spline_pts.push_back(band_local[i]);
  const ThinPlateSpline spline(spline_pts, band_outer);

  std::vector<SampleValue> values(samples.size());
  bool context_done = false;
  if (options.method == FillMethod::Smooth) {
    rep.reason = "smooth method requested";
  } else if (ranking.geometry.empty()) {
    std::ostringstream why;
    why << "no candidate patch (" << ranking.centers
        << " centres; rejected: " << ranking.rejected_excluded << " near holes, "
        << ranking.rejected_sparse << " sparse, " << ranking.rejected_fold << " folded)";
    rep.reason = why.str();
  } else if (ranking.geometry.front().score < options.min_similarity) {
    std::ostringstream why;
    why << "best candidate score " << ranking.geometry.front().score << " below minimum "
        << options.min_similarity;
    rep.reason = why.str();
  } else {
    const Candidate& best = ranking.geometry.front();
    rep.geometry = chosen(best);
    // Copy the source disc onto the hole (§6.1: the candidate's rotation/mirror is the
    // initial alignment), then refine on the rim band by ICP.
    const Index seed[1] = {best.center_index};
    const std::vector<Index> src = sheet_component(s, seed, best.center, band_outer, best.frame.w);
    std::vector<Vec3f> src_pos(src.size()), src_nrm(src.size());
    for (std::size_t i = 0; i < src.size(); ++i) {
      src_pos[i] = cloud.positions[src[i]];
      src_nrm[i] = cloud.normals[src[i]];
    }
    const auto in_band = [&](const Vec3f& world) {
      const Vec3f l = frame.to_local(world);
      const float rho = std::hypot(l.x(), l.y());
      return rho >= outline.radius(l.x(), l.y()) + 0.5f * s.spacing && rho < band_outer;
    };
    Eigen::Matrix4f transform = candidate_transform(best, frame);
    {
      const std::vector<Vec3f> moved = transform_points(transform, src_pos);
      std::vector<Vec3f> icp_src;
      for (std::size_t i = 0; i < src.size(); ++i)
        if (in_band(moved[i])) icp_src.push_back(src_pos[i]);
      IcpOptions io = options.icp;
      if (!std::isfinite(io.max_correspondence_distance))
        io.max_correspondence_distance = std::max(2 * s.spacing, 0.25f * r_max);
      if (icp_src.size() >= 6) {
        const RegistrationResult reg = icp(icp_src, band_tree, transform, io, band_nrm);
        rep.geometry.fitness = reg.fitness;
        rep.geometry.rmse = reg.inlier_rmse;
        rep.geometry.iterations = reg.iterations;
        // A failed refinement (little overlap) keeps the selector's alignment.
        if (reg.fitness >= 0.3 && std::isfinite(reg.inlier_rmse)) transform = reg.transformation;
      }
    }
    const std::vector<Vec3f> copied = transform_points(transform, src_pos);
    const std::vector<Vec3f> copied_nrm = transform_normals(transform, src_nrm);

    // Band: copied points outside the rim or on existing points; interior: the fill.
    std::vector<Index> keep, band_idx;
    std::vector<Vec3f> targets, target_colors;
    for (std::size_t i = 0; i < copied.size(); ++i) {
      const Vec3f l = frame.to_local(copied[i]);
      const float rho = std::hypot(l.x(), l.y());
      if (rho >= band_outer) continue;
      const Neighbor q = band_tree.nearest(copied[i]);
      const bool inside = rho < outline.radius(l.x(), l.y());
      const bool overlaps = std::sqrt(q.sq_distance) < options.overlap_distance * s.spacing;
      if (!inside || overlaps) {
        // Dirichlet value (§6.3): the nearest target rim point, along its normal so that the
        // sampling offset between the two bands does not jitter the warp tangentially.
        const Vec3f& qp = band_pos[q.index];
        const Vec3f& qn = band_nrm[q.index];
        band_idx.push_back(Index(keep.size()));
        targets.push_back(copied[i] + (qp - copied[i]).dot(qn) * qn);
        if (colored) target_colors.push_back(band_col[q.index]);
      }
      keep.push_back(Index(i));
    }
    const std::size_t interior = keep.size() - band_idx.size();
    if (interior == 0 || band_idx.size() < 3) {
      rep.reason = "the copied patch does not reach the hole";
      rep.geometry.used = false;
    } else {
      std::vector<Vec3f> pts(keep.size()), nrm(keep.size()), cols;
      for (std::size_t i = 0; i < keep.size(); ++i) {
        pts[i] = copied[keep[i]];
        nrm[i] = copied_nrm[keep[i]];
      }
      if (colored) {
        // Colour may come from another patch (§5.2.2), aligned by coloured ICP (Eq. 12).
        cols.resize(keep.size());
        const Candidate* cc = ranking.color.empty() ? nullptr : &ranking.color.front();
        const bool same = !cc || (cc->center_index == best.center_index &&
                                  cc->rotation == best.rotation && cc->mirrored == best.mirrored);
        if (same) {
          for (std::size_t i = 0; i < keep.size(); ++i)
            cols[i] = cloud.colors[src[keep[i]]];
          rep.color = rep.geometry;
        } else {
          rep.color = chosen(*cc);
          const Index cseed[1] = {cc->center_index};
          const std::vector<Index> csrc =
              sheet_component(s, cseed, cc->center, band_outer, cc->frame.w);
          std::vector<Vec3f> cpos(csrc.size()), ccol(csrc.size());
          for (std::size_t i = 0; i < csrc.size(); ++i) {
            cpos[i] = cloud.positions[csrc[i]];
            ccol[i] = cloud.colors[csrc[i]];
          }
          Eigen::Matrix4f ct = candidate_transform(*cc, frame);
          const std::vector<Vec3f> moved = transform_points(ct, cpos);
          std::vector<Vec3f> bs, bc;
          for (std::size_t i = 0; i < csrc.size(); ++i)
            if (in_band(moved[i])) bs.push_back(cpos[i]), bc.push_back(ccol[i]);
          if (bs.size() >= 6) {
            ColoredIcpOptions co;
            co.max_correspondence_distance = std::max(4 * s.spacing, 0.5f * r_max);
            co.trim_fraction = 0.9f;
            const RegistrationResult reg = colored_icp(bs, bc, band_pos, band_col, ct, co);
            rep.color.fitness = reg.fitness;
            rep.color.rmse = reg.inlier_rmse;
            rep.color.color_rmse = reg.color_rmse;
            rep.color.iterations = reg.iterations;
            if (reg.fitness >= 0.3 && std::isfinite(reg.inlier_rmse)) ct = reg.transformation;
          }
          const std::vector<Vec3f> cmoved = transform_points(ct, cpos);
          if (cmoved.empty()) {
            for (std::size_t i = 0; i < keep.size(); ++i)
              cols[i] = cloud.colors[src[keep[i]]];
          } else {
            const KdTree ctree(cmoved);
            for (std::size_t i = 0; i < keep.size(); ++i)
              cols[i] = ccol[ctree.nearest(pts[i]).index];
          }
        }
      }
      // The Poisson warp (§6.2–6.3): geometry, then the colour correction.
      const WarpResult warp = warp_patch(pts, cols, band_idx, targets, target_colors);
      rep.cg_iterations = warp.geometry.iterations;
      rep.cg_residual = warp.geometry.residual;
      rep.color_cg_iterations = warp.color.iterations;
      rep.color_cg_residual = warp.color.residual;
      rep.copied_points = keep.size();

      // Resample: interpolate the warped copy at the hexagonal samples, in the hole's plane.
      std::vector<Vec3f> flat(pts.size()), wl(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        wl[i] = frame.to_local(warp.positions[i]);
        flat[i] = Vec3f(wl[i].x(), wl[i].y(), 0.f);
      }
      const KdTree flat_tree(flat);
      std::vector<Neighbor> nb;
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const Vec3f q(samples[k].x(), samples[k].y(), 0.f);
        flat_tree.knn(q, 6, nb);
        SampleValue& v = values[k];
        if (nb.empty()) continue;
        if (std::sqrt(nb.front().sq_distance) > 2 * a) {
          v.color = colored ? warp.colors[nb.front().index] : v.color;
          continue;  // beyond the copy: the smooth surface fills it
        }
        double wsum = 0, h = 0;
        Eigen::Vector3d n = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
        for (const Neighbor& m : nb) {
          const double w = 1.0 / (m.sq_distance + 1e-4 * double(a) * a);
          wsum += w;
          h += w * wl[m.index].z();
          n += w * nrm[m.index].cast<double>();
          if (colored) c += w * warp.colors[m.index].cast<double>();
        }
        v.h = float(h / wsum);
        const Vec3f nw = n.cast<float>();
        Vec3f nl(nw.dot(frame.u), nw.dot(frame.v), nw.dot(frame.w));
        if (nl.squaredNorm() == 0) nl = Vec3f::UnitZ();
        v.normal = nl.normalized();
        if (colored) v.color = (c / wsum).cast<float>();
        v.covered = true;
      }
      context_done = true;
      rep.method = FillMethod::Context;
      std::ostringstream why;
      why << "best geometry candidate score " << best.score;
      rep.reason = why.str();
    }
  }
  if (!context_done) rep.method = FillMethod::Smooth;

  // Lift the samples; drop those on existing points.
  for (std::size_t k = 0; k < samples.size(); ++k) {
    SampleValue& v = values[k];
    const float x = samples[k].x(), y = samples[k].y();
    if (!v.covered) {
      v.h = spline.height(x, y);
      const Eigen::Vector2f g = spline.gradient(x, y);
      v.normal = Vec3f(-g.x(), -g.y(), 1.f).normalized();
      if (context_done) ++rep.uncovered_samples;
    }
    const Vec3f world = frame.to_world(Vec3f(x, y, v.h));
    if (std::sqrt(s.tree->nearest(world).sq_distance) < options.min_existing_distance * a) continue;
    Vec3f nw = v.normal.x() * frame.u + v.normal.y() * frame.v + v.normal.z() * frame.w;
    if (nw.dot(frame.w) < 0) nw = -nw;
    out.positions.push_back(world);
    out.normals.push_back(nw.normalized());
    if (colored) {
      out.colors.push_back(v.color.cwiseMax(0.f).cwiseMin(1.f));
    }
  }
  if (colored && !context_done && !out.positions.empty()) {
    const HarmonicColors hc = harmonic_colors(band_pos, band_col, out.positions);
    out.colors = hc.colors;
    rep.color_cg_iterations = hc.iterations;
    rep.color_cg_residual = hc.residual;
  }
  rep.points_added = out.positions.size();
  rep.seconds = seconds_since(t0);
  return out;
}

std::vector<const Hole*> holes_to_fill(const HoleDetectionResult& holes,
                                       const std::vector<int>& ids) {
  std::vector<const Hole*> out;
  for (const Hole& h : holes.holes)
    if (ids.empty() || std::find(ids.begin(), ids.end(), h.id) != ids.end()) out.push_back(&h);
  return out;
}

}  // namespace

const char* fill_method_name(FillMethod method) {
  return method == FillMethod::Context ? "context" : "smooth";
}

FillResult fill_holes(const PointCloud& cloud, const HoleDetectionResult& holes,
                      const FillOptions& options) {
  const auto t0 = Clock::now();
  FillResult result;
  const std::vector<const Hole*> todo = holes_to_fill(holes, options.ids);
  for (int id : options.ids)
    SCANMEND_CHECK(std::any_of(holes.holes.begin(), holes.holes.end(),
                               [&](const Hole& h) { return h.id == id; }),
                   "fill_holes: no hole with id " + std::to_string(id));
  if (todo.empty() || cloud.size() < 8) {
    result.seconds = seconds_since(t0);
    return result;
  }
  ProgressReporter progress(options.progress, "fill", todo.size() + 1);
  Shared shared;
  build_shared(cloud, holes, shared);
  progress.step(1);
  std::vector<HoleOutput> outputs(todo.size());
  // Holes are independent (each reads the input only): one per thread, results per index.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(todo.size()); ++i)
    outputs[i] = fill_one(shared, *todo[i], options);
  for (HoleOutput& o : outputs) {
    PointCloud part;
    part.positions = std::move(o.positions);
    part.normals = std::move(o.normals);
    if (cloud.has_colors()) part.colors = std::move(o.colors);
    result.added_hole_id.insert(result.added_hole_id.end(), part.size(), o.report.hole_id);
    if (result.added.empty()) {
      result.added = std::move(part);
    } else {
      append_points(result.added, part);
    }
    result.holes.push_back(std::move(o.report));
  }
  progress.finish();
  result.seconds = seconds_since(t0);
  return result;
}

PointCloud filled_cloud(const PointCloud& input, const FillResult& fill) {
  PointCloud out = input;
  out.add_field("hole_id", ScalarType::Int32, -1.0);
  PointCloud tail = fill.added;
  if (!input.has_colors()) tail.colors.clear();
  ScalarField& ids = tail.add_field("hole_id", ScalarType::Int32, -1.0);
  for (std::size_t i = 0; i < fill.added_hole_id.size() && i < ids.values.size(); ++i)
    ids.values[i] = fill.added_hole_id[i];
  append_points(out, tail);
  return out;
}

CandidateRanking rank_hole_candidates(const PointCloud& cloud, const HoleDetectionResult& holes,
                                      int hole_id, const CandidateOptions& options) {
  const auto it = std::find_if(holes.holes.begin(), holes.holes.end(),
                               [&](const Hole& h) { return h.id == hole_id; });
  SCANMEND_CHECK(it != holes.holes.end(),
                 "rank_hole_candidates: no hole with id " + std::to_string(hole_id));
  Shared shared;
  build_shared(cloud, holes, shared);
  CandidateOptions co = options;
  co.progress = {};
  return rank_candidates(shared.cloud, shared.ctx, region_of(*it, shared.cloud), co);
}

}  // namespace scanmend
