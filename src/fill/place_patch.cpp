// Placing a source patch on a hole (paper §6.1): the initial alignment (the candidate's rotation
// and mirror, or centroid + oriented box + normal flip check for a hand-drawn region), ICP on
// the rim band (coloured ICP, Eq. 12, for the colour channel), then the user's adjustment.
#include <algorithm>
#include <cmath>
#include <string>

#include "fill_internal.h"
#include "scanmend/align/colored_icp.h"
#include "scanmend/align/initial_alignment.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/adjustment_transform.h"

namespace scanmend {

Eigen::Matrix4f adjustment_transform(const LocalFrame& frame, const PatchAdjustment& adjust) {
  Eigen::Matrix3f f;
  f << frame.u, frame.v, frame.w;  // columns: frame → world
  Eigen::Matrix3f m = Eigen::Matrix3f::Identity();
  if (adjust.mirror) m(1, 1) = -1;
  const double t = double(adjust.rotate_degrees) * 3.14159265358979323846 / 180.0;
  Eigen::Matrix3f rot = Eigen::Matrix3f::Identity();
  rot(0, 0) = float(std::cos(t)), rot(0, 1) = float(-std::sin(t));
  rot(1, 0) = float(std::sin(t)), rot(1, 1) = float(std::cos(t));
  const Eigen::Matrix3f a = f * (rot * m) * f.transpose();
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = a;
  out.topRightCorner<3, 1>() = frame.origin + f * adjust.translate - a * frame.origin;
  return out;
}

namespace fill_detail {
namespace {

ChosenPatch chosen(const Candidate& c, int rank) {
  ChosenPatch p;
  p.used = true;
  p.rank = rank;
  p.candidate = c;
  return p;
}

std::vector<Index> sorted_region(const std::vector<Index>& region) {
  std::vector<Index> out = region;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The source points and their initial source → hole transform, for either kind of source.
PlacedPatch initial_placement(const FillPreparation::Impl& s, const HoleSetup& h,
                              const std::vector<Candidate>& list, const PatchChoice& choice) {
  const PointCloud& cloud = s.cloud;
  PlacedPatch p;
  if (!choice.source_region.empty()) {
    p.source = sorted_region(choice.source_region);
    std::vector<Vec3f> pos(p.source.size()), nrm(p.source.size());
    for (std::size_t i = 0; i < p.source.size(); ++i) {
      pos[i] = cloud.positions[p.source[i]];
      nrm[i] = cloud.normals[p.source[i]];
    }
    // Centroid, principal frame and normal flip check onto the hole's context (the rim band).
    const InitialAlignmentResult ia = initial_alignment(pos, nrm, *h.band_tree, h.band_nrm);
    p.transform = ia.transformation;
    p.report.used = true;
    p.report.rank = -1;
    p.report.region_points = p.source.size();
    return p;
  }
  const Candidate& c = list[std::size_t(choice.candidate_rank)];
  p.report = chosen(c, choice.candidate_rank);
  const Index seed[1] = {c.center_index};
  // Geodesic limit: the disc's radius with room for curvature and the zig-zag of graph paths.
  p.source = sheet_component(s, seed, c.center, h.band_outer, c.frame.w, 1.4f * h.band_outer);
  p.transform = candidate_transform(c, h.select_frame);
  return p;
}

void apply_adjustment(const HoleSetup& h, const PatchAdjustment& adjust, PlacedPatch& p) {
  p.report.adjust = adjust;
  if (!adjust.is_identity())
    p.transform = adjustment_transform(h.select_frame, adjust) * p.transform;
  p.report.transform = p.transform;
}

}  // namespace

void check_patch_choice(const PatchChoice& choice, const std::vector<Candidate>& list,
                        std::size_t cloud_size, int hole_id, const char* channel) {
  const std::string where = std::string("fill: hole ") + std::to_string(hole_id) + ", " + channel;
  if (!choice.source_region.empty()) {
    for (Index i : choice.source_region)
      SCANMEND_CHECK(i < cloud_size, where + " source region: point index " + std::to_string(i) +
                                         " out of range (cloud has " + std::to_string(cloud_size) +
                                         " points)");
    SCANMEND_CHECK(sorted_region(choice.source_region).size() >= 3,
                   where + " source region: fewer than 3 points");
    return;
  }
  SCANMEND_CHECK(choice.candidate_rank >= 0, where + ": negative candidate rank");
  // Rank 0 is the automatic choice: an empty list then means the smooth fallback.
  SCANMEND_CHECK(choice.candidate_rank == 0 || std::size_t(choice.candidate_rank) < list.size(),
                 where + ": candidate rank " + std::to_string(choice.candidate_rank) +
                     " out of range (" + std::to_string(list.size()) + " candidates)");
}

namespace {

// Refines the copy's placement by `registration` (ICP or coloured ICP, run with `options`) and
// keeps the refinement when it held: enough overlap, and the copy stayed near where the
// selector put it (FillOptions::max_icp_shift). Otherwise the placement it started from stays,
// and the same registration run for no iteration says how that one meets the rim, so that the
// report and the band-fitness gate describe the placement that is used.
template <class Options, class Registration>
void refine_placement(const Options& options, const Registration& registration,
                      std::span<const Vec3f> source, float radius, float max_shift,
                      PlacedPatch& p) {
  const auto run = [&](int iterations) {
    Options o = options;
    o.convergence.max_iterations = iterations;
    return registration(o);
  };
  const RegistrationResult reg = run(options.convergence.max_iterations);
  const Vec3f c = centroid(source);
  const Vec3f from = (p.transform * c.homogeneous()).head<3>();
  const Vec3f to = (reg.transformation * c.homogeneous()).head<3>();
  p.report.shift = (to - from).norm() / std::max(radius, 1e-30f);
  p.report.refined =
      reg.fitness >= 0.3 && std::isfinite(reg.inlier_rmse) && p.report.shift <= max_shift;
  const RegistrationResult kept = p.report.refined ? reg : run(0);
  p.report.fitness = kept.fitness;
  p.report.rmse = kept.inlier_rmse;
  p.report.color_rmse = kept.color_rmse;
  p.report.iterations = kept.iterations;
  if (p.report.refined) p.transform = reg.transformation;
}

}  // namespace

PlacedPatch place_geometry(const FillPreparation::Impl& s, const HoleSetup& h,
                           const CandidateRanking& ranking, const PatchChoice& choice,
                           const FillOptions& options) {
  PlacedPatch p = initial_placement(s, h, ranking.geometry, choice);
  std::vector<Vec3f> src_pos(p.source.size());
  for (std::size_t i = 0; i < p.source.size(); ++i)
    src_pos[i] = s.cloud.positions[p.source[i]];
  // Refine on the copied points that land in the rim band, against the band's points.
  const std::vector<Vec3f> moved = transform_points(p.transform, src_pos);
  std::vector<Vec3f> icp_src;
  for (std::size_t i = 0; i < p.source.size(); ++i)
    if (h.in_band(moved[i], s.spacing)) icp_src.push_back(src_pos[i]);
  IcpOptions io = options.icp;
  if (!std::isfinite(io.max_correspondence_distance))
    io.max_correspondence_distance = std::max(2 * s.spacing, 0.25f * h.r_max);
  if (icp_src.size() >= 6)
    refine_placement(
        io,
        [&](const IcpOptions& o) { return icp(icp_src, *h.band_tree, p.transform, o, h.band_nrm); },
        src_pos, h.r_max, options.max_icp_shift, p);
  apply_adjustment(h, choice.adjust, p);
  return p;
}

PlacedPatch place_color(const FillPreparation::Impl& s, const HoleSetup& h,
                        const CandidateRanking& ranking, const PatchChoice& choice,
                        const FillOptions& options) {
  PlacedPatch p = initial_placement(s, h, ranking.color, choice);
  std::vector<Vec3f> cpos(p.source.size()), ccol(p.source.size());
  for (std::size_t i = 0; i < p.source.size(); ++i) {
    cpos[i] = s.cloud.positions[p.source[i]];
    ccol[i] = s.cloud.colors[p.source[i]];
  }
  const std::vector<Vec3f> moved = transform_points(p.transform, cpos);
  std::vector<Vec3f> bs, bc;
  for (std::size_t i = 0; i < p.source.size(); ++i)
    if (h.in_band(moved[i], s.spacing)) bs.push_back(cpos[i]), bc.push_back(ccol[i]);
  if (bs.size() >= 6) {
    ColoredIcpOptions co;
    co.max_correspondence_distance = std::max(4 * s.spacing, 0.5f * h.r_max);
    co.trim_fraction = 0.9f;
    refine_placement(
        co,
        [&](const ColoredIcpOptions& o) {
          return colored_icp(bs, bc, h.band_pos, h.band_col, p.transform, o);
        },
        cpos, h.r_max, options.max_icp_shift, p);
  }
  apply_adjustment(h, choice.adjust, p);
  return p;
}

}  // namespace fill_detail
}  // namespace scanmend
