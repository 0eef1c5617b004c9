#include "scanmend/serve/serve_app.h"

#include <algorithm>
#include <charconv>
#include <new>

#include "http_error.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {

using nlohmann::json;
using serve_detail::bad_request;
using serve_detail::HttpError;

std::filesystem::path default_plan_path(const std::filesystem::path& output) {
  if (output.empty()) return {};
  std::filesystem::path plan = output;
  plan.replace_extension(".plan.json");
  return plan;
}

ServeApp::ServeApp(PointCloud cloud, const HoleDetectionResult& holes, ServeOptions options)
    : cloud_(std::move(cloud)), options_(std::move(options)), index_map_(cloud_) {
  if (options_.plan_output.empty()) options_.plan_output = default_plan_path(options_.output);
  if (!options_.output.empty()) {
    check_not_same_file(options_.output, options_.input);
    check_not_same_file(options_.plan_output, options_.input);
    if (options_.plan_output == options_.output)
      throw ProcessingError("the plan output " + options_.plan_output.string() +
                            " is the repaired output");
  }
  // The plan stores the holes as holes.json text; using that text's reading here too makes a
  // replay see exactly these holes (the reader estimates what the text does not hold).
  const std::string text = holes_to_json(holes, cloud_);
  holes_json_ = json::parse(text);
  holes_ = holes_from_json(text, cloud_, "holes");
  options_.fill.ids.clear();
  options_.fill.choices.clear();
  options_.fill.progress = {};
  prep_ = prepare_fill(cloud_, holes_, options_.fill);
}

ServeApp::~ServeApp() = default;

HttpResponse ServeApp::handle(const HttpRequest& request) {
  const std::lock_guard lock(mutex_);
  try {
    return route(request);
  } catch (const HttpError& e) {
    return serve_detail::error_response(e.status(), e.what());
  } catch (const json::exception& e) {
    return serve_detail::error_response(400, std::string("malformed request: ") + e.what());
  } catch (const InputError& e) {
    return serve_detail::error_response(400, e.what());
  } catch (const std::bad_alloc&) {
    return serve_detail::error_response(500, "out of memory");
  } catch (const std::exception& e) {
    return serve_detail::error_response(500, e.what());
  } catch (...) {
    return serve_detail::error_response(500, "unknown error");
  }
}

HttpResponse ServeApp::route(const HttpRequest& request) {
  const std::string_view path = request.path;
  const bool get = request.method == "GET" || request.method == "HEAD";
  const bool post = request.method == "POST";
  if (path != "/api" && !path.starts_with("/api/")) return get_static(request);

  const auto allow = [&](bool ok, const char* allowed) {
    if (!ok)
      throw HttpError(
          405, request.method + " is not allowed on " + request.path + " (use " + allowed + ")");
  };
  // /api/holes/{id}/candidates
  constexpr std::string_view holes_prefix = "/api/holes/", candidates_suffix = "/candidates";
  if (path.starts_with(holes_prefix) && path.ends_with(candidates_suffix) &&
      path.size() > holes_prefix.size() + candidates_suffix.size()) {
    allow(get, "GET");
    return get_candidates(path.substr(holes_prefix.size(),
                                      path.size() - holes_prefix.size() - candidates_suffix.size()),
                          request);
  }
  if (path == "/api/cloud") return allow(get, "GET"), get_cloud();
  if (path == "/api/points") return allow(get, "GET"), get_points(request);
  if (path == "/api/holes") return allow(get, "GET"), get_holes();
  if (path == "/api/state") return allow(get, "GET"), serve_detail::json_response(state_json());
  if (path == "/api/added") return allow(get, "GET"), get_added();
  if (path == "/api/plan")
    return allow(get, "GET"), serve_detail::json_response(plan_to_json(plan(), index_map_));
  if (path == "/api/select") return allow(post, "POST"), post_select(request);
  if (path == "/api/preview") return allow(post, "POST"), post_preview(request);
  if (path == "/api/apply") return allow(post, "POST"), post_apply(request);
  if (path == "/api/undo") return allow(post, "POST"), post_undo();
  if (path == "/api/redo") return allow(post, "POST"), post_redo();
  if (path == "/api/save") return allow(post, "POST"), post_save();
  throw HttpError(404, "no such API path " + request.path);
}

HttpResponse ServeApp::get_static(const HttpRequest& request) const {
  const WebAsset* asset = options_.find_asset ? options_.find_asset(request.path) : nullptr;
  if (!asset) throw HttpError(404, "no such page " + request.path);
  if (request.method != "GET" && request.method != "HEAD")
    throw HttpError(405, request.method + " is not allowed on " + request.path + " (use GET)");
  HttpResponse r;
  r.content_type = std::string(asset->content_type);
  r.body.assign(reinterpret_cast<const char*>(asset->bytes.data()), asset->bytes.size());
  return r;
}

const Hole& ServeApp::hole_or_throw(int hole_id) const {
  for (const Hole& h : holes_.holes)
    if (h.id == hole_id) return h;
  throw bad_request("no hole with id " + std::to_string(hole_id));
}

CandidateRanking ServeApp::ranking(int hole_id) const {
  hole_or_throw(hole_id);
  return rank_hole_candidates(*prep_, hole_id, options_.fill.candidates);
}

HoleChoice ServeApp::parse_choice(const std::string& body, bool for_preview) {
  HoleChoice c = hole_choice_from_json(serve_detail::parse_object(body), index_map_, "choice");
  hole_or_throw(c.hole_id);
  // The fill's preconditions, checked here so that a bad request is a 400, not a broken
  // precondition: regions of at least 3 points, ranks within the channel's list. Rank 0 of an
  // empty list is the automatic choice (the smooth fallback), except for a preview, which has
  // nothing to show then.
  std::optional<CandidateRanking> r;
  const auto check = [&](const PatchChoice& p, bool geometry_channel) {
    const char* channel = geometry_channel ? "geometry" : "color";
    if (!p.source_region.empty()) {
      if (p.source_region.size() < 3)
        throw bad_request(std::string(channel) + ".source_region has fewer than 3 points");
      return;
    }
    if (!r) r = ranking(c.hole_id);
    const std::vector<Candidate>& list = geometry_channel ? r->geometry : r->color;
    if (list.empty() && p.candidate_rank == 0 && !for_preview) return;
    if (list.empty())
      throw HttpError(409, "hole " + std::to_string(c.hole_id) + " has no " + channel +
                               " candidate: draw a source region");
    if (std::size_t(p.candidate_rank) >= list.size())
      throw bad_request(std::string(channel) + ".candidate_rank " +
                        std::to_string(p.candidate_rank) + " is out of range (" +
                        std::to_string(list.size()) + " candidates)");
  };
  const FillMethod method = c.method.value_or(options_.fill.method);
  if (for_preview || method == FillMethod::Context) check(c.geometry, true);
  if (!for_preview && method == FillMethod::Context && c.color && cloud_.has_colors())
    check(*c.color, false);
  return c;
}

json ServeApp::state_json() const {
  json applied = json::array();
  std::size_t total = 0;
  for (const auto& f : history_.current()) {
    applied.push_back({{"hole_id", f->choice.hole_id},
                       {"method", fill_method_name(f->report.method)},
                       {"points_added", f->added.size()}});
    total += f->added.size();
  }
  return {{"applied", std::move(applied)},
          {"can_undo", history_.can_undo()},
          {"can_redo", history_.can_redo()},
          {"total_added", total}};
}

FillResult ServeApp::combined_fill() const {
  // In the order of holes_.holes, as fill_holes orders its output, so that the saved file is
  // the one a replay writes.
  FillResult out;
  for (const Hole& h : holes_.holes) {
    const AppliedFill* f = history_.find(h.id);
    if (!f) continue;
    append_points(out.added, f->added);
    out.added_hole_id.insert(out.added_hole_id.end(), f->added.size(), h.id);
    out.holes.push_back(f->report);
  }
  if (!out.added.empty()) out.input_normals = prep_->oriented().normals;
  return out;
}

FillPlan ServeApp::plan() const {
  FillPlan p;
  p.input_file = options_.input.filename().string();
  p.input_points = index_map_.file_points();
  p.holes = holes_json_;
  p.method = options_.fill.method;
  for (const auto& f : history_.current())
    p.choices.push_back(f->choice);
  return p;
}

PointCloud ServeApp::repaired() const {
  return filled_cloud(cloud_, combined_fill());
}

const KnnGraph& ServeApp::graph() {
  if (!graph_) {
    const KdTree tree(cloud_.positions);
    graph_ = build_knn_graph(tree, 12);
  }
  return *graph_;
}

}  // namespace scanmend
