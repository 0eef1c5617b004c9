// The fill endpoints: candidates, preview (§6.1: the copied patch after the automatic alignment
// and the user's adjustment, before the warp), apply, undo/redo, the added points and save.
#include <charconv>

#include "http_error.h"
#include "scanmend/core/error.h"
#include "scanmend/fill/fill_report_json.h"
#include "scanmend/fill/patch_preview.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"
#include "scanmend/serve/serve_app.h"

namespace scanmend {

using nlohmann::json;
using serve_detail::bad_request;
using serve_detail::HttpError;

namespace {

int parse_int(std::string_view text, const std::string& what) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    throw bad_request(what + " must be an integer, not \"" + std::string(text) + "\"");
  return value;
}

json candidates_json(const std::vector<Candidate>& list, std::size_t top, const PointCloud& cloud) {
  json a = json::array();
  for (std::size_t k = 0; k < list.size() && k < top; ++k) {
    json c = candidate_to_json(list[k], cloud);
    c["rank"] = k;
    c["rotation"] = list[k].rotation * 15;  // degrees, like rotate_degrees
    a.push_back(std::move(c));
  }
  return a;
}

}  // namespace

HttpResponse ServeApp::get_candidates(std::string_view id_text, const HttpRequest& request) {
  const int hole_id = parse_int(id_text, "the hole id");
  std::size_t top = 8;
  if (const std::string* t = request.query_value("top")) {
    const int k = parse_int(*t, "top");
    if (k < 1) throw bad_request("top must be at least 1");
    top = std::size_t(k);
  }
  const CandidateRanking r = ranking(hole_id);
  return serve_detail::json_response({{"hole_id", hole_id},
                                      {"context_radius", r.context_radius},
                                      {"geometry", candidates_json(r.geometry, top, cloud_)},
                                      {"color", candidates_json(r.color, top, cloud_)}});
}

HttpResponse ServeApp::post_preview(const HttpRequest& request) {
  const HoleChoice choice = parse_choice(request.body, true);
  const PatchPreview p = preview_patch(*prep_, choice, options_.fill);
  json transform = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      transform.push_back(p.transform(r, c));
  json source = json::array();
  for (Index i : p.source_indices)
    source.push_back(index_map_.to_file(i));
  const json pts = serve_detail::points_json(p.patch);
  return serve_detail::json_response({{"hole_id", p.hole_id},
                                      {"transform", std::move(transform)},
                                      {"positions", pts["positions"]},
                                      {"colors", pts["colors"]},
                                      {"source_indices", std::move(source)}});
}

HttpResponse ServeApp::post_apply(const HttpRequest& request) {
  const HoleChoice choice = parse_choice(request.body, false);
  FillOptions o = options_.fill;
  o.ids = {choice.hole_id};
  o.choices = {choice};
  FillResult result;
  try {
    result = fill_holes(*prep_, o);
  } catch (const std::exception& e) {
    throw HttpError(500, "filling hole " + std::to_string(choice.hole_id) + " failed: " + e.what());
  }
  if (result.holes.size() != 1)
    throw HttpError(500, "filling hole " + std::to_string(choice.hole_id) + " gave no report");
  auto fill = std::make_shared<AppliedFill>();
  fill->choice = choice;
  fill->report = result.holes.front();
  fill->added = std::move(result.added);
  history_.apply(fill);
  return serve_detail::json_response({{"hole_id", choice.hole_id},
                                      {"method", fill_method_name(fill->report.method)},
                                      {"reason", fill->report.reason},
                                      {"points_added", fill->added.size()},
                                      {"added", serve_detail::points_json(fill->added)},
                                      {"state", state_json()}});
}

HttpResponse ServeApp::post_undo() {
  if (!history_.undo()) throw HttpError(409, "nothing to undo");
  return serve_detail::json_response({{"state", state_json()}});
}

HttpResponse ServeApp::post_redo() {
  if (!history_.redo()) throw HttpError(409, "nothing to redo");
  return serve_detail::json_response({{"state", state_json()}});
}

HttpResponse ServeApp::get_added() const {
  const FillResult f = combined_fill();
  json j = serve_detail::points_json(f.added);
  j["hole_ids"] = f.added_hole_id;
  return serve_detail::json_response(j);
}

HttpResponse ServeApp::post_save() {
  if (options_.output.empty())
    throw HttpError(409, "no --output given: start scanmend serve with --output OUT.ply to save");
  const PointCloud out = repaired();
  PlyWriteOptions wo;
  wo.comments = options_.ply_comments;
  wo.comments.push_back(kRepairedPlyComment);
  write_ply(options_.output, out, wo);
  write_file_atomically(options_.plan_output, plan_to_json(plan(), index_map_).dump(2) + "\n");
  return serve_detail::json_response({{"output", options_.output.string()},
                                      {"plan", options_.plan_output.string()},
                                      {"points", out.size()}});
}

}  // namespace scanmend
