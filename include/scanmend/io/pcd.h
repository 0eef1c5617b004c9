#pragma once
// Point Cloud Data files of the Point Cloud Library (PCD v0.5-0.7).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads a PCD file: DATA ascii, binary or binary_compressed (LZF, see lzf.h).
///
/// Header: `#` comment lines, then VERSION, FIELDS, SIZE, TYPE, COUNT (default all 1), WIDTH,
/// HEIGHT (default 1), VIEWPOINT (7 numbers, recorded as a comment, not applied — as PCL does),
/// POINTS (default WIDTH × HEIGHT, must equal it), DATA last. TYPE F has SIZE 4 or 8, I and U
/// have 1, 2, 4 or 8. Binary data is little-endian; records hold the fields in header order
/// (row-wise); binary_compressed holds two uint32 (compressed size, uncompressed size) and then
/// LZF data that decompresses to the fields column-wise (all x, then all y, ...).
///
/// Fields: x y z (required, COUNT 1, any type) become positions; normal_x normal_y normal_z
/// (all three) become normals; `rgb` / `rgba` (SIZE 4, COUNT 1, TYPE F, U or I) are packed
/// 0xAARRGGBB bit patterns (a float's bits when TYPE F) giving colors, and alpha for `rgba`;
/// `_` is padding; every other field becomes a ScalarField (one per element when COUNT > 1,
/// named name_0, name_1, ...; I8/U8 as Float64). Organized clouds (HEIGHT > 1) mark missing
/// pixels with NaN coordinates, which clean_point_cloud drops (source_index keeps the pixel
/// index row × WIDTH + column).
///
/// @param[in] path     the file; InputError when missing, a directory or empty.
/// @param[in] options  max_points caps POINTS (checked before anything is allocated).
/// @return the cloud after clean_point_cloud; diagnostics.format "pcd ascii", "pcd binary" or
///   "pcd binary_compressed"; declared_points = POINTS; header comments.
/// @throws InputError "<name>: <problem>" (with "line N" inside the header and ascii data) for
///   a bad or inconsistent header, POINTS × record size beyond the remaining bytes, compressed or
///   uncompressed sizes that disagree with the header, corrupt LZF data, bad numbers, truncation.
ReadResult read_pcd(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from the bytes of a file; `name` is used in error messages.
ReadResult read_pcd_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

}  // namespace scanmend
