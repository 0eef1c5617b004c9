#include <limits>

#include "commands.h"
#include "hole_palette.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"

namespace scanmend::cli {
namespace {

struct DetectArgs {
  std::string input, output, marked;
  DetectOptions options;
  bool keep_outliers = false;
  bool no_range_image = false;
};

int run_detect(DetectArgs& args, Session& session) {
  check_not_same_file(args.output, args.input);
  if (!args.marked.empty()) check_not_same_file(args.marked, args.input);
  ReadResult read = session.read_input(args.input);
  args.options.remove_outliers = !args.keep_outliers;
  args.options.range_image_holes = !args.no_range_image;
  args.options.progress = session.progress();

  session.begin_stage("detect");
  const HoleDetectionResult result = detect_holes(read.cloud, args.options);
  session.warn(result.warnings);
  session.begin_stage("write");
  write_file_atomically(args.output, holes_to_json(result, read.cloud));
  if (!args.marked.empty()) {
    PointCloud marked = read.cloud;
    if (!marked.has_colors()) marked.colors.assign(marked.size(), Vec3f::Constant(0.7f));
    for (Index i : result.border)
      marked.colors[i] = border_color();
    for (const Hole& h : result.holes)
      for (Index i : h.boundary)
        marked.colors[i] = hole_color(h.id);
    PlyWriteOptions wo;
    wo.comments = {"scanmend detect: hole boundaries coloured, border yellow"};
    write_ply(args.marked, marked, wo);
  }
  session.end_stage();
  std::size_t rim_points = 0;
  for (const Hole& h : result.holes)
    rim_points += h.boundary.size();
  session.info(std::to_string(result.holes.size()) + " hole(s) (" + std::to_string(rim_points) +
               " boundary points), border of " + std::to_string(result.border.size()) +
               " points; wrote " + args.output);
  const DetectDiagnostics& diag = result.diagnostics;
  if (diag.range_image)
    session.info("depth frame of " + std::to_string(diag.image_size[0]) + " x " +
                 std::to_string(diag.image_size[1]) + " pixels: " +
                 std::to_string(diag.image_holes) + " hole(s) from its pixel lattice, " +
                 std::to_string(diag.image_occlusions) + " occlusion shadow(s) left open");
  return kOk;
}

}  // namespace

Handler add_detect_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<DetectArgs>();
  DetectOptions& o = args->options;
  CLI::App* sub = app.add_subcommand(
      "detect", "Find the holes of a raw scan (distance field + active contours, paper §4)");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("-o,--output", args->output, "holes.json to write")->required();
  sub->add_option("--marked", args->marked,
                  "Also write the cloud as PLY with each hole's boundary coloured");
  sub->add_flag("--include-border", o.include_border,
                "Report the outer border of an open scan as a hole too");
  sub->add_option("--max-hole-radius", o.max_hole_radius,
                  "Do not look for holes wider than this radius (world units)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-hole-points", o.min_hole_points, "Drop holes with fewer boundary points");
  sub->add_option("--cell-size", o.cell_size, "Grid cell size (default: from the spacing)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--fan-angle", o.fan_angle_deg,
                  "Open-fan threshold in degrees for boundary points")
      ->check(CLI::Range(30.0f, 330.0f));
  sub->add_flag("--keep-outliers", args->keep_outliers,
                "Skip outlier removal (isolated points and clusters far from the scan)");
  sub->add_flag("--no-range-image", args->no_range_image,
                "Do not look for holes in the pixel lattice of a single-view depth frame");
  return [args, &session] { return run_detect(*args, session); };
}

}  // namespace scanmend::cli
