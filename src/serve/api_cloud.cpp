// The read-only views of the cloud: /api/cloud, /api/points (the page's level of detail) and
// /api/holes.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>

#include "http_error.h"
#include "scanmend/serve/serve_app.h"

namespace scanmend {

using nlohmann::json;
using serve_detail::bad_request;

namespace {

/// Appends the raw bytes of `values` (the host is little-endian, as the API's layout is).
template <typename T>
void append_bytes(std::string& out, const std::vector<T>& values) {
  static_assert(std::endian::native == std::endian::little);
  const std::size_t offset = out.size();
  out.resize(offset + values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(out.data() + offset, values.data(), values.size() * sizeof(T));
}

}  // namespace

HttpResponse ServeApp::get_cloud() const {
  const Eigen::AlignedBox3f box = bounding_box(cloud_);
  const Vec3f center = cloud_.empty() ? Vec3f::Zero() : Vec3f(box.center());
  float radius = 0;
  for (const Vec3f& p : cloud_.positions)
    radius = std::max(radius, (p - center).norm());
  return serve_detail::json_response({{"file", options_.input.filename().string()},
                                      {"points", cloud_.size()},
                                      {"has_colors", cloud_.has_colors()},
                                      {"has_normals", cloud_.has_normals()},
                                      {"spacing", prep_->spacing()},
                                      {"center", serve_detail::vec_json(center)},
                                      {"radius", radius},
                                      {"budget", options_.budget}});
}

HttpResponse ServeApp::get_points(const HttpRequest& request) const {
  std::size_t budget = options_.budget;
  if (const std::string* text = request.query_value("budget")) {
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
    if (ec != std::errc() || end != text->data() + text->size() || text->empty())
      throw bad_request("budget must be a non-negative integer, not \"" + *text + "\"");
    budget = std::size_t(std::min<std::uint64_t>(value, SIZE_MAX));
  }
  const std::size_t n_all = cloud_.size();
  budget = std::min(std::max<std::size_t>(budget, 1000), n_all);
  // An even stride: index i·N/B, the same subset for the same budget.
  std::vector<Index> subset(budget);
  for (std::size_t i = 0; i < budget; ++i)
    subset[i] = Index(budget == n_all ? i : std::uint64_t(i) * n_all / budget);

  const std::size_t n = subset.size();
  std::vector<float> positions(3 * n), normals(3 * n, 0.0f);
  std::vector<std::uint8_t> colors(3 * n, 180);
  std::vector<std::uint32_t> indices(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Index i = subset[k];
    for (int c = 0; c < 3; ++c) {
      positions[3 * k + c] = cloud_.positions[i][c];
      if (cloud_.has_colors()) colors[3 * k + c] = serve_detail::color_byte(cloud_.colors[i][c]);
      if (cloud_.has_normals()) normals[3 * k + c] = cloud_.normals[i][c];
    }
    indices[k] = std::uint32_t(index_map_.to_file(i));
  }
  HttpResponse r;
  r.content_type = "application/octet-stream";
  r.body.reserve(n * (12 + 3 + 12 + 4));
  append_bytes(r.body, positions);
  append_bytes(r.body, colors);
  append_bytes(r.body, normals);
  append_bytes(r.body, indices);
  r.headers.emplace_back("X-Point-Count", std::to_string(n));
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

HttpResponse ServeApp::get_holes() const {
  json j = holes_json_;
  for (json& h : j["holes"])
    h["applied"] = history_.find(h["id"].get<int>()) != nullptr;
  return serve_detail::json_response(j);
}

}  // namespace scanmend
