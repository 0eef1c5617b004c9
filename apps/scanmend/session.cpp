#include "session.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "scanmend/core/error.h"
#include "scanmend/detect/holes_json.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/read_point_cloud.h"
#include "terminal_progress.h"

namespace scanmend::cli {

void Session::add_global_options(CLI::App& app) {
  app.add_flag("-q,--quiet", options.quiet, "No progress or messages on stderr (warnings stay)");
  // Capped: OpenMP crashes when the system cannot start the threads asked for (100,000 did).
  app.add_option("--threads", options.threads, "Worker threads, at most 1024 (default: all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--stats", options.stats_path,
                 "Write stage timings and peak memory to this JSON file");
  app.add_option("--max-points", options.max_points,
                 "Refuse inputs with more points than this (protects memory)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--nan-error", options.nonfinite_is_error,
               "Treat NaN/Inf (or beyond ±1e18) points as an error instead of dropping them");
  app.add_flag("--keep-duplicates", options.keep_duplicates,
               "Keep points with identical positions instead of merging them");
}

void Session::start() {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  if (!options.quiet && ::isatty(STDERR_FILENO)) progress_ = make_terminal_progress();
}

void Session::info(const std::string& message) const {
  if (!options.quiet) std::cerr << message << '\n';
}

void Session::warn(const std::string& message) const {
  std::cerr << "scanmend: warning: " << message << '\n';
}

void Session::warn(const std::vector<std::string>& messages) const {
  for (const auto& m : messages)
    warn(m);
}

void Session::begin_stage(std::string name) {
  if (!open_stage_.empty()) end_stage();
  open_stage_ = std::move(name);
  stage_start_ = std::chrono::steady_clock::now();
}

void Session::end_stage() {
  if (open_stage_.empty()) return;
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start_).count();
  stages_.push_back({std::move(open_stage_), s});
  open_stage_.clear();
}

ReadResult Session::read_input(const std::filesystem::path& path) {
  ReadOptions ro;
  ro.max_points = options.max_points;
  ro.nonfinite_is_error = options.nonfinite_is_error;
  ro.merge_duplicates = !options.keep_duplicates;
  ro.progress = progress_;
  begin_stage("read");
  ReadResult result = read_point_cloud(path, ro);
  end_stage();
  // The readers name the file in each warning (including the dropped and merged counts).
  warn(result.diagnostics.warnings);
  return result;
}

HoleDetectionResult Session::holes_for(const PointCloud& cloud, const std::string& holes_path) {
  if (holes_path.empty()) {
    begin_stage("detect");
    DetectOptions options;
    options.progress = progress_;
    HoleDetectionResult holes = detect_holes(cloud, options);
    end_stage();
    warn(holes.warnings);
    return holes;
  }
  begin_stage("read holes");
  std::ifstream in(holes_path, std::ios::binary);
  if (!in) throw InputError(holes_path + ": cannot open holes file");
  std::stringstream text;
  text << in.rdbuf();
  HoleDetectionResult holes = holes_from_json(text.str(), cloud, holes_path);
  end_stage();
  return holes;
}

double peak_rss_mb() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void Session::write_stats() const {
  if (options.stats_path.empty()) return;
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : stages_)
    stages.push_back({{"name", s.name}, {"seconds", s.seconds}});
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
  const nlohmann::json j = {{"stages", stages},
                            {"seconds_total", total},
                            {"peak_rss_mb", peak_rss_mb()},
                            {"threads", omp_get_max_threads()}};
  write_file_atomically(options.stats_path, j.dump(2) + "\n");
}

void require_finite_floats(CLI::App& app) {
  // First among the option's checks (transform() inserts at the front), so that an infinity is
  // named as such rather than as out of a range. The options are single precision: beyond its
  // range (1e39) a value parses as an infinity.
  const CLI::Validator finite(
      [](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end != value.c_str() && !(std::abs(v) <= std::numeric_limits<float>::max()))
          return value + " is not a finite number";
        return {};
      },
      "");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->transform(finite);
  for (CLI::App* command : app.get_subcommands({}))
    require_finite_floats(*command);
}

}  // namespace scanmend::cli
