#include "scanmend/fill/fill_report_json.h"

namespace scanmend {
namespace {

nlohmann::json vec(const Vec3f& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json patch_to_json(const ChosenPatch& p, const PointCloud& cloud) {
  if (!p.used) return nullptr;
  nlohmann::json j;
  if (p.rank >= 0) {
    j = candidate_to_json(p.candidate, cloud);
  } else {
    j["region_points"] = p.region_points;
  }
  j["rank"] = p.rank;
  if (!p.adjust.is_identity())
    j["adjust"] = {{"mirror", p.adjust.mirror},
                   {"rotate_degrees", p.adjust.rotate_degrees},
                   {"translate", vec(p.adjust.translate)}};
  nlohmann::json t = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    t.push_back({p.transform(r, 0), p.transform(r, 1), p.transform(r, 2), p.transform(r, 3)});
  j["transform"] = t;
  j["icp"] = {{"fitness", p.fitness},       {"rmse", p.rmse},   {"color_rmse", p.color_rmse},
              {"iterations", p.iterations}, {"shift", p.shift}, {"refined", p.refined}};
  return j;
}

nlohmann::json candidates_to_json(const std::vector<Candidate>& list, const PointCloud& cloud) {
  nlohmann::json a = nlohmann::json::array();
  for (const Candidate& c : list)
    a.push_back(candidate_to_json(c, cloud));
  return a;
}

/// null when no synthesis was considered: the colour was copied, the scan has none, or
/// FillOptions::color_synthesis_margin is 0.
nlohmann::json synthesis_to_json(const ColorSynthesisReport& c) {
  if (!c.tried) return nullptr;
  return {{"chosen", c.chosen},
          {"trials", c.trials},
          {"foreign_share", c.foreign_share},
          {"harmonic_de", c.harmonic_de},
          {"synthesized_de", c.synthesized_de},
          {"grid", {c.grid_width, c.grid_height}},
          {"cell", c.cell},
          {"points", c.points},
          {"seconds", c.seconds}};
}

}  // namespace

nlohmann::json candidate_to_json(const Candidate& c, const PointCloud& cloud) {
  return {{"center", vec(c.center)},
          {"center_index", cloud.source_index_of(c.center_index)},
          {"rotation_deg", c.rotation * 15},
          {"mirrored", c.mirrored},
          {"score", c.score},
          {"signature_similarity", c.signature_similarity},
          {"dense_distance", std::isfinite(c.dense_distance) ? nlohmann::json(c.dense_distance)
                                                             : nlohmann::json(nullptr)},
          {"patch_points", c.patch_points}};
}

nlohmann::json ranking_to_json(const CandidateRanking& r, int hole_id, const PointCloud& cloud) {
  return {{"hole", hole_id},
          {"context_radius", r.context_radius},
          {"spacing", r.spacing},
          {"coarse_cell", r.coarse_cell},
          {"hole_context_points", r.hole_context_points},
          {"centers", r.centers},
          {"evaluated", r.evaluated},
          {"rejected",
           {{"excluded", r.rejected_excluded},
            {"sparse", r.rejected_sparse},
            {"fold", r.rejected_fold}}},
          {"seconds", r.seconds},
          {"geometry", candidates_to_json(r.geometry, cloud)},
          {"color", candidates_to_json(r.color, cloud)}};
}

nlohmann::json fill_report_to_json(const FillResult& result, const PointCloud& cloud) {
  nlohmann::json holes = nlohmann::json::array();
  for (const HoleFillReport& h : result.holes)
    holes.push_back(
        {{"id", h.hole_id},
         {"method", fill_method_name(h.method)},
         {"reason", h.reason},
         {"geometry_patch", patch_to_json(h.geometry, cloud)},
         {"color_patch", patch_to_json(h.color, cloud)},
         {"top_geometry", candidates_to_json(h.top_geometry, cloud)},
         {"top_color", candidates_to_json(h.top_color, cloud)},
         {"cg", {{"iterations", h.cg_iterations}, {"residual", h.cg_residual}}},
         {"color_cg", {{"iterations", h.color_cg_iterations}, {"residual", h.color_cg_residual}}},
         {"band_points", h.band_points},
         {"copied_points", h.copied_points},
         {"uncovered_samples", h.uncovered_samples},
         {"sample_spacing", h.sample_spacing},
         {"points_added", h.points_added},
         {"rounds", h.rounds},
         {"remainder_patches", h.remainder_patches},
         {"remainder_points", h.remainder_points},
         {"replaced_points", h.replaced_points},
         {"remainder_seconds", h.remainder_seconds},
         {"on_lattice", h.on_lattice},
         {"depth_step", h.depth_step},
         {"rim_roughness", h.rim_roughness},
         {"noise_sigma", h.noise_sigma},
         {"warp_roughening", h.warp_roughening},
         {"color_synthesis", synthesis_to_json(h.color_synthesis)},
         {"seconds", h.seconds}});
  return {{"points_added", result.added.size()}, {"seconds", result.seconds}, {"holes", holes}};
}

}  // namespace scanmend
