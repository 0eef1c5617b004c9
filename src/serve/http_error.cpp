#include "http_error.h"

#include <algorithm>
#include <cmath>

namespace scanmend::serve_detail {

using nlohmann::json;

HttpResponse json_response(const json& j, int status) {
  HttpResponse r;
  r.status = status;
  // Replace invalid UTF-8 (a file name) rather than throw while answering.
  r.body = j.dump(-1, ' ', false, json::error_handler_t::replace);
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

HttpResponse error_response(int status, const std::string& message) {
  return json_response({{"error", message}}, status);
}

json parse_object(const std::string& body) {
  json j = json::parse(body, nullptr, false);
  if (j.is_discarded()) throw bad_request("the request body is not valid JSON");
  if (!j.is_object()) throw bad_request("the request body must be a JSON object");
  return j;
}

json vec_json(const Vec3f& v) {
  return json::array({v.x(), v.y(), v.z()});
}

Vec3f vec_from_json(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw bad_request(what + " must be 3 numbers");
  Vec3f v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw bad_request(what + " must be 3 numbers");
    const double x = j[k].get<double>();
    if (!std::isfinite(x) || std::abs(x) > 3.0e38) throw bad_request(what + " must be finite");
    v[k] = float(x);
  }
  return v;
}

unsigned char color_byte(float c) {
  return static_cast<unsigned char>(std::clamp(std::lround(c * 255.0f), 0L, 255L));
}

json points_json(const PointCloud& points) {
  json positions = json::array(), colors = json::array(), normals = json::array();
  for (const Vec3f& p : points.positions)
    for (int k = 0; k < 3; ++k)
      positions.push_back(p[k]);
  for (const Vec3f& c : points.colors)
    for (int k = 0; k < 3; ++k)
      colors.push_back(int(color_byte(c[k])));
  for (const Vec3f& n : points.normals)
    for (int k = 0; k < 3; ++k)
      normals.push_back(n[k]);
  return {{"positions", std::move(positions)},
          {"colors", std::move(colors)},
          {"normals", std::move(normals)}};
}

}  // namespace scanmend::serve_detail
