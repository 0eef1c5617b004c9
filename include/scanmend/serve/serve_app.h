#pragma once
// The request handlers of `scanmend serve` (issue 5; paper §5.3 manual selection and §6.1
// placement): the HTTP API of docs/serve.md over plain request/response structs, so that every
// endpoint is tested without sockets. http_server.h puts it on 127.0.0.1.
//
// The app holds the cloud, its holes, the fill preparation (computed once) and the undo/redo
// history of applied fills; the page holds the selection and the choice being edited and sends
// them back whole. Every answer is JSON except /api/points (binary) and the page's assets.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scanmend/core/point_cloud.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_plan_json.h"
#include "scanmend/serve/fill_history.h"
#include "scanmend/serve/http_message.h"
#include "scanmend/serve/web_assets.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

/// The comment `scanmend fill` and the server's save write into the repaired PLY.
inline constexpr const char* kRepairedPlyComment =
    "scanmend fill: new points after the input's, hole_id -1 for input points";

/// Where the plan goes when no path is given: `output` with its extension replaced by
/// ".plan.json" (out.ply → out.plan.json). Empty for an empty output.
std::filesystem::path default_plan_path(const std::filesystem::path& output);

struct ServeOptions {
  /// The input file: its name is shown and stored in the plan; outputs may not overwrite it.
  std::filesystem::path input;
  /// The repaired PLY /api/save writes; empty: /api/save answers 409.
  std::filesystem::path output;
  /// The plan /api/save writes; empty: default_plan_path(output).
  std::filesystem::path plan_output;
  /// Default point budget of /api/points (the page's level of detail for large clouds).
  std::size_t budget = 1'000'000;
  /// The fill's options: method (for choices without one) and candidate options. `ids`,
  /// `choices` and `progress` are ignored.
  FillOptions fill;
  std::vector<std::string> ply_comments;  ///< the input's comments, kept in the saved PLY
  /// The page's assets (find_web_asset in the binary); unset: every non-API path is 404.
  std::function<const WebAsset*(std::string_view)> find_asset;
};

class ServeApp {
 public:
  /// Prepares `cloud` and `holes` for filling (prepare_fill: seconds on large clouds). The holes
  /// are used as their holes.json text reads back (holes_to_json, holes_from_json), which is what
  /// the plan stores: a replay with `scanmend fill --plan` then sees exactly the same holes.
  /// Throws ProcessingError when an output path names the input file.
  ServeApp(PointCloud cloud, const HoleDetectionResult& holes, ServeOptions options);
  ~ServeApp();
  ServeApp(const ServeApp&) = delete;
  ServeApp& operator=(const ServeApp&) = delete;

  /// Answers one request. Never throws: malformed requests get 400, unknown paths 404, wrong
  /// methods 405, state conflicts 409, failed fills 500, each with {"error": "one line"}.
  /// Thread-safe: requests are handled one at a time.
  HttpResponse handle(const HttpRequest& request);

  /// The plan of the current state (what /api/plan answers and /api/save writes).
  FillPlan plan() const;
  /// The repaired cloud of the current state: exactly what `scanmend fill --plan` writes for
  /// plan(): the input unchanged and in order, then the new points in hole order.
  PointCloud repaired() const;

  const PointCloud& cloud() const { return cloud_; }
  const HoleDetectionResult& holes() const { return holes_; }

 private:
  HttpResponse route(const HttpRequest& request);
  HttpResponse get_cloud() const;
  HttpResponse get_points(const HttpRequest& request) const;
  HttpResponse get_holes() const;
  HttpResponse get_candidates(std::string_view id_text, const HttpRequest& request);
  HttpResponse post_select(const HttpRequest& request);
  HttpResponse post_preview(const HttpRequest& request);
  HttpResponse post_apply(const HttpRequest& request);
  HttpResponse post_undo();
  HttpResponse post_redo();
  HttpResponse get_added() const;
  HttpResponse post_save();
  HttpResponse get_static(const HttpRequest& request) const;

  /// The hole with this id, or a 400.
  const Hole& hole_or_throw(int hole_id) const;
  /// Parses and checks a choice (hole, ranks, regions) against the prepared cloud, or a 400
  /// (409 when a preview has no candidate to show).
  HoleChoice parse_choice(const std::string& body, bool for_preview);
  /// The hole's candidate ranking with the fill's candidate options (cached by the preparation).
  CandidateRanking ranking(int hole_id) const;
  nlohmann::json state_json() const;
  FillResult combined_fill() const;
  const KnnGraph& graph();

  PointCloud cloud_;
  HoleDetectionResult holes_;
  nlohmann::json holes_json_;  ///< holes_ as holes.json (what the plan stores)
  ServeOptions options_;
  FileIndexMap index_map_;
  std::shared_ptr<const FillPreparation> prep_;
  FillHistory history_;
  std::optional<KnnGraph> graph_;  ///< for /api/select, built on first use
  std::mutex mutex_;
};

}  // namespace scanmend
