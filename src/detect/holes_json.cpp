#include "scanmend/detect/holes_json.h"

#include <algorithm>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "scanmend/core/error.h"
#include "scanmend/core/point_cloud.h"

namespace scanmend {
namespace {

using nlohmann::json;

json vec_json(const Vec3f& v) {
  return json::array({v.x(), v.y(), v.z()});
}

json file_indices(std::span<const Index> indices, const PointCloud& cloud) {
  json out = json::array();
  for (Index i : indices)
    out.push_back(cloud.source_index_of(i));
  return out;
}

// The vertex count of the cloud's file: the "points" a holes.json must agree with.
std::int64_t file_point_count(const PointCloud& cloud) {
  return cloud.source_point_count();
}

}  // namespace

std::string holes_to_json(const HoleDetectionResult& result, const PointCloud& cloud) {
  json holes = json::array();
  for (const Hole& h : result.holes) {
    const auto& rim = h.closed && !h.loop_order.empty() ? h.loop_order : h.boundary;
    holes.push_back({{"id", h.id},
                     {"center", vec_json(h.center)},
                     {"radius", h.radius},
                     {"normal", vec_json(h.normal)},
                     {"area", h.area},
                     {"confidence", h.confidence},
                     {"closed", h.closed},
                     {"boundary", file_indices(rim, cloud)}});
  }
  // One hole per line: readable, and diffable, without one index per line.
  std::string out = "{\n \"points\": " + std::to_string(file_point_count(cloud)) +
                    ",\n \"spacing\": " + json(result.spacing).dump() +
                    ",\n \"cell_size\": " + json(result.cell_size).dump() + ",\n \"holes\": [";
  for (std::size_t i = 0; i < holes.size(); ++i)
    out += (i ? ",\n  " : "\n  ") + holes[i].dump();
  out += holes.empty() ? "],\n" : "\n ],\n";
  out += " \"border\": " + file_indices(result.border, cloud).dump() + "\n}\n";
  return out;
}

HoleDetectionResult holes_from_json(std::string_view text, const PointCloud& cloud,
                                    const std::string& name) {
  const auto fail = [&](const std::string& what) -> InputError {
    return InputError(name + ": " + what);
  };
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw fail("not valid JSON");
  if (!j.contains("holes") || !j["holes"].is_array()) throw fail("no \"holes\" array");

  std::unordered_map<std::int64_t, Index> to_cloud;
  to_cloud.reserve(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i)
    to_cloud.emplace(cloud.source_index_of(i), i);
  if (j.contains("points") && (!j["points"].is_number_integer() ||
                               j["points"].get<std::int64_t>() != file_point_count(cloud)))
    throw fail("written for a different input (point count " + j["points"].dump() + ", input has " +
               std::to_string(file_point_count(cloud)) + ")");

  const auto indices = [&](const json& a, const char* what) {
    if (!a.is_array()) throw fail(std::string("\"") + what + "\" is not an array");
    std::vector<Index> out;
    out.reserve(a.size());
    for (const auto& v : a) {
      if (!v.is_number_integer()) throw fail(std::string("non-integer index in \"") + what + "\"");
      const auto it = to_cloud.find(v.get<std::int64_t>());
      if (it == to_cloud.end())
        throw fail("index " + v.dump() + " in \"" + what + "\" is not a point of the input");
      out.push_back(it->second);
    }
    return out;
  };
  const auto vec = [&](const json& h, const char* key) {
    if (!h.contains(key) || !h[key].is_array() || h[key].size() != 3 ||
        !std::all_of(h[key].begin(), h[key].end(), [](const json& x) { return x.is_number(); }))
      throw fail(std::string("hole \"") + key + "\" must be 3 numbers");
    return Vec3f(h[key][0].get<float>(), h[key][1].get<float>(), h[key][2].get<float>());
  };
  const auto number = [&](const json& h, const char* key, float fallback) {
    if (!h.contains(key)) return fallback;
    if (!h[key].is_number()) throw fail(std::string("hole \"") + key + "\" must be a number");
    return h[key].get<float>();
  };

  HoleDetectionResult result;
  result.spacing =
      j.contains("spacing") && j["spacing"].is_number() ? j["spacing"].get<float>() : 0;
  result.cell_size =
      j.contains("cell_size") && j["cell_size"].is_number() ? j["cell_size"].get<float>() : 0;
  for (const auto& h : j["holes"]) {
    if (!h.is_object()) throw fail("a hole is not an object");
    Hole hole;
    hole.id = h.contains("id") && h["id"].is_number_integer() ? h["id"].get<int>()
                                                              : int(result.holes.size());
    hole.center = vec(h, "center");
    hole.normal = vec(h, "normal");
    hole.radius = number(h, "radius", 0);
    hole.area = number(h, "area", 0);
    hole.confidence = number(h, "confidence", 0);
    hole.closed = h.contains("closed") && h["closed"].is_boolean() && h["closed"].get<bool>();
    if (!h.contains("boundary")) throw fail("a hole has no \"boundary\"");
    hole.loop_order = indices(h["boundary"], "boundary");
    if (hole.loop_order.empty())
      throw fail("hole " + std::to_string(hole.id) + " has an empty boundary");
    hole.boundary = hole.loop_order;
    std::sort(hole.boundary.begin(), hole.boundary.end());
    hole.boundary.erase(std::unique(hole.boundary.begin(), hole.boundary.end()),
                        hole.boundary.end());
    if (!(hole.radius > 0))
      throw fail("hole " + std::to_string(hole.id) + " has no positive radius");
    // The points' own range (core/point_cloud.h): beyond it squared distances overflow, and the
    // fill's kd-trees over the hole's frame refuse them.
    if (!is_usable_position(hole.center) || !(hole.radius <= kMaxCoordinate) ||
        !hole.normal.allFinite())
      throw fail("hole " + std::to_string(hole.id) +
                 " has a centre, radius or normal beyond ±1e18 or not finite");
    if (hole.normal.norm() > 0) hole.normal.normalize();
    result.holes.push_back(std::move(hole));
  }
  for (std::size_t a = 0; a < result.holes.size(); ++a)
    for (std::size_t b = a + 1; b < result.holes.size(); ++b)
      if (result.holes[a].id == result.holes[b].id)
        throw fail("two holes have id " + std::to_string(result.holes[a].id));
  if (j.contains("border")) result.border = indices(j["border"], "border");
  return result;
}

}  // namespace scanmend
