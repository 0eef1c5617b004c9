#pragma once
// The cleaning every reader applies after parsing: non-finite points dropped (or refused) and
// exact duplicates merged, with triangles and source indices kept consistent.

#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Cleans a freshly parsed cloud in place. Call it once, at the end of every reader.
///
/// @param[in,out] result  result.cloud as parsed: #P positions (file vertex order) with optional
///   per-point normals / colors / alpha / fields (each empty or #P long), triangles indexing
///   positions, and source_index empty (identity) or #P file vertex indices. On return:
///   - points with a NaN/Inf coordinate or one beyond ±kMaxCoordinate are removed (counted in
///     diagnostics.dropped_nonfinite);
///   - with options.merge_duplicates, a point whose 12 position bytes equal an earlier point's
///     is removed (the first occurrence is kept with its attributes; counted in
///     diagnostics.merged_duplicates). Bit identity, not float equality: 0.0 and -0.0 differ;
///   - triangles are remapped; a triangle that loses a corner (non-finite point) or whose corners
///     become equal after merging is removed (counted in diagnostics.dropped_faces);
///   - cloud.source_index holds, for each kept point, its vertex index in the file;
///   - one warning line per non-zero count is added to diagnostics.warnings.
///   Kept points stay in file order, so the result is deterministic.
/// @param[in] options  nonfinite_is_error, merge_duplicates.
/// @param[in] name  the file name, for messages.
/// @throws InputError naming `name` when options.nonfinite_is_error and a non-finite point is
///   present, when a triangle indexes past the parsed points, or when no finite point remains.
void clean_point_cloud(ReadResult& result, const ReadOptions& options, const std::string& name);

}  // namespace scanmend
