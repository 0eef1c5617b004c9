#include "sparse_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scanmend/core/error.h"

namespace scanmend::detail {
namespace {

// Chebyshev dilation of a 3-D byte mask by `radius` voxels, one axis at a time.
void dilate(std::vector<char>& mask, const int dims[3], int radius) {
  std::vector<char> tmp(mask.size());
  const std::int64_t stride[3] = {1, dims[0], std::int64_t(dims[0]) * dims[1]};
  for (int axis = 0; axis < 3; ++axis) {
    std::fill(tmp.begin(), tmp.end(), 0);
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (!mask[i]) continue;
      const int coord = int(std::int64_t(i) / stride[axis] % dims[axis]);
      const int lo = std::max(0, coord - radius), hi = std::min(dims[axis] - 1, coord + radius);
      for (int c = lo; c <= hi; ++c)
        tmp[std::size_t(std::int64_t(i) + (c - coord) * stride[axis])] = 1;
    }
    mask.swap(tmp);
  }
}

// A queued cell with the distance it was queued with: a later improvement makes it stale.
struct Entry {
  std::uint32_t cell;
  float dist;
};

// Stable LSD radix sort of `entries` by cell (keys below 2^bits), 11 bits a pass: the rounds of
// the transform hold up to a few 100k entries, where std::sort cost ~5 % of detection.
void sort_by_cell(std::vector<Entry>& entries, std::vector<Entry>& scratch, int bits) {
  if (entries.size() < 256) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const Entry& l, const Entry& r) { return l.cell < r.cell; });
    return;
  }
  constexpr int kRadixBits = 11;
  constexpr std::size_t kBins = std::size_t(1) << kRadixBits;
  scratch.resize(entries.size());
  std::size_t count[kBins];
  for (int shift = 0; shift < bits; shift += kRadixBits) {
    std::fill(count, count + kBins, 0);
    for (const Entry& e : entries)
      ++count[e.cell >> shift & (kBins - 1)];
    std::size_t offset = 0;
    for (std::size_t& c : count) {
      const std::size_t here = c;
      c = offset;
      offset += here;
    }
    for (const Entry& e : entries)
      scratch[count[e.cell >> shift & (kBins - 1)]++] = e;
    entries.swap(scratch);
  }
}

}  // namespace

void SparseGrid::cell_of(const Vec3f& p, int& x, int& y, int& z) const {
  const Vec3f q = (p - origin) / h;
  x = std::clamp(int(std::floor(q.x())), 0, dims[0] - 1);
  y = std::clamp(int(std::floor(q.y())), 0, dims[1] - 1);
  z = std::clamp(int(std::floor(q.z())), 0, dims[2] - 1);
}

SparseGrid::SparseGrid(std::span<const Vec3f> points, float cell_size, int band_cells)
    : h(cell_size) {
  SCANMEND_CHECK(cell_size > 0 && std::isfinite(cell_size), "SparseGrid: bad cell size");
  SCANMEND_CHECK(!points.empty(), "SparseGrid: no points");
  Vec3f lo = points[0], hi = points[0];
  for (const Vec3f& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  constexpr int margin = 3;
  origin = lo - Vec3f::Constant(margin * h);
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil(double(hi[a] - lo[a]) / h) + 2 * margin + 1;
    SCANMEND_CHECK(cells < double(1 << 20), "SparseGrid: cell size too small for the extent");
    bdims[a] = int((std::int64_t(cells) + kBlockSide - 1) / kBlockSide);
    dims[a] = bdims[a] * kBlockSide;
  }
  // The block directory is dense (one slot per block of the box): 2^26 blocks hold 320 MB of
  // it, 32 times the 2^21 that detect_holes' default cap of 1024 cells a side allows.
  SCANMEND_CHECK(block_count() <= (std::size_t(1) << 26),
                 "SparseGrid: cell size too small for the extent (" + std::to_string(dims[0]) +
                     " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " cells)");
  // Blocks holding samples, dilated by the band; stored in directory order (deterministic).
  std::vector<char> mask(block_count(), 0);
  for (const Vec3f& p : points) {
    int x, y, z;
    cell_of(p, x, y, z);
    mask[std::size_t(block_linear(x >> 3, y >> 3, z >> 3))] = 1;
  }
  dilate(mask, bdims, (band_cells + kBlockSide - 1) / kBlockSide);
  slot_of_block.assign(mask.size(), -1);
  for (std::size_t b = 0; b < mask.size(); ++b)
    if (mask[b]) {
      slot_of_block[b] = std::int32_t(block_of_slot.size());
      block_of_slot.push_back(std::uint32_t(b));
    }
  const std::size_t cells = block_of_slot.size() * kBlockCells;
  dist.assign(cells, std::numeric_limits<float>::infinity());
  src.assign(cells, kNoPoint);
  occupied.assign(cells, 0);

  // Closest-point transform by ordered propagation (a Dijkstra on the 18-neighbour lattice with
  // a bucket queue of width h/4): each cell inherits the nearest sample of the neighbour that
  // offers it the smallest distance. Exact up to the lattice's well-known sub-cell errors, and
  // linear in the band's cells, unlike one kd-tree query per cell.
  for (std::size_t i = 0; i < points.size(); ++i) {
    int x, y, z;
    cell_of(points[i], x, y, z);
    const std::size_t c = std::size_t(cell(x, y, z));
    const float d = (points[i] - center(x, y, z)).norm();
    if (!occupied[c]) ++occupied_count;
    occupied[c] = 1;
    if (d < dist[c]) {
      dist[c] = d;
      src[c] = Index(i);
    }
  }
  const float quantum = 0.25f * h;
  const float limit = float(band_cells) * h;
  const std::size_t nbuckets = std::size_t(std::ceil(limit / quantum)) + 2;
  // Entries carry the distance they were queued with: a later improvement makes them stale.
  std::vector<std::vector<Entry>> buckets(nbuckets);
  for (std::size_t c = 0; c < cells; ++c)
    if (occupied[c])
      buckets[std::min(nbuckets - 1, std::size_t(dist[c] / quantum))].push_back(
          {std::uint32_t(c), dist[c]});
  std::vector<Entry> round, sort_scratch;
  int cell_bits = 1;
  while (cell_bits < 32 && (std::size_t(1) << cell_bits) < cells)
    ++cell_bits;
  for (std::size_t b = 0; b < nbuckets; ++b) {
    // In rounds: cells pushed into the bucket being scanned wait for the next round. Each round
    // is scanned in cell order, so memory is walked block by block instead of at random (the
    // transform is memory-bound; this halved its time on dragon.ply).
    while (!buckets[b].empty()) {
      round.swap(buckets[b]);
      buckets[b].clear();
      // By cell only: two entries of one cell have different distances, so at most one of them
      // is current and their relative order cannot matter.
      sort_by_cell(round, sort_scratch, cell_bits);
      std::uint32_t block_slot = ~std::uint32_t(0);
      int bx0 = 0, by0 = 0, bz0 = 0;
      for (std::size_t j = 0; j < round.size(); ++j) {
        const Entry e = round[j];
        const std::uint32_t c = e.cell;
        if (e.dist != dist[c]) continue;  // stale
        // coords(c) without its three divisions for each cell: sorted, a round visits its
        // cells block by block.
        if (c / kBlockCells != block_slot) {
          block_slot = c / kBlockCells;
          coords(std::size_t(block_slot) * kBlockCells, bx0, by0, bz0);
        }
        const int local = int(c % kBlockCells);
        const int x = bx0 + (local & 7), y = by0 + (local >> 3 & 7), z = bz0 + (local >> 6);
        const Vec3f& p = points[src[c]];
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              // 18-neighbourhood (faces and edges): the corners add 8 evaluations per cell for a
              // closest point they almost always get through an edge neighbour anyway.
              if (!(dx | dy | dz) || (dx && dy && dz)) continue;
              const std::int64_t nc = neighbor(c, x, y, z, dx, dy, dz);
              if (nc < 0) continue;
              const float d2 = (p - center(x + dx, y + dy, z + dz)).squaredNorm();
              const float old = dist[std::size_t(nc)];
              if (d2 >= old * old || d2 > limit * limit) continue;
              const float d = std::sqrt(d2);
              if (d >= old) continue;
              dist[std::size_t(nc)] = d;
              src[std::size_t(nc)] = src[c];
              buckets[std::max(b, std::min(nbuckets - 1, std::size_t(d / quantum)))].push_back(
                  {std::uint32_t(nc), d});
            }
      }
    }
    std::vector<Entry>().swap(buckets[b]);
  }
}

}  // namespace scanmend::detail
