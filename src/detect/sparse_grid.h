#pragma once
// Private to the detect module: the sparse blocked volumetric grid of §4 holding, for each cell
// within a band around the surface, the Euclidean distance from its centre to the nearest
// sample and that sample's index (a closest-point transform).

#include <cstdint>
#include <span>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend::detail {

inline constexpr int kBlockSide = 8;  // 8³ cells per block
inline constexpr int kBlockCells = kBlockSide * kBlockSide * kBlockSide;
inline constexpr Index kNoPoint = ~Index(0);
inline constexpr std::int64_t kOutside = -1;   // past the grid's bounding box
inline constexpr std::int64_t kUnstored = -2;  // in a block the band does not reach

/// The grid covers the points' bounding box plus a margin of 3 cells. Only the 8³ blocks within
/// `band_cells` (Chebyshev, rounded up to whole blocks) of a block holding points are stored,
/// found through a dense directory of blocks (1/512 of the cells, so small even for 4M points).
/// Cells farther than band_cells × h from every sample keep dist = +inf.
class SparseGrid {
 public:
  SparseGrid(std::span<const Vec3f> points, float cell_size, int band_cells);

  float h = 0;
  Vec3f origin = Vec3f::Zero();              ///< corner of cell (0, 0, 0)
  int dims[3] = {0, 0, 0};                   ///< cells per axis (multiples of 8)
  int bdims[3] = {0, 0, 0};                  ///< blocks per axis
  std::vector<std::int32_t> slot_of_block;   ///< per block: its storage slot, or -1
  std::vector<std::uint32_t> block_of_slot;  ///< per slot: the block's linear index
  std::vector<float> dist;     ///< per stored cell: distance to the nearest sample (+inf: far)
  std::vector<Index> src;      ///< per stored cell: that sample, or kNoPoint
  std::vector<char> occupied;  ///< per stored cell: 1 when a sample lies in it
  std::size_t occupied_count = 0;

  std::size_t cell_count() const { return dist.size(); }
  std::size_t block_count() const {
    return std::size_t(bdims[0]) * std::size_t(bdims[1]) * std::size_t(bdims[2]);
  }
  std::int64_t block_linear(int bx, int by, int bz) const {
    return (std::int64_t(bz) * bdims[1] + by) * bdims[0] + bx;
  }
  /// The stored cell at (x, y, z), or kOutside / kUnstored.
  std::int64_t cell(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) return kOutside;
    const std::int32_t slot = slot_of_block[std::size_t(block_linear(x >> 3, y >> 3, z >> 3))];
    if (slot < 0) return kUnstored;
    return std::int64_t(slot) * kBlockCells + ((z & 7) << 6 | (y & 7) << 3 | (x & 7));
  }
  /// The cell at (x + dx, y + dy, z + dz) given stored cell `c` at (x, y, z), |d| ≤ 1: inside
  /// the same block it is an offset, with no directory lookup.
  std::int64_t neighbor(std::size_t c, int x, int y, int z, int dx, int dy, int dz) const {
    const int lx = (x & 7) + dx, ly = (y & 7) + dy, lz = (z & 7) + dz;
    if (((lx | ly | lz) & ~7) == 0) return std::int64_t(c) + dx + 8 * dy + 64 * dz;
    return cell(x + dx, y + dy, z + dz);
  }
  void coords(std::size_t c, int& x, int& y, int& z) const {
    const std::uint32_t b = block_of_slot[c / kBlockCells];
    const int local = int(c % kBlockCells);
    const int bx = int(b % std::uint32_t(bdims[0]));
    const int by = int(b / std::uint32_t(bdims[0]) % std::uint32_t(bdims[1]));
    const int bz = int(b / (std::uint32_t(bdims[0]) * std::uint32_t(bdims[1])));
    x = bx * 8 + (local & 7);
    y = by * 8 + (local >> 3 & 7);
    z = bz * 8 + (local >> 6);
  }
  Vec3f center(int x, int y, int z) const {
    return origin + h * Vec3f(float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f);
  }
  /// Cell coordinates of a point (clamped into the grid).
  void cell_of(const Vec3f& p, int& x, int& y, int& z) const;
};

}  // namespace scanmend::detail
