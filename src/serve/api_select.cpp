// /api/select: the source region drawn by hand (paper §5.3). The page sends the closed curve it
// drew on the surface, a seed for the side it wants and its current selection; the server keeps
// no selection state.
#include <algorithm>

#include "http_error.h"
#include "scanmend/select/select_by_curve.h"
#include "scanmend/serve/serve_app.h"

namespace scanmend {

using nlohmann::json;
using serve_detail::bad_request;

HttpResponse ServeApp::post_select(const HttpRequest& request) {
  const json j = serve_detail::parse_object(request.body);
  if (!j.contains("curve") || !j["curve"].is_array())
    throw bad_request("curve must be an array of [x, y, z] points");
  std::vector<Vec3f> curve;
  for (const json& p : j["curve"])
    curve.push_back(serve_detail::vec_from_json(p, "a curve point"));
  if (curve.size() < 3) throw bad_request("curve needs at least 3 points");

  CurveSelectOptions options;
  if (j.contains("seed") && !j["seed"].is_null())
    options.seed = serve_detail::vec_from_json(j["seed"], "seed");

  std::string combine = "replace";
  if (j.contains("combine")) {
    if (!j["combine"].is_string()) throw bad_request("combine must be a string");
    combine = j["combine"].get<std::string>();
    if (combine != "replace" && combine != "union" && combine != "subtract")
      throw bad_request("combine must be \"replace\", \"union\" or \"subtract\"");
  }
  std::vector<Index> current;
  if (j.contains("selection") && !j["selection"].is_null()) {
    const json& s = j["selection"];
    if (!s.is_array()) throw bad_request("selection must be an array of point indices");
    current.reserve(s.size());
    for (const json& v : s) {
      if (!v.is_number_integer()) throw bad_request("selection holds a non-integer " + v.dump());
      const std::optional<Index> i =
          v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX)
              ? std::nullopt
              : index_map_.to_cloud(v.get<std::int64_t>());
      if (!i) throw bad_request("selection index " + v.dump() + " is not a point of the input");
      current.push_back(*i);
    }
    std::sort(current.begin(), current.end());
    current.erase(std::unique(current.begin(), current.end()), current.end());
  }

  const CurveSelection sel = select_by_curve(cloud_.positions, graph(), curve, options);
  std::vector<Index> result = combine == "union"      ? selection_union(current, sel.inside)
                              : combine == "subtract" ? selection_difference(current, sel.inside)
                                                      : sel.inside;
  std::vector<std::int64_t> file_indices(result.size());
  for (std::size_t k = 0; k < result.size(); ++k)
    file_indices[k] = index_map_.to_file(result[k]);
  std::sort(file_indices.begin(), file_indices.end());
  return serve_detail::json_response({{"selection", file_indices},
                                      {"components", sel.components},
                                      {"band_points", sel.band_points}});
}

}  // namespace scanmend
