// The plan file and HoleChoice JSON (fill_plan_json.h): round trips, file-index mapping, and the
// plans a replay must refuse.
#include "scanmend/fill/fill_plan_json.h"

#include <gtest/gtest.h>

#include "scanmend/core/error.h"
#include "scanmend/detect/holes_json.h"

namespace scanmend {
namespace {

using nlohmann::json;

/// 6 points read from a 9-vertex file: vertices 1, 4 and 8 were dropped or merged.
PointCloud cloud_with_gaps() {
  PointCloud c;
  for (int i = 0; i < 6; ++i)
    c.positions.push_back(Vec3f(float(i), 0, 0));
  c.source_index = {0, 2, 3, 5, 6, 7};
  return c;
}

HoleChoice full_choice() {
  HoleChoice c;
  c.hole_id = 4;
  c.method = FillMethod::Smooth;
  c.geometry.candidate_rank = 2;
  c.geometry.adjust = {.mirror = true, .rotate_degrees = -37.5f, .translate = Vec3f(1, -2, 0.25f)};
  c.color = PatchChoice{.candidate_rank = 0, .source_region = {1, 3, 5}, .adjust = {}};
  return c;
}

void expect_same(const HoleChoice& a, const HoleChoice& b) {
  EXPECT_EQ(a.hole_id, b.hole_id);
  EXPECT_EQ(a.method, b.method);
  const auto same_patch = [](const PatchChoice& p, const PatchChoice& q) {
    EXPECT_EQ(p.candidate_rank, q.candidate_rank);
    EXPECT_EQ(p.source_region, q.source_region);
    EXPECT_EQ(p.adjust.mirror, q.adjust.mirror);
    EXPECT_EQ(p.adjust.rotate_degrees, q.adjust.rotate_degrees);
    EXPECT_EQ(p.adjust.translate, q.adjust.translate);
  };
  same_patch(a.geometry, b.geometry);
  ASSERT_EQ(a.color.has_value(), b.color.has_value());
  if (a.color) same_patch(*a.color, *b.color);
}

TEST(FileIndexMap, MapsFileVerticesToCloudPoints) {
  const PointCloud cloud = cloud_with_gaps();
  const FileIndexMap map(cloud);
  EXPECT_EQ(map.file_points(), 8);
  EXPECT_EQ(map.to_file(1), 2);
  EXPECT_EQ(map.to_cloud(5), Index(3));
  EXPECT_FALSE(map.to_cloud(1).has_value());
  EXPECT_FALSE(map.to_cloud(8).has_value());
  EXPECT_FALSE(map.to_cloud(-1).has_value());

  PointCloud plain;
  plain.positions.resize(3, Vec3f::Zero());
  const FileIndexMap identity(plain);
  EXPECT_EQ(identity.file_points(), 3);
  EXPECT_EQ(identity.to_cloud(2), Index(2));
  EXPECT_FALSE(identity.to_cloud(3).has_value());
}

TEST(HoleChoiceJson, RoundTripKeepsEveryFieldInFileIndices) {
  const FileIndexMap map(cloud_with_gaps());
  const HoleChoice c = full_choice();
  const json j = hole_choice_to_json(c, map);
  EXPECT_EQ(j["method"], "smooth");
  EXPECT_EQ(j["color"]["source_region"], json({2, 5, 7}));  // file indices
  expect_same(hole_choice_from_json(j, map, "choice"), c);

  HoleChoice automatic;
  automatic.hole_id = 1;
  const json a = hole_choice_to_json(automatic, map);
  EXPECT_TRUE(a["method"].is_null());
  EXPECT_TRUE(a["color"].is_null());
  expect_same(hole_choice_from_json(a, map, "choice"), automatic);
}

TEST(HoleChoiceJson, MissingFieldsTakeTheDefaultsAndRegionsAreSorted) {
  const FileIndexMap map(cloud_with_gaps());
  const HoleChoice c = hole_choice_from_json(
      json::parse(R"({"hole_id": 2, "geometry": {"source_region": [7, 0, 7, 3]}, "extra": 1})"),
      map, "choice");
  EXPECT_EQ(c.hole_id, 2);
  EXPECT_FALSE(c.method.has_value());
  EXPECT_EQ(c.geometry.candidate_rank, 0);
  EXPECT_EQ(c.geometry.source_region, (std::vector<Index>{0, 2, 5}));
  EXPECT_TRUE(c.geometry.adjust.is_identity());
  EXPECT_FALSE(c.color.has_value());
}

TEST(HoleChoiceJson, MalformedChoicesAreInputErrors) {
  const FileIndexMap map(cloud_with_gaps());
  for (const char* text : {
           R"([])",
           R"({})",
           R"({"hole_id": null})",
           R"({"hole_id": 3000000000})",
           R"({"hole_id": 1, "method": 3})",
           R"({"hole_id": 1, "geometry": []})",
           R"({"hole_id": 1, "geometry": {"candidate_rank": 0.5}})",
           R"({"hole_id": 1, "geometry": {"source_region": [1]}})",
           R"({"hole_id": 1, "geometry": {"source_region": [18446744073709551615]}})",
           R"({"hole_id": 1, "geometry": {"adjust": {"rotate_degrees": "90"}}})",
           R"({"hole_id": 1, "geometry": {"adjust": {"translate": [0, 0, "z"]}}})",
           R"({"hole_id": 1, "color": {"adjust": {"mirror": "yes"}}})",
       }) {
    try {
      hole_choice_from_json(json::parse(text), map, "choice");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("choice: ", 0), 0u) << e.what();
    }
  }
}

FillPlan sample_plan(const PointCloud& cloud) {
  HoleDetectionResult holes;
  for (int id : {4, 1}) {
    Hole h;
    h.id = id;
    h.radius = 1.5f;
    h.boundary = h.loop_order = {0, 1, 2};
    holes.holes.push_back(h);
  }
  FillPlan p;
  p.input_file = "scan.ply";
  p.input_points = FileIndexMap(cloud).file_points();
  p.holes = json::parse(holes_to_json(holes, cloud));
  p.method = FillMethod::Context;
  p.choices = {full_choice()};
  p.choices.push_back(HoleChoice{.hole_id = 1, .method = {}, .geometry = {}, .color = {}});
  return p;
}

TEST(FillPlanJson, RoundTrip) {
  const PointCloud cloud = cloud_with_gaps();
  const FileIndexMap map(cloud);
  const FillPlan p = sample_plan(cloud);
  const json j = plan_to_json(p, map);
  EXPECT_EQ(j["format"], "scanmend-plan");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["input"]["points"], 8);
  const FillPlan q = plan_from_json(j.dump(2), map, "plan.json");
  EXPECT_EQ(q.input_file, "scan.ply");
  EXPECT_EQ(q.input_points, 8);
  EXPECT_EQ(q.holes, p.holes);
  EXPECT_EQ(q.method, FillMethod::Context);
  ASSERT_EQ(q.choices.size(), 2u);
  expect_same(q.choices[0], p.choices[0]);
  expect_same(q.choices[1], p.choices[1]);
  // The holes read back as the holes written.
  const HoleDetectionResult h = holes_from_json(q.holes.dump(), cloud, "plan.json");
  ASSERT_EQ(h.holes.size(), 2u);
  EXPECT_EQ(h.holes[0].id, 4);
  EXPECT_EQ(plan_to_json(q, map), j);
}

TEST(FillPlanJson, RefusesPlansForAnotherInputOrMalformed) {
  const PointCloud cloud = cloud_with_gaps();
  const FileIndexMap map(cloud);
  const json good = plan_to_json(sample_plan(cloud), map);
  const auto edited = [&](const std::function<void(json&)>& edit) {
    json j = good;
    edit(j);
    return j.dump();
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not json {", "not valid JSON"},
      {"[1]", "not an object"},
      {edited([](json& j) { j["format"] = "other"; }), "format"},
      {edited([](json& j) { j["version"] = 2; }), "version 2"},
      {edited([](json& j) { j["input"]["points"] = 9; }), "different input"},
      {edited([](json& j) { j.erase("holes"); }), "holes"},
      {edited([](json& j) { j["choices"] = json::object(); }), "choices"},
      {edited([](json& j) { j["choices"][1]["hole_id"] = 7; }), "hole 7"},
      {edited([](json& j) { j["choices"][1]["hole_id"] = 4; }), "two choices for hole 4"},
      {edited([](json& j) { j["choices"][0]["geometry"]["source_region"] = {4}; }),
       "not a point of the input"},
      {edited([](json& j) { j["method"] = "best"; }), "method"},
  };
  for (const auto& [text, message] : bad) {
    try {
      plan_from_json(text, map, "plan.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("plan.json: ", 0), 0u) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace scanmend
