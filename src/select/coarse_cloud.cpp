#include "scanmend/select/coarse_cloud.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "scanmend/core/error.h"

#include "voxel.h"

namespace scanmend {

SelectContext CoarseCloud::context() const {
  SelectContext c;
  c.tree = tree.get();
  c.graph = &graph;
  c.k1 = k1;
  c.k2 = k2;
  c.excluded = excluded;
  c.spacing = cell;
  return c;
}

CoarseCloud coarsen_for_selection(const PointCloud& cloud, const SelectContext& ctx, float cell) {
  SCANMEND_CHECK(cell > 0, "coarsen_for_selection: cell must be positive");
  SCANMEND_CHECK(cloud.has_normals(), "coarsen_for_selection needs normals");
  const std::size_t n = cloud.size();
  const Eigen::AlignedBox3f box = bounding_box(cloud);
  struct Best {
    float d2;
    Index i;
  };
  std::unordered_map<std::uint64_t, Best> cells;
  std::vector<std::uint64_t> key_of(n);
  for (Index i = 0; i < n; ++i) {
    const select_detail::Voxel v = select_detail::voxel_of(cloud.positions[i], box.min(), cell);
    const Eigen::Array3i& gi = v.cell;
    const Vec3f& nr = cloud.normals[i];
    int axis = 0;
    nr.cwiseAbs().maxCoeff(&axis);
    const std::uint64_t side = std::uint64_t(2 * axis + (nr[axis] < 0));
    const std::uint64_t key = (std::uint64_t(gi.x() & 0xfffff) << 43) |
                              (std::uint64_t(gi.y() & 0xfffff) << 23) |
                              (std::uint64_t(gi.z() & 0xfffff) << 3) | side;
    key_of[i] = key;
    auto [it, inserted] = cells.try_emplace(key, Best{v.d2, i});
    if (!inserted && v.d2 < it->second.d2) it->second = {v.d2, i};
  }
  CoarseCloud c;
  c.cell = cell;
  c.source.reserve(cells.size());
  for (const auto& kv : cells)
    c.source.push_back(kv.second.i);
  std::sort(c.source.begin(), c.source.end());
  std::unordered_map<std::uint64_t, Index> coarse_of;
  coarse_of.reserve(c.source.size());
  for (Index j = 0; j < c.source.size(); ++j)
    coarse_of.emplace(key_of[c.source[j]], j);
  c.rep_of.resize(n);
  for (Index i = 0; i < n; ++i)
    c.rep_of[i] = coarse_of.at(key_of[i]);

  const std::size_t m = c.source.size();
  c.cloud.positions.resize(m);
  c.cloud.normals.resize(m);
  for (Index j = 0; j < m; ++j) {
    c.cloud.positions[j] = cloud.positions[c.source[j]];
    c.cloud.normals[j] = cloud.normals[c.source[j]];
  }
  if (cloud.has_colors()) {
    c.cloud.colors.resize(m);
    for (Index j = 0; j < m; ++j)
      c.cloud.colors[j] = cloud.colors[c.source[j]];
  }
  if (!ctx.k1.empty()) {
    c.k1.resize(m);
    c.k2.resize(m);
    for (Index j = 0; j < m; ++j)
      c.k1[j] = ctx.k1[c.source[j]], c.k2[j] = ctx.k2[c.source[j]];
  }
  c.excluded.assign(m, 0);
  if (!ctx.excluded.empty())
    for (Index i = 0; i < n; ++i)
      if (ctx.excluded[i]) c.excluded[c.rep_of[i]] = 1;
  c.tree = std::make_unique<KdTree>(c.cloud.positions);
  c.graph = build_knn_graph(*c.tree, std::min<std::size_t>(10, m > 1 ? m - 1 : 1));
  return c;
}

}  // namespace scanmend
