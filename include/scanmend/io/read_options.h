#pragma once
// Options and diagnostics shared by every reader.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/core/progress.h"

namespace scanmend {

struct ReadOptions {
  /// Refuse files that declare more points than this (InputError), to protect memory.
  std::uint64_t max_points = 100'000'000;
  /// Non-finite points (NaN/Inf coordinates, or beyond ±kMaxCoordinate) are dropped and counted;
  /// with this set they are an InputError instead. Organized PCD clouds mark missing pixels with
  /// NaN, so dropping is the default.
  bool nonfinite_is_error = false;
  /// Merge points with bit-identical positions (keeping the first), counted in the result.
  bool merge_duplicates = true;
  /// Keep faces (fan-triangulated) when the file has them.
  bool read_faces = true;
  ProgressCallback progress;
};

/// What a reader found besides the points.
struct ReadDiagnostics {
  std::string format;                 ///< e.g. "ply binary_little_endian", "pcd binary_compressed"
  std::uint64_t declared_points = 0;  ///< vertex count the file declared (or lines read)
  std::uint64_t dropped_nonfinite = 0;  ///< NaN/Inf or beyond ±kMaxCoordinate
  std::uint64_t merged_duplicates = 0;
  std::uint64_t dropped_faces = 0;    ///< faces referring to dropped or out-of-range vertices
  std::vector<std::string> comments;  ///< PLY comment / obj_info lines, PCD/OBJ comments
  std::vector<std::string> warnings;  ///< one line each, for the CLI to print
};

struct ReadResult {
  PointCloud cloud;
  ReadDiagnostics diagnostics;
};

}  // namespace scanmend
