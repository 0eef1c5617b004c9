#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/fill/donors.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/fill_plan_json.h"
#include "scanmend/fill/fill_report_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"
#include "scanmend/serve/serve_app.h"

namespace scanmend::cli {
namespace {

struct FillArgs {
  std::string input, output, holes, report, method = "context", ids, plan;
  std::vector<std::string> donors;
  FillOptions options;
  DonorOptions donor_options;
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

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open plan file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int run_fill(FillArgs& args, Session& session) {
  check_not_same_file(args.output, args.input);
  if (!args.report.empty()) check_not_same_file(args.report, args.input);
  for (const std::string& d : args.donors) {
    check_not_same_file(args.output, d);
    if (!args.report.empty()) check_not_same_file(args.report, d);
  }
  if (args.donor_options.donor_only && args.donors.empty())
    throw CLI::ValidationError("--donor-only", "needs at least one --donor");
  ReadResult read = session.read_input(args.input);
  const PointCloud& cloud = read.cloud;
  // Donors go through the same readers and bad-input rules; any error names the donor's file
  // and happens before anything is written.
  std::vector<ReadResult> donor_reads;
  std::vector<Donor> donors;
  for (const std::string& d : args.donors)
    donor_reads.push_back(session.read_input(d));
  for (std::size_t k = 0; k < args.donors.size(); ++k)
    donors.push_back(
        {std::filesystem::path(args.donors[k]).filename().string(), &donor_reads[k].cloud});

  HoleDetectionResult holes;
  args.options.method = args.method == "smooth" ? FillMethod::Smooth : FillMethod::Context;
  bool fill_nothing = false;
  if (!args.plan.empty()) {
    // A plan of `scanmend serve` (fill_plan_json.h): its holes, exactly its holes' choices.
    check_not_same_file(args.output, args.plan);
    session.begin_stage("read plan");
    const FileIndexMap map(cloud);
    const FillPlan plan = plan_from_json(read_text_file(args.plan), map, args.plan);
    holes = holes_from_json(plan.holes.dump(), cloud, args.plan);
    session.end_stage();
    args.options.method = plan.method;
    args.options.choices = plan.choices;
    for (const HoleChoice& c : plan.choices)
      args.options.ids.push_back(c.hole_id);
    fill_nothing = plan.choices.empty();  // empty ids would fill every hole
  } else {
    holes = session.holes_for(cloud, args.holes);
    args.options.ids = parse_ids(args.ids);
  }
  for (int id : args.options.ids) {
    bool found = false;
    for (const Hole& h : holes.holes)
      found = found || h.id == id;
    if (!found) throw InputError("--ids: no hole with id " + std::to_string(id));
  }
  args.options.progress = session.progress();

  session.begin_stage("fill");
  FillResult result;
  DonorSources sources;
  try {
    if (fill_nothing) {
    } else if (donors.empty()) {
      result = fill_holes(cloud, holes, args.options);
    } else {
      result =
          fill_holes_with_donors(cloud, holes, donors, args.options, args.donor_options, &sources);
    }
  } catch (const PreconditionError& e) {
    // A hand-edited plan can name a candidate rank or region the fill refuses: bad input.
    if (args.plan.empty()) throw;
    throw InputError(args.plan + ": " + e.what());
  }
  session.begin_stage("write");
  PlyWriteOptions wo;
  wo.comments = read.diagnostics.comments;
  wo.comments.push_back(kRepairedPlyComment);
  write_ply(args.output, filled_cloud(cloud, result), wo);
  if (!args.report.empty())
    write_file_atomically(args.report, (donors.empty() ? fill_report_to_json(result, cloud)
                                                       : donor_fill_report_to_json(result, sources))
                                               .dump(2) +
                                           "\n");
  session.end_stage();
  std::size_t smooth = 0, synthesized = 0;
  for (const HoleFillReport& h : result.holes) {
    smooth += h.method == FillMethod::Smooth;
    synthesized += h.color_synthesis.chosen;
  }
  session.info(
      "filled " + std::to_string(result.holes.size()) + " hole(s) (" + std::to_string(smooth) +
      " smooth" +
      (synthesized ? ", " + std::to_string(synthesized) + " with synthesized colour" : "") +
      "), added " + std::to_string(result.added.size()) + " points; wrote " + args.output);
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
  CLI::Option* holes = sub->add_option("--holes", args->holes,
                                       "holes.json from `scanmend detect` (default: detect)");
  CLI::Option* ids =
      sub->add_option("--ids", args->ids, "Comma-separated hole ids to fill (default: all)");
  CLI::Option* method =
      sub->add_option("--method", args->method, "context (copy similar patches) or smooth")
          ->check(CLI::IsMember({"context", "smooth"}));
  sub->add_option("--plan", args->plan,
                  "Replay a plan saved by `scanmend serve`: its holes, with its choices")
      ->excludes(holes)
      ->excludes(ids)
      ->excludes(method);
  sub->add_option("--report", args->report, "Per-hole report JSON to write");
  sub->add_option("--donor", args->donors,
                  "Another scan to take patches from too (repeatable; any pose, same units)");
  sub->add_flag("--donor-only,--no-self", args->donor_options.donor_only,
                "Take no patch from the input itself, only from the donors");
  sub->add_option("--donor-scale", args->donor_options.scale,
                  "Scale the donors by this before use (donors in other units)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-similarity", o.min_similarity,
                  "Below this candidate score, fill smoothly instead")
      ->check(CLI::Range(0.0f, 1.0f));
  sub->add_option(
         "--min-band-fitness", o.min_band_fitness,
         "Below this share of a copy's rim band meeting the hole's, fill smoothly (0: off)")
      ->check(CLI::Range(0.0f, 1.0f));
  sub->add_option(
         "--max-warp-roughening", o.max_warp_roughening,
         "Above this roughening of a copy by its warp onto the rim, fill smoothly (0: off)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--cover-factor", o.candidates.cover_factor,
                  "Candidate centres about this x hole radius apart")
      ->check(CLI::PositiveNumber);
  sub->add_option("--refine-count", o.candidates.refine_count,
                  "Best candidates refined in translation");
  sub->add_option("--max-centers", o.candidates.max_centers,
                  "At most this many candidate centres per hole; a coarser cover beyond (0: no "
                  "limit)");
  sub->add_option("--rounds", o.cover_rounds,
                  "Fill rounds per hole: later rounds fill what earlier ones left open")
      ->check(CLI::Range(1, 10));
  sub->add_option("--seam-feather", o.seam_feather_spacings,
                  "Blend copies into the rim's smooth surface over this many rim spacings (0: off)")
      ->check(CLI::Range(0.0f, 100.0f));
  sub->add_option("--rim-texture", o.rim_texture_spacings,
                  "Blend harmonic colours into the nearest rim colour over this many spacings "
                  "(0: off)")
      ->check(CLI::Range(0.0f, 100.0f));
  sub->add_option("--color-synthesis-margin", o.color_synthesis_margin,
                  "Synthesize an uncopied hole's colour from its context when that predicts "
                  "held-out discs with below this fraction of the harmonic fill's error (0: "
                  "always harmonic)")
      ->check(CLI::Range(0.0f, 10.0f));
  sub->add_flag("--rim-spline-gcv", o.cross_validate_hole_spline,
                "Smooth the hole's surface by cross-validation (automatic on quantised frames)");
  sub->add_flag("!--height-spline", o.implicit_surface,
                "The hole's surface from the rim band's heights alone, not bent onto the rim's "
                "implicit surface");
  sub->add_flag("!--continuous-depth", o.depth_levels,
                "On a depth frame with quantised depths: keep the copy's geometry and continuous "
                "depths, not the frame's depth levels");
  sub->add_flag(
      "!--off-lattice", o.depth_frame_lattice,
      "Keep a depth frame's new points where the fill puts them, not on its pixel lattice");
  sub->add_flag("!--smooth-surface", o.match_noise,
                "Keep the new points smooth: do not continue the scan's noise into them");
  sub->add_option("--top", o.candidates.top, "Candidates kept per channel in the report")
      ->check(CLI::PositiveNumber);
  return [args, &session] { return run_fill(*args, session); };
}

}  // namespace scanmend::cli
