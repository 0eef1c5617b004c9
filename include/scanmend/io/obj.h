#pragma once
// Wavefront OBJ meshes read as point clouds with their faces.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads the geometry of a Wavefront OBJ file.
///
/// `v x y z [w]` (w ignored) or `v x y z r g b` (the colour extension written by MeshLab and
/// others; 0..1 floats, or 0..255 when any colour value in the file exceeds 1) — all vertices
/// of a file must agree on having a colour. `f` corners are `i`, `i/j`, `i//k` or `i/j/k`, with
/// 1-based or negative (relative to the vertices defined so far) indices; polygons are
/// fan-triangulated. `vn` normals become per-point normals only when the mapping is
/// unambiguous: every face corner of a vertex names the same `vn`, and every vertex gets one;
/// or, when no face corner names a normal, the file has exactly one `vn` per `v` (in order).
/// Otherwise normals are dropped with a warning. Every other statement (vt, g, o, s, usemtl,
/// mtllib, l, p, ...) is ignored; whole-line comments go to diagnostics.comments.
///
/// @param[in] path     the file; InputError when missing, a directory or empty.
/// @param[in] options  max_points caps the vertex count; read_faces keeps triangles.
/// @return positions (colors, normals when present) and triangles after clean_point_cloud;
///   diagnostics.format "obj", declared_points = the number of `v` lines.
/// @throws InputError "<name>: line N: <problem>" for a bad number, a wrong number of values, a
///   face index that is zero or out of range, or a file without vertices.
ReadResult read_obj(const std::filesystem::path& path, const ReadOptions& options = {});

/// Same, from the bytes of a file; `name` is used in error messages.
ReadResult read_obj_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

}  // namespace scanmend
