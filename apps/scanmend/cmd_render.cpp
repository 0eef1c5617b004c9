#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "hole_palette.h"
#include "scanmend/core/error.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/render/png.h"
#include "scanmend/render/render_points.h"

namespace scanmend::cli {
namespace {

struct RenderArgs {
  std::string input, output, holes, view, size = "1024x768", look_at, up;
  float view_radius = 0;
  int supersampling = 1;
  bool perspective = false;
  bool shade_from_depth = false;
};

template <int N>
std::array<float, N> parse_floats(const std::string& text, char sep, const char* what) {
  std::array<float, N> out{};
  std::istringstream in(text);
  std::string part;
  int n = 0;
  while (std::getline(in, part, sep)) {
    if (n == N) break;
    try {
      std::size_t used = 0;
      out[n] = std::stof(part, &used);
      if (used != part.size() || !std::isfinite(out[n])) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw CLI::ValidationError(what,
                                 "'" + text + "' is not " + std::to_string(N) + " finite numbers");
    }
    ++n;
  }
  if (n != N || std::getline(in, part, sep))
    throw CLI::ValidationError(what,
                               "'" + text + "' is not " + std::to_string(N) + " finite numbers");
  return out;
}

int run_render(const RenderArgs& args, Session& session) {
  RenderOptions ro;
  const auto wh = parse_floats<2>(args.size, 'x', "--size");
  if (!(wh[0] >= 16 && wh[1] >= 16 && wh[0] <= 8192 && wh[1] <= 8192))
    throw CLI::ValidationError("--size", "width and height must be in [16, 8192]");
  ro.width = int(wh[0]);
  ro.height = int(wh[1]);
  if (!args.view.empty()) {
    const auto v = parse_floats<2>(args.view, ',', "--view");
    ro.view.azimuth_deg = v[0];
    ro.view.elevation_deg = std::clamp(v[1], -90.0f, 90.0f);
  }
  if (!args.up.empty()) {
    const auto u = parse_floats<3>(args.up, ',', "--up");
    ro.view.up = Vec3f(u[0], u[1], u[2]);
    if (ro.view.up.norm() == 0) throw CLI::ValidationError("--up", "must not be zero");
  }
  if (!args.look_at.empty()) {
    const auto c = parse_floats<3>(args.look_at, ',', "--look-at");
    ro.view.look_at = Vec3f(c[0], c[1], c[2]);
  }
  if (args.view_radius > 0) ro.view.view_radius = args.view_radius;
  if (args.perspective) ro.view.projection = Projection::Perspective;
  ro.supersampling = args.supersampling;
  ro.use_normals = !args.shade_from_depth;

  const ReadResult read = session.read_input(args.input);
  if (!args.holes.empty()) {
    const HoleDetectionResult holes = session.holes_for(read.cloud, args.holes);
    for (const Hole& h : holes.holes) {
      Highlight hl;
      hl.indices = h.boundary;
      hl.color = hole_color(h.id);
      ro.highlights.push_back(std::move(hl));
    }
    if (!holes.border.empty()) {
      Highlight hl;
      hl.indices = holes.border;
      hl.color = border_color();
      ro.highlights.push_back(std::move(hl));
    }
  }
  session.begin_stage("render");
  const RenderResult result = render_points(read.cloud, ro);
  session.begin_stage("write");
  write_file_atomically(args.output, encode_png(result.image));
  session.end_stage();
  session.info("wrote " + args.output + " (" + std::to_string(ro.width) + "x" +
               std::to_string(ro.height) + ", " + std::to_string(result.points_drawn) +
               " points drawn)");
  return kOk;
}

}  // namespace

Handler add_render_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub =
      app.add_subcommand("render", "Draw a scan to PNG (software point splatting, no GPU)");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("-o,--output", args->output, "PNG to write")->required();
  sub->add_option("--view", args->view, "Camera azimuth,elevation in degrees (default 30,20)");
  sub->add_option("--size", args->size, "Picture size WxH (default 1024x768)");
  sub->add_option("--holes", args->holes, "holes.json whose rims are highlighted");
  sub->add_option("--look-at", args->look_at, "Centre of the picture x,y,z (close-ups)");
  sub->add_option("--view-radius", args->view_radius, "Radius of the world ball to frame")
      ->check(CLI::PositiveNumber);
  sub->add_option("--up", args->up, "World up axis x,y,z (default 0,1,0)");
  sub->add_option("--supersampling", args->supersampling, "Anti-aliasing factor (1-4)")
      ->check(CLI::Range(1, 4));
  sub->add_flag("--perspective", args->perspective, "Perspective instead of orthographic");
  sub->add_flag(
      "--shade-from-depth", args->shade_from_depth,
      "Shade from the depth image, not the file's normals (draws a scan and its repair alike)");
  return [args, &session] { return run_render(*args, session); };
}

}  // namespace scanmend::cli
