#include "scanmend/fill/patch_preview.h"

#include "fill_internal.h"
#include "scanmend/align/rigid_transform.h"
#include "scanmend/core/error.h"

namespace scanmend {

PatchPreview preview_patch(const FillPreparation& prep, const HoleChoice& choice,
                           const FillOptions& options) {
  using namespace fill_detail;
  const FillPreparation::Impl& s = prep.impl();
  const Hole& hole = prep.hole(choice.hole_id);
  const std::shared_ptr<const CandidateRanking> ranking = s.ranking(hole, options.candidates);
  check_patch_choice(choice.geometry, ranking->geometry, s.cloud.size(), hole.id, "geometry");
  SCANMEND_CHECK(!choice.geometry.source_region.empty() || !ranking->geometry.empty(),
                 "preview_patch: hole " + std::to_string(hole.id) +
                     " has no candidate patch; draw a source region");
  HoleSetup h;
  setup_hole(s, hole, ranking.get(), options, h);
  const PlacedPatch placed = place_geometry(s, h, *ranking, choice.geometry, options);

  PatchPreview out;
  out.hole_id = hole.id;
  out.transform = placed.transform;
  out.source_indices = placed.source;
  out.icp_fitness = float(placed.report.fitness);
  std::vector<Vec3f> pos(placed.source.size()), nrm(placed.source.size());
  for (std::size_t i = 0; i < placed.source.size(); ++i) {
    pos[i] = s.cloud.positions[placed.source[i]];
    nrm[i] = s.cloud.normals[placed.source[i]];
  }
  out.patch.positions = transform_points(placed.transform, pos);
  out.patch.normals = transform_normals(placed.transform, nrm);
  if (s.cloud.has_colors())
    for (Index i : placed.source)
      out.patch.colors.push_back(s.cloud.colors[i]);
  return out;
}

}  // namespace scanmend
