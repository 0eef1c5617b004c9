#pragma once
// Atomic output: data goes to a temporary file in the destination's folder, is flushed, and is
// renamed over the destination, so that a crash or error never leaves a partial output.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace scanmend {

/// Writes `bytes` to `path` atomically. Throws ProcessingError on failure (the temporary file is
/// removed).
void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

/// Throws ProcessingError when `output` and `input` name the same file (so the input file is
/// never overwritten). Paths that do not exist yet never match.
void check_not_same_file(const std::filesystem::path& output, const std::filesystem::path& input);

}  // namespace scanmend
