#pragma once
// Reads any supported scan format, chosen by content (magic line) and then by extension:
// PLY, PCD, OFF, OBJ, XYZ text. Every reader throws InputError with one line naming the file
// and the problem; none returns a partial or zero-filled cloud.

#include <filesystem>

#include "scanmend/io/read_options.h"

namespace scanmend {

ReadResult read_point_cloud(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from bytes in memory; `name` is used in error messages and, with its extension, to pick
/// a text format that has no magic line (XYZ, OBJ). Used by the fuzzers.
ReadResult read_point_cloud_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                        const ReadOptions& options = {});

}  // namespace scanmend
