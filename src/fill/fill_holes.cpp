#include "scanmend/fill/fill_holes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <sstream>

#include "fill_internal.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/smooth_fill.h"

namespace scanmend {
namespace {

using namespace fill_detail;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool same_candidate(const Candidate& a, const Candidate& b) {
  return a.center_index == b.center_index && a.rotation == b.rotation && a.mirrored == b.mirrored;
}

/// The colour of each geometry source point (§5.2.2: colour may come from another patch than
/// the geometry). Without a colour choice, the best colour candidate; when that is the geometry
/// candidate itself (or there is none), the copied points keep their own colours.
std::vector<Vec3f> copy_colors(const FillPreparation::Impl& s, const HoleSetup& h,
                               const CandidateRanking& ranking, const PlacedPatch& geometry,
                               const PatchChoice* choice, const FillOptions& options,
                               HoleFillReport& rep) {
  const PointCloud& cloud = s.cloud;
  std::vector<Vec3f> out(geometry.source.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = cloud.colors[geometry.source[i]];
  const PatchChoice automatic;
  const bool region = choice && !choice->source_region.empty();
  const bool by_hand =
      choice && (region || choice->candidate_rank != 0 || !choice->adjust.is_identity());
  // No colour candidate, or the best one is the geometry's own patch: the copied points keep
  // their colours (and follow the geometry's adjustment).
  if ((!region && ranking.color.empty()) ||
      (!by_hand && geometry.report.rank >= 0 &&
       same_candidate(ranking.color.front(), geometry.report.candidate))) {
    rep.color = rep.geometry;
    return out;
  }
  const PlacedPatch c = place_color(s, h, ranking, by_hand ? *choice : automatic, options);
  rep.color = c.report;
  if (c.source.empty()) return out;
  std::vector<Vec3f> cpos(c.source.size()), src_pos(geometry.source.size());
  for (std::size_t i = 0; i < c.source.size(); ++i)
    cpos[i] = cloud.positions[c.source[i]];
  for (std::size_t i = 0; i < src_pos.size(); ++i)
    src_pos[i] = cloud.positions[geometry.source[i]];
  const std::vector<Vec3f> cmoved = transform_points(c.transform, cpos);
  const std::vector<Vec3f> copied = transform_points(geometry.transform, src_pos);
  const KdTree ctree(cmoved);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = cloud.colors[c.source[ctree.nearest(copied[i]).index]];
  return out;
}

/// The colour gate (FillOptions::min_color_similarity): without a colour choice, the best colour
/// candidate matches its rim annulus too poorly to be copied, and the new points' colours are
/// harmonic from the rim instead.
bool color_gated(const FillPreparation::Impl& s, const CandidateRanking& ranking,
                 const PatchChoice* color_choice, const FillOptions& options) {
  return s.cloud.has_colors() && !color_choice && !ranking.color.empty() &&
         ranking.color.front().score < options.min_color_similarity;
}

void say_color_gated(std::ostream& why, const CandidateRanking& ranking,
                     const FillOptions& options) {
  why << "colour harmonic from the rim (best colour candidate score " << ranking.color.front().score
      << " below " << options.min_color_similarity << ")";
}

/// Blends harmonic colours into the colour of the nearest input point over `reach` from the
/// input (weight 1 − distance / reach): the harmonic solve averages the rim's colours a spacing
/// inside it, and a textured rim's pattern stops at the seam (docs/fill.md, "Session 11: the
/// rim's texture continues").
void continue_rim_texture(const FillPreparation::Impl& s, float reach, HoleOutput& out) {
  if (!(reach > 0) || out.colors.size() != out.positions.size()) return;
  for (std::size_t i = 0; i < out.positions.size(); ++i) {
    const Neighbor q = s.tree->nearest(out.positions[i]);
    const float w = 1.f - std::sqrt(q.sq_distance) / reach;
    if (w > 0) out.colors[i] = w * s.cloud.colors[q.index] + (1.f - w) * out.colors[i];
  }
}

/// Lifts the samples to the copy's heights (or the thin-plate spline's where the copy did not
/// reach, or for the smooth method) and drops those on existing points.
/// `smooth_geometry`: the spline's heights everywhere, the copy's colours kept (a quantised depth
/// frame, HoleSetup::depth_step).
void lift_samples(const FillPreparation::Impl& s, const HoleSetup& h,
                  std::vector<SampleValue>& values, bool context_done, bool harmonic_color,
                  bool smooth_geometry, const FillOptions& options, HoleOutput& out) {
  HoleFillReport& rep = out.report;
  const bool colored = s.cloud.has_colors();
  const ThinPlateSpline& spline =
      !context_done && h.slope_spline && !smooth_geometry ? *h.slope_spline : h.spline;
  const LocalFrame& frame = h.frame;
  for (std::size_t k = 0; k < h.samples.size(); ++k) {
    SampleValue& v = values[k];
    const float x = h.samples[k].x(), y = h.samples[k].y();
    if (!v.covered || smooth_geometry) {
      v.h = spline.height(x, y);
      const Eigen::Vector2f g = spline.gradient(x, y);
      v.normal = Vec3f(-g.x(), -g.y(), 1.f).normalized();
      if (context_done && !v.covered) ++rep.uncovered_samples;
    }
    const Vec3f world = frame.to_world(Vec3f(x, y, v.h));
    if (std::sqrt(s.tree->nearest(world).sq_distance) <
        options.min_existing_distance * h.sample_spacing)
      continue;
    Vec3f nw = v.normal.x() * frame.u + v.normal.y() * frame.v + v.normal.z() * frame.w;
    if (nw.dot(frame.w) < 0) nw = -nw;
    out.positions.push_back(world);
    out.normals.push_back(nw.normalized());
    if (colored) out.colors.push_back(v.color.cwiseMax(0.f).cwiseMin(1.f));
  }
  if (colored && (!context_done || harmonic_color) && !out.positions.empty()) {
    // The band holds only the sheet facing the rim's mean normal; the rim points turned away
    // from it (a hole over a crease) are the nearest known colours of the samples beside them,
    // and without them those samples take colours from across the hole (bunny_photo hole 2:
    // mean ΔE 5.40 -> 3.85, docs/fill.md).
    std::vector<Vec3f> fixed_pos = h.band_pos, fixed_col = h.band_col;
    for (Index i : h.hole->boundary)
      if (!std::binary_search(h.band.begin(), h.band.end(), i)) {
        fixed_pos.push_back(s.cloud.positions[i]);
        fixed_col.push_back(s.cloud.colors[i]);
      }
    const HarmonicColors hc = harmonic_colors(fixed_pos, fixed_col, out.positions);
    out.colors = hc.colors;
    rep.color_cg_iterations = hc.iterations;
    rep.color_cg_residual = hc.residual;
  }
}

// The context fill of one hole (§6): places the geometry candidate (or region), copies its
// colours, warps and resamples it into `values`. False, with the reason in `rep`, when the copy
// is refused (its rim band misses the hole's, it does not reach or surround the hole); the
// caller then fills smoothly.
bool copy_context(const FillPreparation::Impl& s, const HoleSetup& h,
                  const CandidateRanking& ranking, const PatchChoice& geometry_choice,
                  const PatchChoice* color_choice, bool by_hand, const FillOptions& options,
                  HoleFillReport& rep, std::vector<SampleValue>& values, bool& harmonic_color) {
  const PlacedPatch geometry = place_geometry(s, h, ranking, geometry_choice, options);
  rep.geometry = geometry.report;
  // The paper's premise is a source whose context matches the hole's; ICP's fitness says how
  // much of the copied band found the rim band (docs/fill.md "Session 7: copies that do not meet
  // their rim").
  if (!by_hand && geometry.report.fitness < options.min_band_fitness) {
    std::ostringstream why;
    why << "the copied patch's rim band meets the hole's on "
        << std::lround(100 * geometry.report.fitness) << " % of its points (below "
        << std::lround(100 * options.min_band_fitness) << " %)";
    rep.reason = why.str();
    rep.geometry.used = false;
    return false;
  }
  const bool colored = s.cloud.has_colors();
  std::vector<Vec3f> colors;
  harmonic_color = color_gated(s, ranking, color_choice, options);
  if (harmonic_color) {
    // The warp still needs per-point colours; the harmonic solve replaces them below.
    for (Index i : geometry.source)
      colors.push_back(s.cloud.colors[i]);
  } else if (colored) {
    colors = copy_colors(s, h, ranking, geometry, color_choice, options, rep);
  }
  if (!copy_fill(s, h, geometry, colors, by_hand, options, rep, values)) {
    rep.geometry.used = false;
    rep.color = {};
    return false;
  }
  std::ostringstream why;
  if (!geometry_choice.source_region.empty()) {
    why << "hand-drawn source region of " << geometry.report.region_points << " points";
  } else {
    why << (by_hand ? "chosen" : "best") << " geometry candidate (rank "
        << geometry_choice.candidate_rank << ") score " << geometry.report.candidate.score;
  }
  if (harmonic_color) {
    why << "; ";
    say_color_gated(why, ranking, options);
  }
  rep.reason = why.str();
  return true;
}

/// The hole's method: its own choice's, else the request's.
FillMethod method_of(const HoleChoice* choice, const FillOptions& options) {
  return choice && choice->method ? *choice->method : options.method;
}

HoleOutput fill_one(const FillPreparation::Impl& s, const Hole& hole, const HoleChoice* choice,
                    const FillOptions& options) {
  const auto t0 = Clock::now();
  HoleOutput out;
  HoleFillReport& rep = out.report;
  rep.hole_id = hole.id;
  const bool colored = s.cloud.has_colors();
  const FillMethod method = method_of(choice, options);
  const PatchChoice automatic;
  const PatchChoice& geometry_choice = choice ? choice->geometry : automatic;
  const PatchChoice* color_choice = choice && choice->color && colored ? &*choice->color : nullptr;

  // Selection first: its hole frame is the frame the candidate transforms map into.
  std::shared_ptr<const CandidateRanking> ranking;
  if (method == FillMethod::Context) {
    ranking = s.ranking(hole, options.candidates);
    rep.top_geometry = ranking->geometry;
    rep.top_color = ranking->color;
    check_patch_choice(geometry_choice, ranking->geometry, s.cloud.size(), hole.id, "geometry");
    if (color_choice)
      check_patch_choice(*color_choice, ranking->color, s.cloud.size(), hole.id, "colour");
  }
  HoleSetup h;
  setup_hole(s, hole, ranking.get(), options, h);
  rep.band_points = h.band.size();
  rep.sample_spacing = h.sample_spacing;

  std::vector<SampleValue> values(h.samples.size());
  bool context_done = false, harmonic_color = false;
  const bool by_hand = !geometry_choice.source_region.empty() ||
                       geometry_choice.candidate_rank != 0 || !geometry_choice.adjust.is_identity();
  if (method == FillMethod::Smooth) {
    rep.reason = "smooth method requested";
  } else if (geometry_choice.source_region.empty() && ranking->geometry.empty()) {
    std::ostringstream why;
    why << "no candidate patch (" << ranking->centers
        << " centres; rejected: " << ranking->rejected_excluded << " near holes, "
        << ranking->rejected_sparse << " sparse, " << ranking->rejected_fold << " folded)";
    rep.reason = why.str();
  } else if (!by_hand && ranking->geometry.front().score < options.min_similarity) {
    std::ostringstream why;
    why << "best candidate score " << ranking->geometry.front().score << " below minimum "
        << options.min_similarity;
    rep.reason = why.str();
  } else if (!by_hand && h.depth_step > 0 &&
             (!s.cloud.has_colors() || color_gated(s, *ranking, color_choice, options))) {
    // A quantised frame's geometry is its smooth surface (HoleSetup::depth_step): a copy would
    // give nothing, its colour being gated or absent.
    std::ostringstream why;
    if (s.cloud.has_colors()) {
      say_color_gated(why, *ranking, options);
    } else {
      why << "no colour to copy";
    }
    rep.reason = why.str();
  } else {
    context_done = copy_context(s, h, *ranking, geometry_choice, color_choice, by_hand, options,
                                rep, values, harmonic_color);
  }
  rep.depth_step = h.depth_step;
  // On a quantised depth frame a copy's heights are another place's steps (HoleSetup::
  // depth_step): the smooth surface is the geometry, unless the user chose the patch, and a copy
  // whose colour was gated too gives nothing.
  const bool smooth_geometry = h.depth_step > 0 && !by_hand;
  if (h.depth_step > 0) {
    std::ostringstream why;
    why << rep.reason << "; depth frame quantised in steps of " << std::setprecision(2)
        << h.depth_step << " spacings: ";
    if (smooth_geometry) {
      const bool copied_color = context_done && s.cloud.has_colors() && !harmonic_color;
      why << "the geometry is the rim's smoothed surface on its depth levels"
          << (copied_color ? ", the colour the copy's" : "");
      context_done = copied_color;
    } else {
      why << "the new points lie on its depth levels";
    }
    rep.reason = why.str();
  }
  rep.method = context_done ? FillMethod::Context : FillMethod::Smooth;
  lift_samples(s, h, values, context_done, harmonic_color, smooth_geometry, options, out);
  const auto t_remainder = Clock::now();
  cover_remainder(s, h, options, out);
  rep.remainder_seconds = seconds_since(t_remainder);
  if (s.cloud.has_colors() && (!context_done || harmonic_color)) {
    synthesize_hole_colors(s, h, options, out);
    // After the synthesis too: its patches match the rim's pattern, not each rim point's colour.
    continue_rim_texture(s, options.rim_texture_spacings * s.spacing, out);
    const ColorSynthesisReport& cs = rep.color_synthesis;
    if (cs.chosen) {
      std::ostringstream why;
      why << rep.reason << (rep.reason.empty() ? "" : "; ")
          << "colour synthesized from the context (held-out ΔE " << std::setprecision(3)
          << cs.synthesized_de << " against harmonic " << cs.harmonic_de << ")";
      rep.reason = why.str();
    }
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

bool has_hole(const HoleDetectionResult& holes, int id) {
  return std::any_of(holes.holes.begin(), holes.holes.end(),
                     [&](const Hole& h) { return h.id == id; });
}

// What can be checked without a ranking: ids and choices name holes, once each, and region
// indices lie in the cloud. Ranks are checked against each hole's ranking in fill_one.
void check_request(const HoleDetectionResult& holes, std::size_t cloud_size,
                   const FillOptions& options) {
  for (int id : options.ids)
    SCANMEND_CHECK(has_hole(holes, id), "fill_holes: no hole with id " + std::to_string(id));
  for (std::size_t i = 0; i < options.choices.size(); ++i) {
    const HoleChoice& c = options.choices[i];
    SCANMEND_CHECK(
        has_hole(holes, c.hole_id),
        "fill_holes: a choice names hole " + std::to_string(c.hole_id) + ", which does not exist");
    for (std::size_t j = 0; j < i; ++j)
      SCANMEND_CHECK(options.choices[j].hole_id != c.hole_id,
                     "fill_holes: two choices for hole " + std::to_string(c.hole_id));
    if (!c.geometry.source_region.empty())
      check_patch_choice(c.geometry, {}, cloud_size, c.hole_id, "geometry");
    if (c.color && !c.color->source_region.empty())
      check_patch_choice(*c.color, {}, cloud_size, c.hole_id, "colour");
  }
}

const HoleChoice* choice_for(const FillOptions& options, int hole_id) {
  for (const HoleChoice& c : options.choices)
    if (c.hole_id == hole_id) return &c;
  return nullptr;
}

}  // namespace

const char* fill_method_name(FillMethod method) {
  return method == FillMethod::Context ? "context" : "smooth";
}

FillResult fill_holes(const FillPreparation& prep, const FillOptions& options) {
  const auto t0 = Clock::now();
  const FillPreparation::Impl& s = prep.impl();
  const HoleDetectionResult& holes = prep.holes();
  check_request(holes, s.cloud.size(), options);
  FillResult result;
  const std::vector<const Hole*> todo = holes_to_fill(holes, options.ids);
  if (todo.empty() || s.cloud.size() < 8) {
    result.seconds = seconds_since(t0);
    return result;
  }
  // The candidate rankings first, one hole at a time with every thread on it: a ranking holds
  // its cover and, for a large patch, a coarse copy of the cloud with its own kd-tree and graph
  // (docs/select.md), and two at once were the fill's peak memory (three small holes on a 4 M
  // scan: see docs/select.md, "Small holes on large scans"). The prepared rankings are cached
  // and deterministic, so the fills below read the same ones; an error is left for its hole's
  // fill to raise in hole order.
  std::vector<const Hole*> to_rank;
  for (const Hole* hole : todo)
    if (method_of(choice_for(options, hole->id), options) == FillMethod::Context)
      to_rank.push_back(hole);
  ProgressReporter ranking_progress(options.progress, "fill select", to_rank.size());
  for (std::size_t k = 0; k < to_rank.size(); ++k) {
    try {
      s.ranking(*to_rank[k], options.candidates);
    } catch (...) {
    }
    ranking_progress.step(k + 1);
  }
  ranking_progress.finish();
  ProgressReporter progress(options.progress, "fill", todo.size());
  std::vector<HoleOutput> outputs(todo.size());
  std::vector<std::exception_ptr> errors(todo.size());
  // Holes are independent (each reads the input only): one per thread, results per index; an
  // error (a choice out of range) is rethrown after the loop, the first in hole order.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(todo.size()); ++i) {
    try {
      outputs[i] = fill_one(s, *todo[i], choice_for(options, todo[i]->id), options);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  // A depth frame's new points on its pixel lattice, hole by hole in order (a pixel two holes'
  // fills cover goes to the first).
  if (options.depth_frame_lattice && s.frame) {
    std::vector<char> claimed(s.frame->pixels.size(), 0);
    for (HoleOutput& o : outputs)
      resample_on_lattice(*s.frame, claimed, o);
  }
  // The scan's noise, then a quantised frame's depth levels: on a frame, along the rays of the
  // pixels just chosen.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(todo.size()); ++i) {
    match_scan_noise(s, *todo[i], options, outputs[i]);
    // The frame's quantisation, after its noise: the depths the sensor would have stored.
    HoleOutput& o = outputs[i];
    if (o.report.depth_step > 0)
      snap_to_depth_levels(s.depth_levels, kMaxDepthStepSpacings * o.report.sample_spacing, o);
  }
  for (HoleOutput& o : outputs) {
    PointCloud part;
    part.positions = std::move(o.positions);
    part.normals = std::move(o.normals);
    if (s.cloud.has_colors()) part.colors = std::move(o.colors);
    result.added_hole_id.insert(result.added_hole_id.end(), part.size(), o.report.hole_id);
    if (result.added.empty()) {
      result.added = std::move(part);
    } else {
      append_points(result.added, part);
    }
    result.holes.push_back(std::move(o.report));
  }
  if (!result.added.empty()) result.input_normals = prep.oriented().normals;
  progress.finish();
  result.seconds = seconds_since(t0);
  return result;
}

FillResult fill_holes(const PointCloud& cloud, const HoleDetectionResult& holes,
                      const FillOptions& options) {
  const auto t0 = Clock::now();
  check_request(holes, cloud.size(), options);
  if (holes_to_fill(holes, options.ids).empty() || cloud.size() < 8) {
    FillResult empty;
    empty.seconds = seconds_since(t0);
    return empty;
  }
  const std::shared_ptr<const FillPreparation> prep = prepare_fill(cloud, holes, options);
  FillResult result = fill_holes(*prep, options);
  result.seconds = seconds_since(t0);
  return result;
}

PointCloud filled_cloud(const PointCloud& input, const FillResult& fill) {
  PointCloud out = input;
  out.add_field("hole_id", ScalarType::Int32, -1.0);
  PointCloud tail = fill.added;
  if (!input.has_colors()) tail.colors.clear();
  const bool known = fill.input_normals.size() == input.size();
  if (!input.has_normals() && known && tail.has_normals()) {
    out.normals = fill.input_normals;
  } else if (input.has_normals() && known) {
    // The preparation may have turned the file's normals over (docs/fill.md step 1); the new
    // points then follow the file's side, not the preparation's.
    std::size_t away = 0;
    for (std::size_t i = 0; i < input.size(); ++i)
      away += input.normals[i].dot(fill.input_normals[i]) < 0;
    if (2 * away > input.size())
      for (Vec3f& n : tail.normals)
        n = -n;
  }
  ScalarField& ids = tail.add_field("hole_id", ScalarType::Int32, -1.0);
  for (std::size_t i = 0; i < fill.added_hole_id.size() && i < ids.values.size(); ++i)
    ids.values[i] = fill.added_hole_id[i];
  append_points(out, tail);
  return out;
}

CandidateRanking rank_hole_candidates(const PointCloud& cloud, const HoleDetectionResult& holes,
                                      int hole_id, const CandidateOptions& options) {
  SCANMEND_CHECK(has_hole(holes, hole_id),
                 "rank_hole_candidates: no hole with id " + std::to_string(hole_id));
  const std::shared_ptr<const FillPreparation> prep = prepare_fill(cloud, holes);
  return rank_hole_candidates(*prep, hole_id, options);
}

}  // namespace scanmend
