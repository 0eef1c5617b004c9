#pragma once
// Atomic output: data goes to a temporary file in the destination's folder, is flushed, and is
// renamed over the destination, so that a crash or error never leaves a partial output.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace scanmend {

/// Writes `bytes` to `path` atomically: a temporary file with a unique name
/// (".<name>.tmp-<pid>-<n>-<tag>", created with O_EXCL) in the same folder is written, fsync'ed
/// and renamed over `path`, so `path` holds either its old content or all of `bytes`, never a
/// part. Replacing an existing file keeps its permissions. On any failure (folder missing,
/// disk full, rename refused...) the temporary file is removed and ProcessingError is thrown
/// with one line "cannot write <path>: <reason>".
void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

/// Throws ProcessingError when `output` and `input` name the same file (so the input file is
/// never overwritten). Paths that do not exist yet never match.
void check_not_same_file(const std::filesystem::path& output, const std::filesystem::path& input);

}  // namespace scanmend
