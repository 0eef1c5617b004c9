#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include "scanmend/io/ply.h"
#include "support/data_path.h"

namespace scanmend {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// Runs the CLI with `args` (shell words), capturing stdout and stderr.
CliRun run_cli(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + SCANMEND_CLI + "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string sample() {
  return std::string("'") + SCANMEND_SAMPLE + "'";
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s)
    n += c == '\n';
  return n;
}

TEST(Cli, VersionAndHelp) {
  const auto dir = test::temp_dir("cli");
  const CliRun v = run_cli("--version", dir);
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("scanmend "), std::string::npos);
  for (const char* cmd :
       {"info", "convert", "normals", "detect", "render", "fill", "candidates", "serve"}) {
    const CliRun h = run_cli(std::string(cmd) + " --help", dir);
    EXPECT_EQ(h.code, 0) << cmd;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << cmd;
  }
}

TEST(Cli, UsageErrorsExitWithOne) {
  const auto dir = test::temp_dir("cli");
  EXPECT_EQ(run_cli("", dir).code, 1);
  EXPECT_EQ(run_cli("info", dir).code, 1);
  EXPECT_EQ(run_cli("frobnicate x.ply", dir).code, 1);
  EXPECT_EQ(run_cli("info " + sample() + " --threads -3", dir).code, 1);
  EXPECT_EQ(run_cli("info " + sample() + " --threads 100000", dir).code, 1);  // crashed OpenMP
  EXPECT_EQ(
      run_cli("render " + sample() + " -o " + (dir / "x.png").string() + " --size 12xq", dir).code,
      1);
  EXPECT_EQ(
      run_cli("fill " + sample() + " -o " + (dir / "x.ply").string() + " --seam-feather -1", dir)
          .code,
      1);
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
}

// NaN and infinities parse as floats and pass CLI11's range checks; before session 16 they were
// taken (a NaN gate is silently off) and `render --view nan,nan` crashed.
TEST(Cli, NonFiniteNumbersAreUsageErrors) {
  const auto dir = test::temp_dir("cli");
  const std::string fill = "fill " + sample() + " -o '" + (dir / "x.ply").string() + "' ";
  const std::string render = "render " + sample() + " -o '" + (dir / "x.png").string() + "' ";
  for (const std::string& args :
       {fill + "--max-warp-roughening nan", fill + "--min-band-fitness nan",
        fill + "--seam-feather inf", fill + "--donor-scale -inf", fill + "--cover-factor 1e400",
        fill + "--max-warp-roughening 1e39",
        "detect " + sample() + " -o '" + (dir / "h.json").string() + "' --cell-size nan",
        render + "--view-radius nan", render + "--view nan,nan", render + "--view 10,inf",
        render + "--look-at 1,nan,2"}) {
    const CliRun r = run_cli(args, dir);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("finite number"), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.ply"));
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_FALSE(fs::exists(dir / "h.json"));
}

// A holes.json whose hole lies beyond the points' usable range (core/point_cloud.h) stopped the
// fill with an internal error from a kd-tree (exit 3); it is bad input.
TEST(Cli, HoleBeyondTheCoordinateRangeIsBadInput) {
  const auto dir = test::temp_dir("cli");
  for (const std::string hole : {R"("center": [1e30, 0, 0], "radius": 1, "normal": [1, 0, 0])",
                                 R"("center": [0, 0, 0], "radius": 1e30, "normal": [1, 0, 0])"}) {
    const fs::path holes = dir / "holes.json";
    std::ofstream(holes) << R"({"points": 4299, "holes": [{"id": 0, )" << hole
                         << R"(, "boundary": [0, 1, 2, 3, 4, 5, 6, 7, 8]}], "border": []})";
    const CliRun r = run_cli("fill " + sample() + " -o '" + (dir / "x.ply").string() +
                                 "' --holes '" + holes.string() + "'",
                             dir);
    EXPECT_EQ(r.code, 2) << hole << "\n" << r.err;
    EXPECT_NE(r.err.find("beyond ±1e18"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.ply"));
  }
}

TEST(Cli, BadInputExitsWithTwoAndOneLine) {
  const auto dir = test::temp_dir("cli");
  const CliRun missing = run_cli("info '" + (dir / "none.ply").string() + "'", dir);
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(lines(missing.err), 1u) << missing.err;
  EXPECT_NE(missing.err.find("none.ply"), std::string::npos);

  const fs::path bad = dir / "truncated.ply";
  std::ofstream(bad) << "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\nabc";
  const fs::path out = dir / "out.ply";
  const CliRun r = run_cli("convert '" + bad.string() + "' -o '" + out.string() + "'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "no partial output on bad input";
}

TEST(Cli, ReaderWarningNamesTheFileOnceAndIsPrintedOnce) {
  const auto dir = test::temp_dir("cli");
  const fs::path dup = dir / "dup.ply";
  std::ofstream(dup) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n0 0 0\n";
  const CliRun r = run_cli("info '" + dup.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  const std::string name = dup.string();
  const std::size_t first = r.err.find(name);
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(name, first + name.size()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("merged 1"), std::string::npos) << r.err;
}

// A coordinate of 1e30 among points in [0, 1] used to crash detection (its squared distances
// overflow): it is dropped with the NaN points, or refused with --nan-error.
TEST(Cli, OutOfRangeCoordinateIsDroppedWithAWarning) {
  const auto dir = test::temp_dir("cli");
  const fs::path far = dir / "far.ply";
  {
    std::ofstream f(far);
    f << "ply\nformat ascii 1.0\nelement vertex 401\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        f << i * 0.05 << ' ' << j * 0.05 << " 0\n";
    f << "1e30 0 0\n";
  }
  const fs::path holes = dir / "h.json";
  const CliRun r = run_cli("detect '" + far.string() + "' -o '" + holes.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 1 points with a NaN/Inf or out-of-range"), std::string::npos)
      << r.err;
  std::ifstream in(holes);
  EXPECT_EQ(nlohmann::json::parse(in).at("points").get<int>(), 401);
  const CliRun strict = run_cli("--nan-error info '" + far.string() + "'", dir);
  EXPECT_EQ(strict.code, 2) << strict.err;
  EXPECT_EQ(lines(strict.err), 1u) << strict.err;
  EXPECT_NE(strict.err.find("point 400"), std::string::npos) << strict.err;
}

TEST(Cli, RefusesToOverwriteTheInput) {
  const auto dir = test::temp_dir("cli");
  const fs::path copy = dir / "in.ply";
  fs::copy_file(SCANMEND_SAMPLE, copy);
  const auto before = fs::file_size(copy);
  const CliRun r = run_cli("normals '" + copy.string() + "' -o '" + copy.string() + "'", dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(fs::file_size(copy), before);
  EXPECT_EQ(read_ply(copy).cloud.size(), read_ply(SCANMEND_SAMPLE).cloud.size());
}

TEST(Cli, InfoReportsTheSample) {
  const auto dir = test::temp_dir("cli");
  const CliRun r = run_cli("info --json " + sample(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"].get<int>(), 4299);
  EXPECT_TRUE(j["colors"].get<bool>());
  EXPECT_TRUE(j["normals"].get<bool>());
  EXPECT_GT(j["spacing"]["mean_nn"].get<double>(), 0.3);
  EXPECT_LT(j["spacing"]["mean_nn"].get<double>(), 1.0);
  // The holes `detect` finds (issue 3), and none looked for with --no-holes.
  const CliRun d = run_cli("detect " + sample() + " -o " + (dir / "h.json").string(), dir);
  ASSERT_EQ(d.code, 0) << d.err;
  std::ifstream in(dir / "h.json");
  const auto detected = nlohmann::json::parse(in);
  EXPECT_EQ(j["holes"]["holes"].get<std::size_t>(), detected["holes"].size());
  EXPECT_EQ(j["holes"]["border_points"].get<std::size_t>(), detected["border"].size());
  EXPECT_TRUE(j["holes"]["depth_frame"].is_null());
  const CliRun plain = run_cli("info " + sample(), dir);
  EXPECT_NE(plain.out.find("holes:      " + std::to_string(detected["holes"].size()) + " "),
            std::string::npos)
      << plain.out;
  const CliRun skip = run_cli("info --json --no-holes " + sample(), dir);
  ASSERT_EQ(skip.code, 0) << skip.err;
  EXPECT_TRUE(nlohmann::json::parse(skip.out)["holes"].is_null());
}

TEST(Cli, NormalsConvertAndStatsWriteOutputsQuietly) {
  const auto dir = test::temp_dir("cli");
  const fs::path out = dir / "n.ply", stats = dir / "stats.json", ascii = dir / "a.ply";
  const CliRun r = run_cli("normals " + sample() + " -o '" + out.string() + "' --quiet --stats '" +
                               stats.string() + "' --threads 1",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet and no TTY: nothing on stderr, got: " << r.err;
  const PointCloud n = read_ply(out).cloud;
  ASSERT_EQ(n.size(), 4299u);
  ASSERT_TRUE(n.has_normals());
  ASSERT_TRUE(n.has_colors());
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_GT(j["peak_rss_mb"].get<double>(), 0);
  std::vector<std::string> names;
  for (const auto& s : j["stages"])
    names.push_back(s["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"read", "knn", "normals", "orient", "write"}));

  ASSERT_EQ(run_cli("convert '" + out.string() + "' -o '" + ascii.string() + "' --ascii", dir).code,
            0);
  std::ifstream in(ascii);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(second, "format ascii 1.0");
  EXPECT_EQ(read_ply(ascii).cloud.positions, n.positions);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "temporary file left: " << entry.path();
}

TEST(Cli, NormalsAreTheSameWhateverTheThreadCount) {
  const auto dir = test::temp_dir("cli");
  const fs::path a = dir / "a.ply", b = dir / "b.ply";
  ASSERT_EQ(run_cli("normals " + sample() + " -o '" + a.string() + "' --threads 1", dir).code, 0);
  ASSERT_EQ(run_cli("normals " + sample() + " -o '" + b.string() + "' --threads 2", dir).code, 0);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string da((std::istreambuf_iterator<char>(fa)), {}),
      db((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(da, db);
}

TEST(Cli, DetectWritesHolesJsonAndRenderAPicture) {
  const auto dir = test::temp_dir("cli");
  const fs::path holes = dir / "holes.json", marked = dir / "marked.ply", png = dir / "x.png";
  const CliRun d = run_cli(
      "detect " + sample() + " -o '" + holes.string() + "' --marked '" + marked.string() + "' -q",
      dir);
  ASSERT_EQ(d.code, 0) << d.err;
  const auto j = nlohmann::json::parse(std::ifstream(holes));
  EXPECT_EQ(j["points"].get<int>(), 4299);
  ASSERT_TRUE(j["holes"].is_array());
  for (const auto& h : j["holes"]) {
    EXPECT_EQ(h["center"].size(), 3u);
    EXPECT_GT(h["radius"].get<double>(), 0);
    for (const auto& i : h["boundary"])
      EXPECT_LT(i.get<int>(), 4299);
  }
  EXPECT_EQ(read_ply(marked).cloud.size(), 4299u);
  const CliRun r = run_cli("render " + sample() + " -o '" + png.string() +
                               "' --size 160x120 --holes '" + holes.string() + "' -q",
                           dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(png, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), 8);
  EXPECT_EQ(std::string(magic.data() + 1, 3), "PNG");
}

}  // namespace
}  // namespace scanmend
