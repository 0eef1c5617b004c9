#pragma once
// Each command registers its subcommand and its handler; handlers only parse options into the
// library's option structs, call the library, and write files.

#include <CLI/CLI.hpp>

#include "session.h"

namespace scanmend::cli {

/// The handler runs after parsing; it returns the process exit code.
using Handler = std::function<int()>;

Handler add_info_command(CLI::App& app, Session& session);
Handler add_convert_command(CLI::App& app, Session& session);
Handler add_normals_command(CLI::App& app, Session& session);
Handler add_detect_command(CLI::App& app, Session& session);
Handler add_render_command(CLI::App& app, Session& session);
Handler add_fill_command(CLI::App& app, Session& session);
Handler add_candidates_command(CLI::App& app, Session& session);
Handler add_serve_command(CLI::App& app, Session& session);

}  // namespace scanmend::cli
