// scanmend: repair holes in 3D scans, shape and appearance. A thin front end over the library:
// each command parses its options into the library's option structs and calls it.

#include <iostream>
#include <map>
#include <new>

#include "commands.h"
#include "scanmend/core/error.h"

namespace {

int run(int argc, char** argv) {
  using namespace scanmend::cli;
  CLI::App app{"scanmend: repair holes in 3D scans, shape and appearance", "scanmend"};
  app.set_version_flag("--version", "scanmend " SCANMEND_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  Session session;
  session.add_global_options(app);

  std::map<CLI::App*, Handler> handlers;
  const auto add = [&](Handler h) { handlers[app.get_subcommands({}).back()] = std::move(h); };
  add(add_info_command(app, session));
  add(add_convert_command(app, session));
  add(add_normals_command(app, session));
  add(add_detect_command(app, session));
  add(add_render_command(app, session));
  add(add_fill_command(app, session));
  add(add_candidates_command(app, session));
  add(add_serve_command(app, session));
  require_finite_floats(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version (code 0) or the usage error
    return code == 0 ? kOk : kUsage;
  }
  session.start();
  for (auto& [sub, handler] : handlers)
    if (sub->parsed()) {
      int code = kOk;
      try {
        code = handler();
      } catch (const CLI::Error& e) {  // option values checked only by the handler
        std::cerr << "scanmend: error: " << e.what() << '\n';
        return kUsage;
      }
      session.write_stats();
      return code;
    }
  return kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace scanmend;
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::cerr << "scanmend: error: " << e.what() << '\n';
    return cli::kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "scanmend: error: out of memory\n";
    return cli::kProcessingFailure;
  } catch (const std::exception& e) {
    std::cerr << "scanmend: error: " << e.what() << '\n';
    return cli::kProcessingFailure;
  }
}
