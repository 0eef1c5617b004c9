#include "commands.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"

namespace scanmend::cli {
namespace {

struct ConvertArgs {
  std::string input, output;
  bool ascii = false;
  bool faces = false;
};

int run_convert(const ConvertArgs& args, Session& session) {
  check_not_same_file(args.output, args.input);
  const ReadResult read = session.read_input(args.input);
  PlyWriteOptions wo;
  wo.format = args.ascii ? PlyFormat::Ascii : PlyFormat::BinaryLittleEndian;
  wo.write_faces = args.faces;
  wo.comments = read.diagnostics.comments;
  session.begin_stage("write");
  write_ply(args.output, read.cloud, wo);
  session.end_stage();
  session.info("wrote " + args.output + " (" + std::to_string(read.cloud.size()) + " points)");
  return kOk;
}

}  // namespace

Handler add_convert_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* sub = app.add_subcommand("convert", "Convert any supported scan to PLY");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("-o,--output", args->output, "Output PLY")->required();
  sub->add_flag("--ascii", args->ascii, "Write ascii PLY (default: binary little-endian)");
  sub->add_flag("--faces", args->faces, "Also write the input's faces");
  return [args, &session] { return run_convert(*args, session); };
}

}  // namespace scanmend::cli
