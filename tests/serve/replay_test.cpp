// `scanmend fill --plan` replays what `scanmend serve` saved (issue 5's replay check): the plan
// saved by the handlers, replayed by the command line, gives the same file, byte for byte.
#include <cstdlib>

#include "scanmend/io/ply.h"
#include "serve_fixture.h"

namespace scanmend {
namespace {

using nlohmann::json;
using test::body_json;
using test::call;

std::string quote(const std::filesystem::path& p) {
  std::string q = "'";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "'" + s + "'"
  q += p.string();
  q += '\'';
  return q;
}

/// Runs the CLI; returns its exit code.
int run_cli(const std::string& args, const std::filesystem::path& dir) {
  const std::string command =
      std::string("'") + SCANMEND_CLI + "' --quiet " + args + " 2> " + quote(dir / "stderr.txt");
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expect_replay_matches(ServeApp& app, const std::filesystem::path& dir) {
  const HttpResponse saved = call(app, "POST", "/api/save");
  ASSERT_EQ(saved.status, 200) << saved.body;
  ASSERT_EQ(run_cli("fill " + quote(SCANMEND_SAMPLE_PLY) + " --plan " +
                        quote(dir / "out.plan.json") + " -o " + quote(dir / "replay.ply"),
                    dir),
            0)
      << test::read_text(dir / "stderr.txt");
  const std::string a = test::read_text(dir / "out.ply"), b = test::read_text(dir / "replay.ply");
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "the replay wrote different bytes";
  const PointCloud replay = read_ply(dir / "replay.ply").cloud;
  EXPECT_EQ(replay.size(), body_json(saved)["points"]);
}

TEST(ServeReplay, PlanWithCandidatesMirrorTurnAndColourRankReplaysExactly) {
  std::filesystem::path dir;
  auto app = test::make_sample_app(&dir);
  for (const json& choice : {
           json{{"hole_id", 0}, {"geometry", {{"adjust", {{"mirror", true}}}}}},
           json{{"hole_id", 2},
                {"geometry",
                 {{"candidate_rank", 1},
                  {"adjust", {{"rotate_degrees", 20}, {"translate", {0.2, 0, 0}}}}}},
                {"color", {{"candidate_rank", 2}}}},
           json{{"hole_id", 1}, {"method", "smooth"}},
       })
    ASSERT_EQ(call(*app, "POST", "/api/apply", choice.dump()).status, 200) << choice;
  // An undone fill is not in the plan.
  ASSERT_EQ(call(*app, "POST", "/api/undo").status, 200);
  expect_replay_matches(*app, dir);
  const json plan = json::parse(test::read_text(dir / "out.plan.json"));
  EXPECT_EQ(plan["choices"].size(), 2u);
}

// Hole 1 of the sample has no similar patch: the user draws the source by hand (§5.3).
TEST(ServeReplay, HandDrawnSourceRegionReplaysExactly) {
  std::filesystem::path dir;
  auto app = test::make_sample_app(&dir);
  const HttpResponse sel =
      call(*app, "POST", "/api/select", test::ring_selection(*app, 5.f).dump());
  ASSERT_EQ(sel.status, 200) << sel.body;
  const json region = body_json(sel)["selection"];
  const json choice = {{"hole_id", 1},
                       {"geometry", {{"source_region", region}}},
                       {"color", {{"source_region", region}}}};
  const HttpResponse r = call(*app, "POST", "/api/apply", choice.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  expect_replay_matches(*app, dir);
}

TEST(ServeReplay, EmptyPlanWritesTheInputAndForeignPlansAreRefused) {
  std::filesystem::path dir;
  auto app = test::make_sample_app(&dir);
  expect_replay_matches(*app, dir);  // nothing applied: the input with hole_id -1

  json plan = json::parse(test::read_text(dir / "out.plan.json"));
  plan["input"]["points"] = 12;
  std::ofstream(dir / "foreign.json") << plan.dump();
  EXPECT_EQ(run_cli("fill " + quote(SCANMEND_SAMPLE_PLY) + " --plan " +
                        quote(dir / "foreign.json") + " -o " + quote(dir / "x.ply"),
                    dir),
            2);
  EXPECT_NE(test::read_text(dir / "stderr.txt").find("different input"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
  // --plan decides the holes and ids itself.
  EXPECT_EQ(run_cli("fill " + quote(SCANMEND_SAMPLE_PLY) + " --plan " +
                        quote(dir / "out.plan.json") + " --ids 1 -o " + quote(dir / "x.ply"),
                    dir),
            1);
}

}  // namespace
}  // namespace scanmend
