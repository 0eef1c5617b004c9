#include "fronts.h"

#include <algorithm>
#include <cmath>

namespace scanmend::detail {
namespace {

constexpr int kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

Fronts grow_fronts(const SparseGrid& grid, const std::vector<char>& membrane,
                   std::span<const char> boundary_flags, int band, const DetectOptions& options,
                   DetectDiagnostics& diag) {
  const FloodNodes nodes{grid};
  const std::size_t cells = grid.cell_count();
  const float h = grid.h;
  Fronts out;
  std::vector<char>& reached = out.reached;
  DisjointSets uf(std::size_t(nodes.outside()) + 1);
  reached.assign(cells, 0);
  // Far space: unstored blocks, cells beyond the band, and the outside are one plateau at +inf.
  if (options.connect_far_space) {
    const std::int64_t bx = grid.bdims[0], by = grid.bdims[1], bz = grid.bdims[2];
    for (std::int64_t b = 0; b < std::int64_t(grid.block_count()); ++b) {
      if (grid.slot_of_block[std::size_t(b)] >= 0) continue;
      const std::int64_t x = b % bx, y = b / bx % by, z = b / (bx * by);
      const std::uint32_t me = std::uint32_t(cells + std::size_t(b));
      if (x == 0 || y == 0 || z == 0 || x == bx - 1 || y == by - 1 || z == bz - 1)
        uf.unite(me, nodes.outside());
      const std::int64_t next[3] = {b + 1, b + bx, b + bx * by};
      const bool ok[3] = {x + 1 < bx, y + 1 < by, z + 1 < bz};
      for (int a = 0; a < 3; ++a)
        if (ok[a] && grid.slot_of_block[std::size_t(next[a])] < 0)
          uf.unite(me, std::uint32_t(cells + std::size_t(next[a])));
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (grid.occupied[c] || membrane[c] || std::isfinite(grid.dist[c])) continue;
      reached[c] = 1;
      int x, y, z;
      grid.coords(c, x, y, z);
      for (const auto& f : kFace) {
        const std::uint32_t nb = nodes.node(x + f[0], y + f[1], z + f[2]);
        if (nb < cells && (grid.occupied[nb] || membrane[nb] || std::isfinite(grid.dist[nb])))
          continue;
        uf.unite(std::uint32_t(c), nb);
      }
    }
  }
  const float quantum = h / 8.0f;
  const std::size_t nbuckets = std::size_t(float(band) * 8.0f) + 2;
  std::vector<std::vector<std::uint32_t>> order(nbuckets);
  for (std::size_t c = 0; c < cells; ++c)
    if (!grid.occupied[c] && !membrane[c] && std::isfinite(grid.dist[c]))
      order[std::min(nbuckets - 1, std::size_t(grid.dist[c] / quantum))].push_back(
          std::uint32_t(c));
  {
    std::vector<std::uint32_t> roots;
    for (std::size_t b = nbuckets; b-- > 0;) {
      for (const std::uint32_t c : order[b]) {
        int x, y, z;
        grid.coords(c, x, y, z);
        roots.clear();
        for (const auto& f : kFace) {
          const std::int64_t fast = grid.neighbor(c, x, y, z, f[0], f[1], f[2]);
          const std::uint32_t nb =
              fast >= 0 ? std::uint32_t(fast) : nodes.node(x + f[0], y + f[1], z + f[2]);
          if (nb < cells ? !reached[nb] : !options.connect_far_space) continue;
          roots.push_back(uf.find(nb));
        }
        reached[c] = 1;
        std::sort(roots.begin(), roots.end());
        roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
        if (roots.empty()) {
          ++diag.maxima;
          continue;
        }
        if (roots.size() == 1) {
          uf.unite(c, roots[0]);
          continue;
        }
        // Collision. Fronts meeting at d ≥ min_saddle away from any rim pass through a neck (or
        // a concavity, or a handle's opening) and merge; below that they met through the
        // sampling itself, and at a rim they met through a hole: neither merges.
        const bool deep = grid.dist[c] >= options.min_saddle_cells * h;
        if (deep && !boundary_flags[grid.src[c]]) {
          ++diag.passages;
          for (const std::uint32_t r : roots)
            uf.unite(c, r);
        } else {
          if (!deep) ++diag.leaks;
          uf.unite(c, roots[0]);
        }
      }
      std::vector<std::uint32_t>().swap(order[b]);
    }
  }
  if (options.connect_far_space) {
    // Count the far plateau's separate parts as fronts too.
    std::vector<std::uint32_t> far_roots;
    for (std::size_t b = 0; b < grid.block_count(); ++b)
      if (grid.slot_of_block[b] < 0) far_roots.push_back(uf.find(std::uint32_t(cells + b)));
    far_roots.push_back(uf.find(nodes.outside()));
    std::sort(far_roots.begin(), far_roots.end());
    diag.maxima += std::size_t(std::unique(far_roots.begin(), far_roots.end()) - far_roots.begin());
  }
  // Flatten so that later parallel reads need no path compression.
  // In place: a second array of #cells would be 240 MB on 4 M points (docs/detect.md, memory).
  for (std::size_t i = 0; i < uf.parent.size(); ++i)
    uf.parent[i] = uf.find(std::uint32_t(i));
  out.root = std::move(uf.parent);
  const std::vector<std::uint32_t>& root = out.root;
  // The outside: the far plateau when it takes part, else every region reaching the grid's
  // bounding box (its 3-cell margin lies in the band).
  std::vector<char>& is_outer = out.is_outer;
  is_outer.assign(root.size(), 0);
  is_outer[root[nodes.outside()]] = 1;
  if (!options.connect_far_space)
    for (std::size_t c = 0; c < cells; ++c) {
      if (!reached[c]) continue;
      int x, y, z;
      grid.coords(c, x, y, z);
      if (x == 0 || y == 0 || z == 0 || x == grid.dims[0] - 1 || y == grid.dims[1] - 1 ||
          z == grid.dims[2] - 1)
        is_outer[root[c]] = 1;
    }
  return out;
}

}  // namespace scanmend::detail
