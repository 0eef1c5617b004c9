#include <fstream>
#include <sstream>

#include "commands.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_report_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"

namespace scanmend::cli {
namespace {

struct FillArgs {
  std::string input, output, holes, report, method = "context", ids;
  FillOptions options;
};

std::vector<int> parse_ids(const std::string& text) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || id < 0) throw CLI::ValidationError("--ids", "bad hole id " + item);
    ids.push_back(id);
  }
  return ids;
}

int run_fill(FillArgs& args, Session& session) {
  check_not_same_file(args.output, args.input);
  if (!args.report.empty()) check_not_same_file(args.report, args.input);
  ReadResult read = session.read_input(args.input);
  const PointCloud& cloud = read.cloud;

  HoleDetectionResult holes = session.holes_for(cloud, args.holes);
  args.options.method = args.method == "smooth" ? FillMethod::Smooth : FillMethod::Context;
  args.options.ids = parse_ids(args.ids);
  for (int id : args.options.ids) {
    bool found = false;
    for (const Hole& h : holes.holes)
      found = found || h.id == id;
    if (!found) throw InputError("--ids: no hole with id " + std::to_string(id));
  }
  args.options.progress = session.progress();

  session.begin_stage("fill");
  const FillResult result = fill_holes(cloud, holes, args.options);
  session.begin_stage("write");
  PlyWriteOptions wo;
  wo.comments = read.diagnostics.comments;
  wo.comments.push_back("scanmend fill: new points after the input's, hole_id -1 for input points");
  write_ply(args.output, filled_cloud(cloud, result), wo);
  if (!args.report.empty())
    write_file_atomically(args.report, fill_report_to_json(result, cloud).dump(2) + "\n");
  session.end_stage();
  std::size_t smooth = 0;
  for (const HoleFillReport& h : result.holes)
    smooth += h.method == FillMethod::Smooth;
  session.info("filled " + std::to_string(result.holes.size()) + " hole(s) (" +
               std::to_string(smooth) + " smooth), added " + std::to_string(result.added.size()) +
               " points; wrote " + args.output);
  return kOk;
}

}  // namespace

Handler add_fill_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<FillArgs>();
  FillOptions& o = args->options;
  CLI::App* sub = app.add_subcommand(
      "fill", "Fill holes with shape and colour copied from similar places (paper §5-6)");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("-o,--output", args->output, "Repaired PLY (input points first)")->required();
  sub->add_option("--holes", args->holes, "holes.json from `scanmend detect` (default: detect)");
  sub->add_option("--ids", args->ids, "Comma-separated hole ids to fill (default: all)");
  sub->add_option("--method", args->method, "context (copy similar patches) or smooth")
      ->check(CLI::IsMember({"context", "smooth"}));
  sub->add_option("--report", args->report, "Per-hole report JSON to write");
  sub->add_option("--min-similarity", o.min_similarity,
                  "Below this candidate score, fill smoothly instead")
      ->check(CLI::Range(0.0f, 1.0f));
  sub->add_option("--cover-factor", o.candidates.cover_factor,
                  "Candidate centres about this x hole radius apart")
      ->check(CLI::PositiveNumber);
  sub->add_option("--refine-count", o.candidates.refine_count,
                  "Best candidates refined in translation");
  sub->add_option("--top", o.candidates.top, "Candidates kept per channel in the report")
      ->check(CLI::PositiveNumber);
  return [args, &session] { return run_fill(*args, session); };
}

}  // namespace scanmend::cli
