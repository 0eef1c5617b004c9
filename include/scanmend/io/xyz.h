#pragma once
// XYZ text scans: one point per line, columns separated by spaces, tabs or commas (.xyz, .txt,
// .pts, .csv).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads an XYZ text scan.
///
/// Layout: every data line has the same number of columns; `#` starts a comment, blank lines
/// are skipped, "\r\n" endings and a UTF-8 byte-order mark are accepted. Columns may be
/// separated by spaces, tabs or commas (one comma between two values at most). A first line of
/// column names (every token starting with a letter and not a number, as in "x,y,z,r,g,b") is
/// skipped, and so is a first line holding a single integer (the point count of a Leica .pts).
///
/// Columns, by count:
///   3  x y z
///   4  x y z intensity                 (intensity becomes a Float32 field "intensity")
///   6  x y z nx ny nz   or   x y z r g b
///   7  x y z intensity r g b           (Leica .pts)
///   9  x y z nx ny nz r g b   or   x y z r g b nx ny nz
/// A triple of columns is read as normals when, on every line, it is a unit vector (length
/// within 0.01 of 1) or the zero vector, and at least one line is non-zero; otherwise it must be
/// a colour with every value in [0, 255]. With 9 columns, columns 4-6 are tried as normals first:
/// the second order is chosen only when columns 4-6 are not normals and columns 7-9 are (so a
/// file whose colours all happen to be unit vectors is read as normals-first). Colours are 8-bit
/// (divided by 255) when any colour value in the file exceeds 1, else floats in [0, 1]: the scale
/// is decided per file from the values, so a 0..255 file whose values are all 0 or 1 reads as
/// 0..1.
///
/// @param[in] path     the file; InputError when missing, a directory or empty.
/// @param[in] options  max_points caps the number of data lines; cleaning options as in
///   clean_point_cloud.
/// @return the cloud (positions; normals, colors, the intensity field when present) in file
///   order after clean_point_cloud, and diagnostics (format "xyz", declared_points = data lines).
/// @throws InputError "<name>: line N: <problem>" for a bad number, an inconsistent or
///   unsupported column count, or a column triple that is neither normals nor colours.
ReadResult read_xyz(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from the bytes of a file; `name` is used in error messages.
ReadResult read_xyz_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

}  // namespace scanmend
