#pragma once
// Reads any supported scan format, chosen by content (magic line) and then by extension:
// PLY, PCD, OFF, OBJ, XYZ text. Every reader throws InputError with one line naming the file
// and the problem; none returns a partial or zero-filled cloud.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads the scan at `path` with the reader its content or extension names:
///   1. content (a UTF-8 byte-order mark skipped): "ply" on the first line -> PLY; a first line
///      "# .PCD...", or a first non-comment line starting with VERSION or FIELDS -> PCD; a first
///      non-comment token [ST][C][N][4][n]OFF -> OFF;
///   2. otherwise the extension, case-insensitive: .ply -> PLY, .pcd -> PCD, .off -> OFF,
///      .obj -> OBJ, .xyz .txt .pts .csv .xyzn .xyzrgb .asc -> XYZ text;
///   3. otherwise InputError "<name>: unknown format (...)".
/// PLY files go to read_ply(path); the others are read whole and parsed from memory.
///
/// @param[in] path     the file. A missing file, a directory or an empty file is an InputError
///   naming it.
/// @param[in] options  passed to the reader (max_points, cleaning, faces, progress).
/// @return the cleaned cloud and the reader's diagnostics (diagnostics.format names the reader:
///   "ply ...", "pcd ...", "off"/"coff"/..., "obj", "xyz").
/// @throws InputError with one line "<path>: <problem>".
ReadResult read_point_cloud(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from the bytes of a file in memory; `name` is used in error messages and, with its
/// extension, to pick a text format that has no magic line (XYZ, OBJ). Used by the fuzzers.
ReadResult read_point_cloud_from_memory(std::span<const std::uint8_t> bytes,
                                        const std::string& name, const ReadOptions& options = {});

}  // namespace scanmend
