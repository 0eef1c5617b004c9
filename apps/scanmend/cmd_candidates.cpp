#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_report_json.h"
#include "scanmend/io/atomic_file.h"

namespace scanmend::cli {
namespace {

struct CandidatesArgs {
  std::string input, output, holes;
  int hole = 0;
  CandidateOptions options;
};

int run_candidates(CandidatesArgs& args, Session& session) {
  if (!args.output.empty()) check_not_same_file(args.output, args.input);
  ReadResult read = session.read_input(args.input);
  const PointCloud& cloud = read.cloud;
  HoleDetectionResult holes = session.holes_for(cloud, args.holes);
  bool found = false;
  for (const Hole& h : holes.holes)
    found = found || h.id == args.hole;
  if (!found)
    throw InputError("--hole: no hole with id " + std::to_string(args.hole) + " (" +
                     std::to_string(holes.holes.size()) + " detected)");
  session.begin_stage("candidates");
  const CandidateRanking ranking = rank_hole_candidates(cloud, holes, args.hole, args.options);
  const std::string text = ranking_to_json(ranking, args.hole, cloud).dump(2) + "\n";
  session.end_stage();
  if (args.output.empty()) {
    std::cout << text;
  } else {
    write_file_atomically(args.output, text);
    session.info("wrote " + args.output);
  }
  return kOk;
}

}  // namespace

Handler add_candidates_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<CandidatesArgs>();
  CLI::App* sub = app.add_subcommand(
      "candidates", "Rank the source patches for one hole (geometry and colour) as JSON");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("--hole", args->hole, "Hole id")->required()->check(CLI::NonNegativeNumber);
  sub->add_option("--top", args->options.top, "Candidates per channel")->check(CLI::PositiveNumber);
  sub->add_option("--holes", args->holes, "holes.json from `scanmend detect` (default: detect)");
  sub->add_option("-o,--output", args->output, "JSON file to write (default: stdout)");
  return [args, &session] { return run_candidates(*args, session); };
}

}  // namespace scanmend::cli
