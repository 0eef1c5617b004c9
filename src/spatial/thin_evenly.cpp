#include "scanmend/spatial/thin_evenly.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include "scanmend/core/error.h"

namespace scanmend {

ThinnedSample thin_evenly(std::span<const Vec3f> pos, std::span<const Vec3f> nrm,
                          std::size_t budget) {
  SCANMEND_CHECK(nrm.size() == pos.size(), "thin_evenly: one normal per point");
  SCANMEND_CHECK(budget > 0, "thin_evenly: the budget must be positive");
  ThinnedSample out;
  if (pos.empty()) return out;
  Eigen::AlignedBox3f box;
  for (const Vec3f& p : pos)
    box.extend(p);
  float cell = std::max(box.diagonal().maxCoeff(), 1e-20f) / std::sqrt(float(budget));
  std::map<std::array<int, 3>, std::vector<Index>> cells;
  // Two rounds on a surface; a cloud that fills a volume (or lies along a curve) takes more.
  for (int round = 0; round < 16; ++round) {
    cells.clear();
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const Vec3f g = (pos[i] - box.min()) / cell;
      cells[{int(g.x()), int(g.y()), int(g.z())}].push_back(Index(i));
    }
    if (cells.size() <= budget) break;
    cell *= std::sqrt(float(cells.size()) / float(budget)) * 1.05f;
  }
  if (cells.size() > 2 * budget) return out;  // not thinned: no result rather than a huge one
  for (const auto& [key, members] : cells) {
    Vec3f mean = Vec3f::Zero(), normal = Vec3f::Zero();
    for (Index i : members)
      mean += pos[i], normal += nrm[i];
    mean /= float(members.size());
    if (normal.squaredNorm() == 0) continue;
    Index best = members.front();
    for (Index i : members)
      if ((pos[i] - mean).squaredNorm() < (pos[best] - mean).squaredNorm()) best = i;
    out.positions.push_back(pos[best]);
    out.normals.push_back(normal.normalized());
  }
  return out;
}

}  // namespace scanmend
