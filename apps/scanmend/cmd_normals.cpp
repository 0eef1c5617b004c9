#include "commands.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend::cli {
namespace {

struct NormalsArgs {
  std::string input, output;
  std::size_t k = NormalEstimationOptions{}.k;
  std::size_t orient_k = OrientNormalsOptions{}.k;
  bool no_orient = false;
  bool ascii = false;
};

int run_normals(const NormalsArgs& args, Session& session) {
  check_not_same_file(args.output, args.input);
  ReadResult read = session.read_input(args.input);
  PointCloud& cloud = read.cloud;

  session.begin_stage("knn");
  const KdTree tree(cloud.positions);
  const KnnGraph graph = build_knn_graph(tree, std::max(args.k, args.orient_k), session.progress());
  session.begin_stage("normals");
  NormalEstimationOptions no;
  no.k = args.k;
  no.progress = session.progress();
  cloud.normals = estimate_normals(cloud, graph, no).normals;
  if (!args.no_orient) {
    session.begin_stage("orient");
    OrientNormalsOptions oo;
    oo.k = args.orient_k;
    oo.progress = session.progress();
    const OrientNormalsResult r = orient_normals_mst(cloud, graph, cloud.normals, oo);
    session.info("oriented normals: " + std::to_string(r.components) + " component(s), " +
                 std::to_string(r.flipped) + " flipped");
  }
  session.begin_stage("write");
  PlyWriteOptions wo;
  wo.format = args.ascii ? PlyFormat::Ascii : PlyFormat::BinaryLittleEndian;
  wo.comments = read.diagnostics.comments;
  write_ply(args.output, cloud, wo);
  session.end_stage();
  session.info("wrote " + args.output + " (" + std::to_string(cloud.size()) + " points)");
  return kOk;
}

}  // namespace

Handler add_normals_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<NormalsArgs>();
  CLI::App* sub =
      app.add_subcommand("normals", "Estimate PCA normals and orient them consistently");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("-o,--output", args->output, "Output PLY with normals")->required();
  sub->add_option("-k,--neighbors", args->k, "Neighbours for the PCA normal")
      ->check(CLI::Range(3, 256));
  sub->add_option("--orient-neighbors", args->orient_k, "Neighbours in the orientation graph")
      ->check(CLI::Range(2, 256));
  sub->add_flag("--no-orient", args->no_orient, "Leave the PCA normals' signs as they come");
  sub->add_flag("--ascii", args->ascii, "Write ascii PLY");
  return [args, &session] { return run_normals(*args, session); };
}

}  // namespace scanmend::cli
