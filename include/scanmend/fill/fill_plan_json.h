#pragma once
// The plan file: the choices a user made in `scanmend serve` (paper §5.3 and §6.1: which holes,
// which source patches, which corrections), in apply order, so that
// `scanmend fill INPUT --plan plan.json` replays them exactly:
//   {"format": "scanmend-plan", "version": 1, "input": {"file": "name.ply", "points": N},
//    "holes": <holes.json object>, "method": "context" | "smooth", "choices": [choice, ...]}
// A choice is a HoleChoice (hole_choice.h):
//   {"hole_id": 3, "method": "context" | "smooth" | null, "geometry": P, "color": P | null},
//   P = {"candidate_rank": 0, "source_region": [i, ...],
//        "adjust": {"mirror": false, "rotate_degrees": 0.0, "translate": [0, 0, 0]}}
// Every field of a choice but hole_id may be left out (HoleChoice's defaults). Point indices are
// in the input file's vertex order (PointCloud::source_index), like holes.json's.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "scanmend/core/point_cloud.h"
#include "scanmend/fill/hole_choice.h"

namespace scanmend {

/// File vertex indices ⇄ cloud indices (PointCloud::source_index), for the indices a plan or
/// the server exchanges.
class FileIndexMap {
 public:
  explicit FileIndexMap(const PointCloud& cloud);
  /// The file vertex index of cloud point `i` (i < #P).
  std::int64_t to_file(Index i) const { return source_.empty() ? i : source_[i]; }
  /// The cloud point read from file vertex `file_index`, or nullopt (out of range, or a vertex
  /// dropped or merged while reading).
  std::optional<Index> to_cloud(std::int64_t file_index) const;
  /// Largest file vertex index + 1: the "points" of holes.json and of the plan.
  std::int64_t file_points() const { return file_points_; }

 private:
  std::vector<std::int64_t> source_;  ///< empty: the identity over `size_` points
  std::unordered_map<std::int64_t, Index> to_cloud_;
  std::size_t size_ = 0;
  std::int64_t file_points_ = 0;
};

/// One choice as JSON, with every field written (unset method and colour as null).
nlohmann::json hole_choice_to_json(const HoleChoice& choice, const FileIndexMap& map);

/// Parses one choice. Throws InputError ("<what>: <problem>", one line) when `j` is not an
/// object, hole_id is missing or not a non-negative integer, a field has the wrong type, a
/// number is not finite, method is unknown, or a source_region index is not a point of the
/// input. Source regions come back as sorted, unique cloud indices. Unknown keys are ignored.
HoleChoice hole_choice_from_json(const nlohmann::json& j, const FileIndexMap& map,
                                 const std::string& what);

struct FillPlan {
  std::string input_file;         ///< the input's file name (informative)
  std::int64_t input_points = 0;  ///< file vertex count the plan was made for
  /// The holes.json object the choices refer to (holes_to_json), kept as written so that a
  /// replay reads exactly the holes the server used.
  nlohmann::json holes;
  FillMethod method = FillMethod::Context;  ///< for choices without a method
  std::vector<HoleChoice> choices;          ///< apply order, one per hole, cloud indices
};

/// The plan as JSON (the file `scanmend serve` saves).
nlohmann::json plan_to_json(const FillPlan& plan, const FileIndexMap& map);

/// Reads a plan for the cloud `map` was built from. Throws InputError naming `name` when the
/// text is not a plan (JSON, format, version, types), was made for a different point count, or
/// a choice is malformed, names a hole the plan's holes do not have, or repeats a hole.
FillPlan plan_from_json(std::string_view text, const FileIndexMap& map, const std::string& name);

}  // namespace scanmend
