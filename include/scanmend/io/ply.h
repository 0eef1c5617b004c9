#pragma once
// PLY reading and writing (ascii, binary_little_endian, binary_big_endian).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Longest polygon accepted in a `face` element (corners); longer lists are InputError.
inline constexpr std::uint64_t kPlyMaxFaceCorners = 1024;
/// Longest list accepted in any other property (vertex lists, lists of skipped elements).
inline constexpr std::uint64_t kPlyMaxListLength = 65536;

/// Reads a PLY file (ascii, binary_little_endian or binary_big_endian; every scalar type under
/// both names, char/int8 ... double/float64; `\n` or `\r\n` header and ascii line endings).
///
/// Vertex properties:
/// - x y z: float or double, required (else InputError);
/// - nx ny nz: normals (any scalar type) when all three are present;
/// - red green blue [alpha] (or diffuse_red ...): colour when all three are uchar (/255),
///   ushort (/65535) or float/double (clamped to [0, 1], counted in a warning);
/// - every other scalar property becomes a ScalarField keeping its type; vertex list properties
///   are skipped with a warning.
/// The `face` element's vertex_indices (or vertex_index) list of any integer type becomes
/// cloud.triangles by fan triangulation when options.read_faces; faces with fewer than 3
/// corners are dropped and counted. Every other element is parsed and skipped. Comment and
/// obj_info lines go to diagnostics.comments. The cloud is then cleaned (clean_point_cloud), so
/// cloud.source_index maps each point to its vertex index in the file.
///
/// Throws InputError ("<file>: <problem>", one line) for a missing or empty file, bad magic,
/// a missing end_header, unknown format/type/keyword, property before any element, no vertex
/// element or no x/y/z, element counts the remaining bytes cannot hold (checked before anything
/// is allocated), more vertices than options.max_points, negative list lengths or lengths over
/// kPlyMaxFaceCorners / kPlyMaxListLength, face indices out of range, truncated data,
/// unparsable or out-of-range ascii numbers, and no finite point.
ReadResult read_ply(const std::filesystem::path& path, const ReadOptions& options = {});
/// Same, from bytes in memory; `name` stands for the file in messages.
ReadResult read_ply_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

/// Output encoding. Big-endian output exists for interchange and for testing the reader.
enum class PlyFormat { BinaryLittleEndian, Ascii, BinaryBigEndian };

struct PlyWriteOptions {
  PlyFormat format = PlyFormat::BinaryLittleEndian;
  bool write_normals = true;  ///< when the cloud has them
  bool write_colors = true;   ///< as uchar red green blue (and alpha when present)
  bool write_fields = true;   ///< extra ScalarFields, each in its own type
  bool write_faces = false;   ///< triangles as `element face` (list uchar int vertex_indices)
  std::vector<std::string> comments;
};

/// Writes `cloud` as PLY: float x y z, float nx ny nz, uchar red green blue (colours in [0, 1]
/// times 255, rounded) and uchar alpha when present, then each ScalarField in its own type (values
/// rounded and clamped to the type's range for integer types, NaN written as 0), then optionally
/// `element face` with `list uchar int vertex_indices`. The file is written to a temporary file
/// in the same folder and renamed into place (write_file_atomically), so readers never see a
/// partial file. Throws ProcessingError when it cannot be written, PreconditionError when the
/// cloud is inconsistent (PointCloud::validate) or a field name is empty, contains blanks or
/// repeats a property already written.
void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               const PlyWriteOptions& options = {});

/// The PLY bytes write_ply would write.
std::vector<std::uint8_t> encode_ply(const PointCloud& cloud, const PlyWriteOptions& options = {});

}  // namespace scanmend
