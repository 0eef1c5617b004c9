// The request handlers of `scanmend serve` (serve_app.h) on the sample, without sockets: every
// endpoint with a good request, and malformed requests answered with the documented status and
// a one-line JSON error.
#include "scanmend/serve/serve_app.h"

#include <cstring>

#include "scanmend/core/error.h"
#include "scanmend/fill/fill_plan_json.h"
#include "scanmend/io/ply.h"
#include "serve_fixture.h"

namespace scanmend {
namespace {

using nlohmann::json;
using test::body_json;
using test::call;

class ServeAppTest : public ::testing::Test {
 protected:
  void SetUp() override { app_ = test::make_sample_app(&dir_); }
  ServeApp& app() { return *app_; }

  json apply(const json& choice) {
    const HttpResponse r = call(app(), "POST", "/api/apply", choice.dump());
    EXPECT_EQ(r.status, 200) << r.body;
    return body_json(r);
  }
  std::vector<int> applied_ids() {
    std::vector<int> ids;
    const json state = body_json(call(app(), "GET", "/api/state"));
    for (const json& a : state["applied"])
      ids.push_back(a["hole_id"].get<int>());
    return ids;
  }

  std::filesystem::path dir_;
  std::unique_ptr<ServeApp> app_;
};

TEST_F(ServeAppTest, CloudAndHolesDescribeTheInput) {
  const json c = body_json(call(app(), "GET", "/api/cloud"));
  EXPECT_EQ(c["file"], "chameleon_holes.ply");
  EXPECT_EQ(c["points"], app().cloud().size());
  EXPECT_EQ(c["has_colors"], true);
  EXPECT_GT(c["spacing"].get<float>(), 0.f);
  EXPECT_EQ(c["budget"], 1000000);
  // The bounding sphere holds every point.
  const Vec3f center(c["center"][0].get<float>(), c["center"][1].get<float>(),
                     c["center"][2].get<float>());
  for (const Vec3f& p : app().cloud().positions)
    ASSERT_LE((p - center).norm(), c["radius"].get<float>() * 1.0001f);

  const json h = body_json(call(app(), "GET", "/api/holes"));
  const json file = json::parse(test::read_text(SCANMEND_SAMPLE_HOLES));
  ASSERT_EQ(h["holes"].size(), file["holes"].size());
  for (std::size_t k = 0; k < h["holes"].size(); ++k) {
    EXPECT_EQ(h["holes"][k]["id"], file["holes"][k]["id"]);
    EXPECT_EQ(h["holes"][k]["boundary"], file["holes"][k]["boundary"]);
    EXPECT_EQ(h["holes"][k]["applied"], false);
  }
  EXPECT_TRUE(h.contains("border"));
  EXPECT_TRUE(h.contains("spacing"));
}

TEST_F(ServeAppTest, PointsAreAnEvenStrideSubsampleInTheDocumentedLayout) {
  const PointCloud& cloud = app().cloud();
  const std::size_t n_all = cloud.size(), budget = 1500;
  const HttpResponse r =
      call(app(), "GET", "/api/points", "", {{"budget", std::to_string(budget)}});
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/octet-stream");
  ASSERT_EQ(r.headers.front().first, "X-Point-Count");
  EXPECT_EQ(r.headers.front().second, std::to_string(budget));
  ASSERT_EQ(r.body.size(), budget * (12 + 3 + 12 + 4));
  const char* b = r.body.data();
  for (std::size_t k = 0; k < budget; k += 97) {
    const std::size_t i = k * n_all / budget;
    float pos[3], nrm[3];
    std::uint32_t index = 0;
    std::memcpy(pos, b + 12 * k, 12);
    const auto* rgb = reinterpret_cast<const unsigned char*>(b + 12 * budget + 3 * k);
    std::memcpy(nrm, b + 15 * budget + 12 * k, 12);
    std::memcpy(&index, b + 27 * budget + 4 * k, 4);
    EXPECT_EQ(index, cloud.source_index_of(Index(i)));
    EXPECT_EQ(pos[0], cloud.positions[i].x());
    EXPECT_EQ(pos[2], cloud.positions[i].z());
    EXPECT_EQ(nrm[1], cloud.normals[i].y());
    EXPECT_EQ(int(rgb[1]), int(std::lround(cloud.colors[i].y() * 255)));
  }
  // Budgets are clamped to [1000, N]; the default is the whole cloud here.
  EXPECT_EQ(call(app(), "GET", "/api/points", "", {{"budget", "3"}}).body.size(), 1000u * 31);
  EXPECT_EQ(call(app(), "GET", "/api/points").body.size(), n_all * 31);
  EXPECT_EQ(call(app(), "GET", "/api/points", "", {{"budget", "99999999"}}).body.size(),
            n_all * 31);
}

TEST_F(ServeAppTest, CandidatesAreRankedBestFirstAndCached) {
  const json c = body_json(call(app(), "GET", "/api/holes/2/candidates", "", {{"top", "3"}}));
  EXPECT_EQ(c["hole_id"], 2);
  EXPECT_GT(c["context_radius"].get<float>(), 0.f);
  ASSERT_FALSE(c["geometry"].empty());
  EXPECT_EQ(c["geometry"].size(), 3u);
  EXPECT_FALSE(c["color"].empty());  // the sample has colours
  for (std::size_t k = 0; k < c["geometry"].size(); ++k) {
    EXPECT_EQ(c["geometry"][k]["rank"], k);
    if (k) {
      EXPECT_LE(c["geometry"][k]["score"], c["geometry"][k - 1]["score"]);
    }
    for (const char* key : {"center", "center_index", "rotation", "mirrored", "patch_points"})
      EXPECT_TRUE(c["geometry"][k].contains(key)) << key;
  }
  // The same answer again (from the preparation's cache).
  EXPECT_EQ(body_json(call(app(), "GET", "/api/holes/2/candidates", "", {{"top", "3"}})), c);
  // Hole 1 of the sample has no similar patch: empty lists, not an error.
  const json none = body_json(call(app(), "GET", "/api/holes/1/candidates"));
  EXPECT_TRUE(none["geometry"].empty());
}

TEST_F(ServeAppTest, PreviewPlacesTheSourcePatchOnTheHoleAndMirrorFlipsIt) {
  const Hole& hole = app().holes().holes[0];
  const json plain = body_json(call(app(), "POST", "/api/preview", R"({"hole_id": 0})"));
  EXPECT_EQ(plain["hole_id"], 0);
  ASSERT_EQ(plain["transform"].size(), 16u);
  const std::size_t n = plain["source_indices"].size();
  ASSERT_GT(n, 10u);
  ASSERT_EQ(plain["positions"].size(), 3 * n);
  EXPECT_EQ(plain["colors"].size(), 3 * n);
  Vec3f centroid = Vec3f::Zero();
  for (std::size_t i = 0; i < n; ++i)
    centroid +=
        Vec3f(plain["positions"][3 * i].get<float>(), plain["positions"][3 * i + 1].get<float>(),
              plain["positions"][3 * i + 2].get<float>()) /
        float(n);
  EXPECT_LT((centroid - hole.center).norm(), 2.f * hole.radius);

  const auto det3 = [](const json& t) {
    Eigen::Matrix3f m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        m(r, c) = t[4 * r + c].get<float>();
    return m.determinant();
  };
  const json mirrored =
      body_json(call(app(), "POST", "/api/preview",
                     R"({"hole_id": 0, "geometry": {"adjust": {"mirror": true}}})"));
  EXPECT_NEAR(det3(plain["transform"]), -det3(mirrored["transform"]), 1e-3f);
  EXPECT_EQ(mirrored["source_indices"], plain["source_indices"]);
  EXPECT_EQ(plain["transform"][12], 0.f);  // row-major: the last row is (0, 0, 0, 1)
  EXPECT_EQ(plain["transform"][15], 1.f);
}

TEST_F(ServeAppTest, ApplyUndoRedoFollowTheHistory) {
  EXPECT_EQ(call(app(), "POST", "/api/undo").status, 409);
  EXPECT_EQ(call(app(), "POST", "/api/redo").status, 409);

  const json a0 = apply({{"hole_id", 0}});
  EXPECT_EQ(a0["hole_id"], 0);
  EXPECT_GT(a0["points_added"].get<int>(), 0);
  EXPECT_EQ(a0["added"]["positions"].size(), 3 * a0["points_added"].get<std::size_t>());
  EXPECT_EQ(a0["state"]["can_undo"], true);
  EXPECT_EQ(a0["state"]["can_redo"], false);
  EXPECT_EQ(body_json(call(app(), "GET", "/api/holes"))["holes"][0]["applied"], true);

  const json a1 = apply({{"hole_id", 1}, {"method", "smooth"}});
  EXPECT_EQ(a1["method"], "smooth");
  EXPECT_EQ(applied_ids(), (std::vector<int>{0, 1}));
  const json added = body_json(call(app(), "GET", "/api/added"));
  EXPECT_EQ(added["hole_ids"].size(),
            a0["points_added"].get<std::size_t>() + a1["points_added"].get<std::size_t>());
  EXPECT_EQ(body_json(call(app(), "GET", "/api/state"))["total_added"], added["hole_ids"].size());

  json s = body_json(call(app(), "POST", "/api/undo"))["state"];
  EXPECT_EQ(s["applied"].size(), 1u);
  EXPECT_EQ(s["can_redo"], true);
  s = body_json(call(app(), "POST", "/api/redo"))["state"];
  EXPECT_EQ(applied_ids(), (std::vector<int>{0, 1}));
  EXPECT_EQ(s["can_redo"], false);

  // Re-applying hole 0 replaces its fill and moves it to the end of the apply order.
  apply({{"hole_id", 0}, {"geometry", {{"adjust", {{"mirror", true}}}}}});
  EXPECT_EQ(applied_ids(), (std::vector<int>{1, 0}));
  // Undo, then a new apply, drops the redo state.
  call(app(), "POST", "/api/undo");
  apply({{"hole_id", 2}});
  EXPECT_EQ(applied_ids(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(call(app(), "POST", "/api/redo").status, 409);
  for (int k = 0; k < 3; ++k)  // back through [0, 1], [0], []
    EXPECT_EQ(call(app(), "POST", "/api/undo").status, 200);
  EXPECT_TRUE(applied_ids().empty());
  EXPECT_EQ(call(app(), "POST", "/api/undo").status, 409);
  EXPECT_EQ(body_json(call(app(), "GET", "/api/added"))["positions"].size(), 0u);
}

TEST_F(ServeAppTest, MalformedRequestsGetTheDocumentedStatus) {
  struct Case {
    const char* method;
    const char* path;
    std::string body;
    int status;
  };
  const std::string big_index =
      R"({"hole_id": 0, "geometry": {"source_region": [1, 2, 99999999]}})";
  const std::vector<Case> cases = {
      {"POST", "/api/apply", "{bad json", 400},
      {"POST", "/api/apply", "[1, 2]", 400},
      {"POST", "/api/apply", "", 400},
      {"POST", "/api/apply", R"({"method": "smooth"})", 400},
      {"POST", "/api/apply", R"({"hole_id": "0"})", 400},
      {"POST", "/api/apply", R"({"hole_id": -1})", 400},
      {"POST", "/api/apply", R"({"hole_id": 1.5})", 400},
      {"POST", "/api/apply", R"({"hole_id": 77})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "method": "magic"})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"candidate_rank": 99}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"candidate_rank": -2}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"candidate_rank": "1"}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "color": {"candidate_rank": 99}})", 400},
      {"POST", "/api/apply", big_index, 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"source_region": [1, 2]}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"source_region": "all"}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"adjust": {"mirror": 1}}})", 400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"adjust": {"translate": [1, 2]}}})",
       400},
      {"POST", "/api/apply", R"({"hole_id": 0, "geometry": {"adjust": {"rotate_degrees": 1e300}}})",
       400},
      {"POST", "/api/preview", R"({"hole_id": 9})", 400},
      {"POST", "/api/preview", "null", 400},
      {"POST", "/api/preview", R"({"hole_id": 1})", 409},  // no candidate: draw a region
      {"GET", "/api/holes/abc/candidates", "", 400},
      {"GET", "/api/holes/12/candidates", "", 400},
      {"GET", "/api/holes/-1/candidates", "", 400},
      {"POST", "/api/select", R"({"curve": [[0, 0, 0], [1, 1, 1]]})", 400},
      {"POST", "/api/select", R"({"curve": [[0, 0, 0], [1, 1], [2, 2, 2]]})", 400},
      {"POST", "/api/select", R"({"curve": "circle"})", 400},
      {"POST", "/api/select", R"({"curve": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "combine": "xor"})",
       400},
      {"POST", "/api/select",
       R"({"curve": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "combine": "union", "selection": [-4]})",
       400},
      {"POST", "/api/select", R"({"curve": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "seed": [1]})", 400},
      {"GET", "/api/nothing", "", 404},
      {"GET", "/api", "", 404},
      {"GET", "/no-such-page.js", "", 404},
      {"GET", "/api/holes/1/candidates/extra", "", 404},
      {"GET", "/api/apply", "", 405},
      {"POST", "/api/cloud", "{}", 405},
      {"DELETE", "/api/state", "", 405},
      {"PUT", "/index.html", "", 405},
      {"POST", "/api/holes/0/candidates", "", 405},
      {"POST", "/api/undo", "", 409},
      {"POST", "/api/redo", "", 409},
  };
  for (const Case& c : cases) {
    const HttpResponse r = call(app(), c.method, c.path, c.body);
    EXPECT_EQ(r.status, c.status) << c.method << ' ' << c.path << ' ' << c.body << " → " << r.body;
    const json j = body_json(r);
    ASSERT_TRUE(j.contains("error") && j["error"].is_string()) << r.body;
    EXPECT_EQ(j["error"].get<std::string>().find('\n'), std::string::npos);
  }
  const auto query = [&](const char* path, const char* key, const char* value) {
    return call(app(), "GET", path, "", {{key, value}}).status;
  };
  EXPECT_EQ(query("/api/points", "budget", "lots"), 400);
  EXPECT_EQ(query("/api/points", "budget", "-5"), 400);
  EXPECT_EQ(query("/api/holes/0/candidates", "top", "0"), 400);
  EXPECT_EQ(query("/api/holes/0/candidates", "top", "x"), 400);
  // Nothing was applied by the bad requests, and the app still answers.
  EXPECT_TRUE(applied_ids().empty());
  EXPECT_EQ(call(app(), "POST", "/api/apply", R"({"hole_id": 0})").status, 200);
}

TEST_F(ServeAppTest, StaticAssetsComeFromTheLookup) {
  for (const char* path : {"/", "/index.html"}) {
    const HttpResponse r = call(app(), "GET", path);
    EXPECT_EQ(r.status, 200);
    EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
    EXPECT_NE(r.body.find("<title>scanmend</title>"), std::string::npos);
  }
  EXPECT_EQ(call(app(), "HEAD", "/index.html").status, 200);
}

// The §5.3 selection: a closed curve around a point of the surface selects the side holding the
// seed, and union / subtract combine it with the page's current selection.
TEST_F(ServeAppTest, SelectByCurveAndCombineSelections) {
  const PointCloud& cloud = app().cloud();
  Index seed = 0;
  const json request = test::ring_selection(app(), 4.f, &seed);
  const HttpResponse r = call(app(), "POST", "/api/select", request.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  const json sel = body_json(r);
  const auto& inside = sel["selection"];
  ASSERT_GT(inside.size(), 5u);
  EXPECT_LT(inside.size(), cloud.size() / 4);
  EXPECT_GE(sel["components"].get<int>(), 2);
  EXPECT_GT(sel["band_points"].get<int>(), 0);
  EXPECT_TRUE(std::is_sorted(inside.begin(), inside.end()));
  EXPECT_NE(std::find(inside.begin(), inside.end(), cloud.source_index_of(seed)), inside.end());

  json sub = request;
  sub["combine"] = "subtract";
  sub["selection"] = inside;
  EXPECT_TRUE(body_json(call(app(), "POST", "/api/select", sub.dump()))["selection"].empty());
  json uni = request;
  uni["combine"] = "union";
  uni["selection"] = {0, 1, 2};
  const json merged = body_json(call(app(), "POST", "/api/select", uni.dump()))["selection"];
  EXPECT_GE(merged.size(), inside.size());
  EXPECT_EQ(merged[0], 0);

  // The selection is a valid hand-drawn source region for a fill.
  const json a = apply({{"hole_id", 2}, {"geometry", {{"source_region", inside}}}});
  EXPECT_GT(a["points_added"].get<int>(), 0);
  const json plan = body_json(call(app(), "GET", "/api/plan"));
  EXPECT_EQ(plan["choices"][0]["geometry"]["source_region"], inside);
}

TEST_F(ServeAppTest, SaveWritesTheRepairedCloudAndThePlan) {
  apply({{"hole_id", 1}});
  apply({{"hole_id", 0}, {"geometry", {{"adjust", {{"rotate_degrees", 30}}}}}});
  apply({{"hole_id", 2}, {"color", {{"candidate_rank", 1}}}});
  const HttpResponse r = call(app(), "POST", "/api/save");
  ASSERT_EQ(r.status, 200) << r.body;
  const json s = body_json(r);
  EXPECT_EQ(s["output"], (dir_ / "out.ply").string());
  EXPECT_EQ(s["plan"], (dir_ / "out.plan.json").string());

  const PointCloud saved = read_ply(dir_ / "out.ply").cloud;
  const PointCloud expected = app().repaired();
  ASSERT_EQ(saved.size(), expected.size());
  EXPECT_EQ(s["points"], saved.size());
  const PointCloud& input = app().cloud();
  for (Index i = 0; i < input.size(); ++i)
    ASSERT_EQ(saved.positions[i], input.positions[i]) << i;  // input unchanged and in order
  const ScalarField* ids = saved.find_field("hole_id");
  ASSERT_NE(ids, nullptr);
  // New points in hole order (0 then 1), as `scanmend fill` writes them.
  EXPECT_EQ(ids->values[input.size() - 1], -1);
  EXPECT_EQ(ids->values[input.size()], 0);
  EXPECT_EQ(ids->values.back(), 2);

  const std::string plan_text = test::read_text(dir_ / "out.plan.json");
  EXPECT_EQ(json::parse(plan_text), body_json(call(app(), "GET", "/api/plan")));
  const FillPlan plan = plan_from_json(plan_text, FileIndexMap(input), "plan");
  ASSERT_EQ(plan.choices.size(), 3u);
  EXPECT_EQ(plan.choices[0].hole_id, 1);  // apply order
  EXPECT_EQ(plan.choices[1].geometry.adjust.rotate_degrees, 30.f);
  ASSERT_TRUE(plan.choices[2].color.has_value());
  EXPECT_EQ(plan.choices[2].color->candidate_rank, 1);
  EXPECT_EQ(plan.input_file, "chameleon_holes.ply");
}

TEST(ServeApp, SaveWithoutOutputIsAConflictAndOutputMayNotBeTheInput) {
  auto app = test::make_sample_app(nullptr, "");
  const HttpResponse r = call(*app, "POST", "/api/save");
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(body_json(r)["error"].get<std::string>().find("--output"), std::string::npos);

  ReadResult read = read_point_cloud(SCANMEND_SAMPLE_PLY);
  ServeOptions options;
  options.input = SCANMEND_SAMPLE_PLY;
  options.output = SCANMEND_SAMPLE_PLY;
  EXPECT_THROW(ServeApp app2(read.cloud, HoleDetectionResult{}, options), ProcessingError);
}

}  // namespace
}  // namespace scanmend
