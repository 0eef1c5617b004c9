#pragma once
// PLY reading and writing (ascii, binary_little_endian, binary_big_endian).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "scanmend/io/read_options.h"

namespace scanmend {

/// Reads a PLY file. Vertex properties x y z (float or double, required), nx ny nz, red green
/// blue [alpha] (uchar, ushort or float in [0, 1]) fill the matching PointCloud members; every
/// other vertex property becomes a ScalarField. `face` elements (vertex_indices or vertex_index)
/// become triangles; other elements are parsed and skipped. Throws InputError.
ReadResult read_ply(const std::filesystem::path& path, const ReadOptions& options = {});
ReadResult read_ply_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options = {});

enum class PlyFormat { BinaryLittleEndian, Ascii };

struct PlyWriteOptions {
  PlyFormat format = PlyFormat::BinaryLittleEndian;
  bool write_normals = true;    ///< when the cloud has them
  bool write_colors = true;     ///< as uchar red green blue (and alpha when present)
  bool write_fields = true;     ///< extra ScalarFields, each in its own type
  bool write_faces = false;     ///< triangles as `element face` (list uchar int vertex_indices)
  std::vector<std::string> comments;
};

/// Writes `cloud` as PLY: float x y z, float nx ny nz, uchar colours, extra fields. The file is
/// written to a temporary file in the same folder and renamed into place, so readers never see a
/// partial file. Throws ProcessingError when it cannot be written.
void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               const PlyWriteOptions& options = {});

/// The PLY bytes write_ply would write.
std::vector<std::uint8_t> encode_ply(const PointCloud& cloud, const PlyWriteOptions& options = {});

}  // namespace scanmend
