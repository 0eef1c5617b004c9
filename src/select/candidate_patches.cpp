#include "candidate_patches.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scanmend::select_detail {

int sector_of(float x, float y) {
  double phi = std::atan2(double(y), double(x));
  if (phi < 0) phi += 2 * std::numbers::pi;
  return std::min(kRotations - 1, int(phi / kStep));
}

std::array<float, kRotations> hole_profile(std::span<const Vec3f> positions, const HoleRegion& hole,
                                           const LocalFrame& frame) {
  std::array<float, kRotations> rho;
  rho.fill(-1.f);
  for (Index b : hole.boundary) {
    const Vec3f l = frame.to_local(positions[b]);
    const int s = sector_of(l.x(), l.y());
    const float d = std::hypot(l.x(), l.y());
    rho[s] = rho[s] < 0 ? d : std::min(rho[s], d);
  }
  std::vector<int> known;
  for (int s = 0; s < kRotations; ++s)
    if (rho[s] >= 0) known.push_back(s);
  if (known.empty()) {
    rho.fill(hole.radius);
    return rho;
  }
  std::array<float, kRotations> out = rho;
  for (int s = 0; s < kRotations; ++s) {
    if (rho[s] >= 0) continue;
    int prev = s, next = s, dp = 0, dn = 0;
    while (rho[prev] < 0)
      prev = (prev + kRotations - 1) % kRotations, ++dp;
    while (rho[next] < 0)
      next = (next + 1) % kRotations, ++dn;
    out[s] = (rho[prev] * dn + rho[next] * dp) / float(dp + dn);
  }
  return out;
}

PatchCloud make_patch_cloud(const PointCloud& cloud, const SelectContext& ctx) {
  PatchCloud p;
  p.graph = make_ball_graph(*ctx.graph, cloud.positions, ctx.tree->leaf_order());
  const std::vector<Index>& from = p.graph.original;
  auto gather = [&](auto src, auto& dst) {
    if (src.empty()) return;
    dst.resize(from.size());
    for (std::size_t j = 0; j < from.size(); ++j)
      dst[j] = src[from[j]];
  };
  gather(std::span<const Vec3f>(cloud.normals), p.normals);
  gather(std::span<const Vec3f>(cloud.colors), p.colors);
  gather(ctx.k1, p.k1);
  gather(ctx.k2, p.k2);
  gather(ctx.excluded, p.excluded);
  return p;
}

void grow_ball(const PatchCloud& pc, const PointCloud& cloud, RegionGrower& grower, Index center,
               float radius, std::vector<Index>& out) {
  out.clear();
  grower.grow_ball(pc.graph, pc.graph.renumbered[center], cloud.positions[center], radius, out);
}

void keep_disc(std::span<const Vec3f> pos, const LocalFrame& f, float radius,
               std::span<const Index> ball, std::vector<Index>& out,
               std::vector<Eigen::Vector2f>* xy) {
  out.clear();
  if (xy) xy->clear();
  for (Index i : ball) {
    const Vec3f l = f.to_local(pos[i]);
    if (l.x() * l.x() + l.y() * l.y() <= radius * radius && std::abs(l.z()) <= radius) {
      out.push_back(i);
      if (xy) xy->emplace_back(l.x(), l.y());
    }
  }
}

RotatedStats rotated_stats(const PatchCloud& pc, std::span<const Index> disc, const LocalFrame& f,
                           const std::array<float, kRotations>& profile, bool has_color,
                           PatchScratch& sc) {
  const std::span<const Vec3f> ppos = pc.positions();
  RotatedStats stats;
  auto& by_sector = sc.by_sector;
  auto& psum = sc.psum;
  auto& pmax = sc.pmax;
  auto& pmin = sc.pmin;
  // Stats per rotation: a point in candidate sector s lands in hole sector s + i and counts
  // when it lies beyond the hole's profile there. Per sector, the points sorted by radius
  // (descending) and prefix statistics give each rotation's share by one binary search.
  std::array<std::array<double, 5>, kRotations> sum{};
  std::array<std::array<float, 5>, kRotations> mx, mn;
  for (auto& a : mx)
    a.fill(-std::numeric_limits<float>::max());
  for (auto& a : mn)
    a.fill(std::numeric_limits<float>::max());
  for (auto& sec : by_sector)
    sec.clear();
  for (Index i : disc) {
    const Vec3f l = f.to_local(ppos[i]);
    SectorItem item;
    item.rho = std::hypot(l.x(), l.y());
    item.v = {pc.k1.empty() ? 0.f : pc.k1[i], pc.k2.empty() ? 0.f : pc.k2[i], 0, 0, 0};
    if (has_color)
      item.v[2] = pc.colors[i][0], item.v[3] = pc.colors[i][1], item.v[4] = pc.colors[i][2];
    by_sector[sector_of(l.x(), l.y())].push_back(item);
  }
  for (int sec = 0; sec < kRotations; ++sec) {
    auto& items = by_sector[sec];
    std::stable_sort(items.begin(), items.end(),
                     [](const SectorItem& a, const SectorItem& b) { return a.rho > b.rho; });
    const std::size_t m = items.size();
    psum.assign((m + 1) * 5, 0.0);
    pmax.assign((m + 1) * 5, -std::numeric_limits<float>::max());
    pmin.assign((m + 1) * 5, std::numeric_limits<float>::max());
    for (std::size_t k = 0; k < m; ++k)
      for (int q = 0; q < 5; ++q) {
        psum[(k + 1) * 5 + q] = psum[k * 5 + q] + items[k].v[q];
        pmax[(k + 1) * 5 + q] = std::max(pmax[k * 5 + q], items[k].v[q]);
        pmin[(k + 1) * 5 + q] = std::min(pmin[k * 5 + q], items[k].v[q]);
      }
    for (int rot = 0; rot < kRotations; ++rot) {
      const float limit = profile[(sec + rot) % kRotations];
      const std::size_t k =
          std::size_t(std::partition_point(items.begin(), items.end(),
                                           [&](const SectorItem& it) { return it.rho > limit; }) -
                      items.begin());
      if (k == 0) continue;
      stats.count[rot] += k;
      for (int q = 0; q < 5; ++q) {
        sum[rot][q] += psum[k * 5 + q];
        mx[rot][q] = std::max(mx[rot][q], pmax[k * 5 + q]);
        mn[rot][q] = std::min(mn[rot][q], pmin[k * 5 + q]);
      }
    }
  }
  for (int rot = 0; rot < kRotations; ++rot) {
    const std::size_t cnt = stats.count[rot];
    auto& sig = stats.geometry_color[rot];
    if (cnt == 0) continue;
    for (int q = 0; q < 5; ++q) {
      sig[3 * q] = float(sum[rot][q] / double(cnt));
      sig[3 * q + 1] = mx[rot][q];
      sig[3 * q + 2] = mn[rot][q];
    }
  }
  return stats;
}

}  // namespace scanmend::select_detail
