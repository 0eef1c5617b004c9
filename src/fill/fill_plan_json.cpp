#include "scanmend/fill/fill_plan_json.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "scanmend-plan";
constexpr int kVersion = 1;

json patch_to_json(const PatchChoice& p, const FileIndexMap& map) {
  json region = json::array();
  for (Index i : p.source_region)
    region.push_back(map.to_file(i));
  return {
      {"candidate_rank", p.candidate_rank},
      {"source_region", std::move(region)},
      {"adjust",
       {{"mirror", p.adjust.mirror},
        {"rotate_degrees", p.adjust.rotate_degrees},
        {"translate", {p.adjust.translate.x(), p.adjust.translate.y(), p.adjust.translate.z()}}}}};
}

/// Reads the fields of one object with one-line errors naming where they are.
class Reader {
 public:
  explicit Reader(std::string what) : what_(std::move(what)) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(what_ + ": " + problem);
  }

  void require_object(const json& j, const std::string& where) const {
    if (!j.is_object()) fail(where + " is not an object");
  }

  float finite_number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where + " must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::abs(v) > 3.0e38) fail(where + " must be a finite number");
    return float(v);
  }

  int integer(const json& j, const std::string& where, int min_value) const {
    if (!j.is_number_integer()) fail(where + " must be an integer");
    const std::int64_t v = j.get<std::int64_t>();
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(INT32_MAX))
      fail(where + " is out of range");
    if (v < min_value || v > INT32_MAX) fail(where + " is out of range");
    return int(v);
  }

  bool boolean(const json& j, const std::string& where) const {
    if (!j.is_boolean()) fail(where + " must be true or false");
    return j.get<bool>();
  }

  std::vector<Index> indices(const json& j, const FileIndexMap& map,
                             const std::string& where) const {
    if (!j.is_array()) fail(where + " must be an array of point indices");
    std::vector<Index> out;
    out.reserve(j.size());
    for (const json& v : j) {
      if (!v.is_number_integer()) fail(where + " holds a non-integer index " + v.dump());
      const std::optional<Index> i =
          v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX)
              ? std::nullopt
              : map.to_cloud(v.get<std::int64_t>());
      if (!i) fail(where + ": index " + v.dump() + " is not a point of the input");
      out.push_back(*i);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  FillMethod method(const json& j, const std::string& where) const {
    if (j == "context") return FillMethod::Context;
    if (j == "smooth") return FillMethod::Smooth;
    fail(where + " must be \"context\" or \"smooth\"");
  }

  PatchChoice patch(const json& j, const FileIndexMap& map, const std::string& where) const {
    require_object(j, where);
    PatchChoice p;
    if (j.contains("candidate_rank"))
      p.candidate_rank = integer(j["candidate_rank"], where + ".candidate_rank", 0);
    if (j.contains("source_region"))
      p.source_region = indices(j["source_region"], map, where + ".source_region");
    if (j.contains("adjust") && !j["adjust"].is_null()) {
      const json& a = j["adjust"];
      const std::string at = where + ".adjust";
      require_object(a, at);
      if (a.contains("mirror")) p.adjust.mirror = boolean(a["mirror"], at + ".mirror");
      if (a.contains("rotate_degrees"))
        p.adjust.rotate_degrees = finite_number(a["rotate_degrees"], at + ".rotate_degrees");
      if (a.contains("translate")) {
        const json& t = a["translate"];
        if (!t.is_array() || t.size() != 3) fail(at + ".translate must be 3 numbers");
        for (int k = 0; k < 3; ++k)
          p.adjust.translate[k] = finite_number(t[k], at + ".translate");
      }
    }
    return p;
  }

 private:
  std::string what_;
};

}  // namespace

FileIndexMap::FileIndexMap(const PointCloud& cloud)
    : source_(cloud.source_index), size_(cloud.size()), file_points_(cloud.source_point_count()) {
  if (!source_.empty()) {
    to_cloud_.reserve(source_.size());
    for (Index i = 0; i < source_.size(); ++i)
      to_cloud_.emplace(source_[i], i);
  }
}

std::optional<Index> FileIndexMap::to_cloud(std::int64_t file_index) const {
  if (source_.empty()) {
    if (file_index < 0 || std::uint64_t(file_index) >= size_) return std::nullopt;
    return Index(file_index);
  }
  const auto it = to_cloud_.find(file_index);
  if (it == to_cloud_.end()) return std::nullopt;
  return it->second;
}

json hole_choice_to_json(const HoleChoice& choice, const FileIndexMap& map) {
  return {{"hole_id", choice.hole_id},
          {"method", choice.method ? json(fill_method_name(*choice.method)) : json(nullptr)},
          {"geometry", patch_to_json(choice.geometry, map)},
          {"color", choice.color ? patch_to_json(*choice.color, map) : json(nullptr)}};
}

HoleChoice hole_choice_from_json(const json& j, const FileIndexMap& map, const std::string& what) {
  const Reader r(what);
  r.require_object(j, "the choice");
  if (!j.contains("hole_id")) r.fail("the choice has no hole_id");
  HoleChoice c;
  c.hole_id = r.integer(j["hole_id"], "hole_id", 0);
  if (j.contains("method") && !j["method"].is_null()) c.method = r.method(j["method"], "method");
  if (j.contains("geometry") && !j["geometry"].is_null())
    c.geometry = r.patch(j["geometry"], map, "geometry");
  if (j.contains("color") && !j["color"].is_null()) c.color = r.patch(j["color"], map, "color");
  return c;
}

json plan_to_json(const FillPlan& plan, const FileIndexMap& map) {
  json choices = json::array();
  for (const HoleChoice& c : plan.choices)
    choices.push_back(hole_choice_to_json(c, map));
  return {{"format", kFormat},
          {"version", kVersion},
          {"input", {{"file", plan.input_file}, {"points", plan.input_points}}},
          {"holes", plan.holes},
          {"method", fill_method_name(plan.method)},
          {"choices", std::move(choices)}};
}

FillPlan plan_from_json(std::string_view text, const FileIndexMap& map, const std::string& name) {
  const Reader r(name);
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) r.fail("not valid JSON");
  r.require_object(j, "the plan");
  if (!j.contains("format") || j["format"] != kFormat) r.fail("not a scanmend plan (\"format\")");
  if (!j.contains("version") || j["version"] != kVersion)
    r.fail("unsupported plan version " + (j.contains("version") ? j["version"].dump() : "none"));

  FillPlan plan;
  if (!j.contains("input")) r.fail("the plan has no \"input\"");
  const json& input = j["input"];
  r.require_object(input, "\"input\"");
  if (input.contains("file")) {
    if (!input["file"].is_string()) r.fail("input.file must be a string");
    plan.input_file = input["file"].get<std::string>();
  }
  if (!input.contains("points") || !input["points"].is_number_integer())
    r.fail("input.points must be an integer");
  plan.input_points = input["points"].get<std::int64_t>();
  if (plan.input_points != map.file_points())
    r.fail("made for a different input (" + std::to_string(plan.input_points) +
           " points, the input has " + std::to_string(map.file_points()) + ")");

  if (!j.contains("holes")) r.fail("the plan has no \"holes\"");
  r.require_object(j["holes"], "\"holes\"");
  plan.holes = j["holes"];
  std::set<int> hole_ids;
  if (!plan.holes.contains("holes") || !plan.holes["holes"].is_array())
    r.fail("\"holes\" has no \"holes\" array");
  for (std::size_t k = 0; k < plan.holes["holes"].size(); ++k) {
    const json& h = plan.holes["holes"][k];  // holes_from_json's id rule: "id", else position
    hole_ids.insert(h.is_object() && h.contains("id") && h["id"].is_number_integer()
                        ? h["id"].get<int>()
                        : int(k));
  }

  if (j.contains("method")) plan.method = r.method(j["method"], "method");
  if (!j.contains("choices") || !j["choices"].is_array())
    r.fail("the plan has no \"choices\" array");
  std::set<int> seen;
  for (std::size_t k = 0; k < j["choices"].size(); ++k) {
    HoleChoice c =
        hole_choice_from_json(j["choices"][k], map, name + ": choice " + std::to_string(k));
    if (!hole_ids.count(c.hole_id))
      r.fail("choice " + std::to_string(k) + " names hole " + std::to_string(c.hole_id) +
             ", which the plan's holes do not have");
    if (!seen.insert(c.hole_id).second) r.fail("two choices for hole " + std::to_string(c.hole_id));
    plan.choices.push_back(std::move(c));
  }
  return plan;
}

}  // namespace scanmend
