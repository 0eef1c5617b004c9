// `scanmend serve`: the local web app of issue 5 (paper §5.3 and §6.1: the user chooses holes,
// sources and placement in the browser). Reads the input, finds its holes, prepares the fill
// once and serves the page and its API on 127.0.0.1 until SIGINT or SIGTERM.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <iostream>
#include <thread>

#include "commands.h"
#include "scanmend/core/error.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/serve/http_server.h"
#include "scanmend/serve/serve_app.h"
#include "scanmend/serve/web_assets.h"

namespace scanmend::cli {
namespace {

struct ServeArgs {
  std::string input, output, plan_output, holes, method = "context";
  int port = 8080;
  std::size_t budget = 1'000'000;
};

/// Waits for SIGINT / SIGTERM on its own thread (they are blocked everywhere else, so no worker
/// thread is killed by them): before the server runs it ends the process (nothing has been
/// written: outputs are written atomically and only on /api/save), afterwards it stops the
/// server so that run() returns.
class SignalWaiter {
 public:
  SignalWaiter() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    thread_ = std::thread([this] {
      int sig = 0;
      sigwait(&set_, &sig);
      if (done_) return;
      HttpServer* server = server_.load();
      if (!server) std::_Exit(128 + sig);
      server->stop();
    });
  }
  ~SignalWaiter() { finish(); }
  /// Ends the waiting thread. Called once the server's run() has returned and before the server
  /// is destroyed: the thread may still be inside server->stop().
  void finish() {
    if (!thread_.joinable()) return;
    done_ = true;
    pthread_kill(thread_.native_handle(), SIGTERM);  // wakes sigwait if no signal came
    thread_.join();
  }
  void watch(HttpServer* server) { server_ = server; }

 private:
  sigset_t set_{};
  std::atomic<HttpServer*> server_{nullptr};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

int run_serve(ServeArgs& args, Session& session) {
  SignalWaiter signals;  // first: worker threads start later and inherit the blocked mask
  ServeOptions options;
  options.input = args.input;
  options.output = args.output;
  options.plan_output = args.plan_output.empty() ? default_plan_path(args.output)
                                                 : std::filesystem::path(args.plan_output);
  if (!args.plan_output.empty() && args.output.empty())
    throw CLI::ValidationError("--plan-output", "needs --output (the save writes both)");
  if (!args.output.empty()) {
    check_not_same_file(options.output, options.input);
    check_not_same_file(options.plan_output, options.input);
  }
  options.budget = args.budget;
  options.fill.method = args.method == "smooth" ? FillMethod::Smooth : FillMethod::Context;
  options.find_asset = [](std::string_view path) { return find_web_asset(path); };

  ReadResult read = session.read_input(args.input);
  options.ply_comments = read.diagnostics.comments;
  const HoleDetectionResult holes = session.holes_for(read.cloud, args.holes);
  session.begin_stage("prepare");
  ServeApp app(std::move(read.cloud), holes, std::move(options));
  session.end_stage();
  session.info(args.input + ": " + std::to_string(app.cloud().size()) + " points, " +
               std::to_string(app.holes().holes.size()) + " hole(s)");

  HttpServer server([&app](const HttpRequest& request) { return app.handle(request); },
                    HttpServerOptions{.port = args.port});
  const int port = server.bind();
  signals.watch(&server);
  std::cout << "scanmend serve: http://" << kServeHost << ":" << port << "/" << std::endl;
  server.run();
  signals.finish();
  session.info("scanmend serve: stopped");
  return kOk;
}

}  // namespace

Handler add_serve_command(CLI::App& app, Session& session) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* sub = app.add_subcommand(
      "serve", "Repair in the browser: choose holes, sources, placement (paper §5.3, §6.1)");
  sub->add_option("input", args->input, "Input scan (PLY, PCD, OFF, OBJ, XYZ)")->required();
  sub->add_option("--port", args->port, "Port on 127.0.0.1 (0: a free one, printed)")
      ->check(CLI::Range(0, 65535));
  sub->add_option("-o,--output", args->output,
                  "Repaired PLY written by Save (default: none, Save is refused)");
  sub->add_option("--plan-output", args->plan_output,
                  "Plan JSON written by Save (default: OUTPUT with .plan.json)");
  sub->add_option("--holes", args->holes, "holes.json from `scanmend detect` (default: detect)");
  sub->add_option("--method", args->method, "Default fill method: context or smooth")
      ->check(CLI::IsMember({"context", "smooth"}));
  sub->add_option("--budget", args->budget,
                  "Points sent to the browser by default (even subsample of larger clouds)")
      ->check(CLI::Range(std::size_t(1000), std::size_t(100'000'000)));
  return [args, &session] { return run_serve(*args, session); };
}

}  // namespace scanmend::cli
