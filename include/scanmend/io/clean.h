#pragma once
// The cleaning every reader applies after parsing: non-finite points dropped (or refused) and
// exact duplicates merged, with triangles and source indices kept consistent.

#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Drops points with a NaN/Inf coordinate and merges points with bit-identical positions (the
/// first occurrence is kept), remapping triangles (faces that lose a corner are dropped and
/// counted) and recording each kept point's file vertex index in cloud.source_index. Counts go
/// to result.diagnostics. Throws InputError naming `name` when options.nonfinite_is_error and a
/// non-finite point is present, or when no finite point remains.
void clean_point_cloud(ReadResult& result, const ReadOptions& options, const std::string& name);

}  // namespace scanmend
