#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"

namespace scanmend::cli {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
  bool no_holes = false;
};

nlohmann::json vec_json(const Vec3f& v) {
  return {v.x(), v.y(), v.z()};
}

int run_info(const InfoArgs& args, Session& session) {
  const ReadResult read = session.read_input(args.input);
  const PointCloud& cloud = read.cloud;
  const auto& diag = read.diagnostics;

  session.begin_stage("spacing");
  const KdTree tree(cloud.positions);
  const SpacingStats spacing = estimate_spacing(tree);
  // The holes as `scanmend detect` finds them (issue 3): the count a user first wants to know.
  std::optional<HoleDetectionResult> holes;
  if (!args.no_holes && !cloud.empty()) {
    session.begin_stage("detect");
    DetectOptions options;
    options.progress = session.progress();
    holes = detect_holes(cloud, options);
    session.warn(holes->warnings);
  }
  session.end_stage();

  const auto box = bounding_box(cloud);
  nlohmann::json fields = nlohmann::json::array();
  for (const auto& f : cloud.fields)
    fields.push_back({{"name", f.name}, {"type", scalar_name(f.type)}});
  nlohmann::json j = {{"file", args.input},
                      {"format", diag.format},
                      {"points", cloud.size()},
                      {"declared_points", diag.declared_points},
                      {"dropped_nonfinite", diag.dropped_nonfinite},
                      {"merged_duplicates", diag.merged_duplicates},
                      {"triangles", cloud.triangles.size()},
                      {"bbox_min", vec_json(box.min())},
                      {"bbox_max", vec_json(box.max())},
                      {"diagonal", box.diagonal().norm()},
                      {"spacing",
                       {{"mean_nn", spacing.mean_nn},
                        {"median_nn", spacing.median_nn},
                        {"median_kth", spacing.median_kth},
                        {"k", spacing.k}}},
                      {"normals", cloud.has_normals()},
                      {"colors", cloud.has_colors()},
                      {"alpha", cloud.has_alpha()},
                      {"fields", fields},
                      {"comments", diag.comments}};
  nlohmann::json jholes = nullptr;
  if (holes) {
    const DetectDiagnostics& d = holes->diagnostics;
    jholes = {{"holes", holes->holes.size()},
              {"border_points", holes->border.size()},
              {"depth_frame", d.range_image ? nlohmann::json{d.image_size[0], d.image_size[1]}
                                            : nlohmann::json(nullptr)}};
  }
  j["holes"] = jholes;
  if (args.json) {
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  std::ostringstream out;
  out << "file:       " << args.input << '\n'
      << "format:     " << diag.format << '\n'
      << "points:     " << cloud.size() << " (declared " << diag.declared_points << ", "
      << diag.dropped_nonfinite << " NaN/Inf dropped, " << diag.merged_duplicates
      << " duplicates merged)\n"
      << "triangles:  " << cloud.triangles.size() << '\n'
      << "bbox:       [" << box.min().transpose() << "] .. [" << box.max().transpose()
      << "], diagonal " << box.diagonal().norm() << '\n'
      << "spacing:    mean nearest-neighbour " << spacing.mean_nn << ", median distance to the "
      << spacing.k << "th neighbour " << spacing.median_kth << '\n'
      << "normals:    " << (cloud.has_normals() ? "yes" : "no") << '\n'
      << "colours:    " << (cloud.has_colors() ? (cloud.has_alpha() ? "rgba" : "rgb") : "no")
      << '\n';
  if (holes) {
    out << "holes:      " << holes->holes.size() << " (border of " << holes->border.size()
        << " points";
    if (holes->diagnostics.range_image)
      out << "; a depth frame of " << holes->diagnostics.image_size[0] << " x "
          << holes->diagnostics.image_size[1] << " pixels";
    out << ")\n";
  }
  if (!cloud.fields.empty()) {
    out << "fields:    ";
    for (const auto& f : cloud.fields)
      out << ' ' << f.name << " (" << scalar_name(f.type) << ")";
    out << '\n';
  }
  std::cout << out.str();
  return kOk;
}

}  // namespace

Handler add_info_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub =
      app.add_subcommand("info", "Describe a scan: points, bounds, spacing, attributes, holes");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_flag("--json", args->json, "Print the description as JSON");
  sub->add_flag("--no-holes", args->no_holes, "Do not run the hole detector (large scans)");
  return [args, &session] { return run_info(*args, session); };
}

}  // namespace scanmend::cli
