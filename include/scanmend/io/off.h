#pragma once
// Object File Format (Geomview OFF) meshes read as point clouds with their faces.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads an ASCII OFF file.
///
/// Header keyword `[ST][C][N]OFF` (OFF, COFF, NOFF, CNOFF, STOFF, ...), optionally followed on
/// the same line by the counts; then `#vertices #faces [#edges]`. Each vertex is one line:
/// `x y z`, then `nx ny nz` with N, then `s t` with ST (ignored), then with C a colour `r g b` or
/// `r g b a` (integers 0..255 or floats 0..1, scale decided per file as for XYZ: 8-bit when any
/// value exceeds 1). Each face is one line `n i_0 ... i_{n-1} [face colour]` with n >= 3 and
/// 0-based indices; polygons are fan-triangulated (i_0, i_k, i_k+1). `#` comments and blank
/// lines are allowed anywhere. Binary OFF and the 4D / nOFF variants are refused.
///
/// @param[in] path     the file; InputError when missing, a directory or empty.
/// @param[in] options  max_points caps the declared vertex count; read_faces keeps triangles.
/// @return positions (normals, colors, alpha when present) and triangles after
///   clean_point_cloud; diagnostics.format "off", "coff", "noff", ...; declared_points = the
///   header's vertex count.
/// @throws InputError "<name>: line N: <problem>" for a bad header, counts the remaining bytes
///   cannot hold, a bad number, a wrong number of values, an index out of range, or a file that
///   ends before the declared vertices and faces.
ReadResult read_off(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from the bytes of a file; `name` is used in error messages.
ReadResult read_off_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

}  // namespace scanmend
