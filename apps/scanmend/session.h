#pragma once
// What every scanmend command shares: global options, terminal progress, stage timings, the
// --stats file, and reading the input with the common reader options.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scanmend/core/progress.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/io/read_options.h"

namespace scanmend::cli {

/// Documented exit codes (README, docs/cli.md).
enum ExitCode : int { kOk = 0, kUsage = 1, kBadInput = 2, kProcessingFailure = 3 };

struct GlobalOptions {
  bool quiet = false;
  int threads = 0;  ///< 0: OpenMP's default (all cores)
  std::string stats_path;
  std::uint64_t max_points = ReadOptions{}.max_points;
  bool nonfinite_is_error = false;
  bool keep_duplicates = false;
};

class Session {
 public:
  GlobalOptions options;

  /// Adds the global flags to `app` (they may be given before or after the command).
  void add_global_options(CLI::App& app);
  /// Applies --threads; call once after parsing.
  void start();

  /// Progress callback for library calls: a bar on stderr when it is a TTY and not --quiet.
  const ProgressCallback& progress() const { return progress_; }
  /// A message on stderr unless --quiet (warnings always go through warn()).
  void info(const std::string& message) const;
  void warn(const std::string& message) const;
  /// Each line of a library result's warnings (reader diagnostics, detection).
  void warn(const std::vector<std::string>& messages) const;

  /// Times one stage for --stats: begin_stage("read") ... end_stage().
  void begin_stage(std::string name);
  void end_stage();

  /// Reads INPUT with the global reader options, timed as stage "read"; prints its warnings.
  ReadResult read_input(const std::filesystem::path& path);

  /// The holes of `cloud`: read from `holes_path` (holes.json written for the same input) when it
  /// is not empty, else detected with default options; timed as "read holes" or "detect".
  HoleDetectionResult holes_for(const PointCloud& cloud, const std::string& holes_path);

  /// Writes the --stats file if one was asked for (stage timings, total, peak RSS).
  void write_stats() const;

 private:
  ProgressCallback progress_;
  struct Stage {
    std::string name;
    double seconds;
  };
  std::vector<Stage> stages_;
  std::string open_stage_;
  std::chrono::steady_clock::time_point stage_start_;
  std::chrono::steady_clock::time_point session_start_ = std::chrono::steady_clock::now();
};

/// Peak resident set size of this process in MiB.
double peak_rss_mb();

/// Refuses NaN and infinities on every floating-point option of `app` and its commands: they
/// parse as floats and pass CLI11's range checks, since every comparison with NaN is false.
/// Call once every option is added.
void require_finite_floats(CLI::App& app);

}  // namespace scanmend::cli
