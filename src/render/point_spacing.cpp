#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "cloud_sample.h"
#include "scanmend/core/hash_random.h"
#include "scanmend/render/render_points.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

constexpr std::size_t kMaxSubsample = 100'000;
constexpr std::size_t kMaxQueries = 4096;
constexpr std::size_t kNeighbours = 16;

}  // namespace

namespace render_detail {

// The spacing is measured as a density, 1 / sqrt(points per unit area), from the radius d of
// the 16 nearest neighbours: 16 points in π d² of surface (16, not fewer, so that lattices and
// random samples of one density agree within a few per cent). A density (unlike the
// nearest-neighbour distance) survives random thinning, so a large cloud is thinned to at most
// 100k points with probability p and the density scaled back by 1 / p; the median over random
// query points ignores outliers and borders.
CloudSample sample_cloud(std::span<const Vec3f> positions, std::span<const Vec3f> normals) {
  CloudSample out;
  const std::size_t n = positions.size();
  if (n < 2) return out;
  std::vector<Vec3f> sample;
  std::vector<Index> ids;
  double keep = n > kMaxSubsample ? double(kMaxSubsample) / double(n) : 1.0;
  for (std::size_t i = 0; i < n; ++i)
    if ((keep == 1.0 || unit_hash(i) < keep) && is_usable_position(positions[i])) {
      sample.push_back(positions[i]);
      ids.push_back(Index(i));
    }
  if (sample.size() < 2) return out;
  const KdTree tree(sample);
  const std::size_t queries = std::min(sample.size(), kMaxQueries);
  const std::size_t k = std::min(kNeighbours + 1, sample.size());
  std::vector<float> radius(queries, 0.0f);
  std::vector<int> pairs(queries, 0), flipped(queries, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(queries); ++q) {
    const std::size_t j = queries == sample.size()
                              ? std::size_t(q)
                              : std::size_t(splitmix64(0x5eed0000ull + q) % sample.size());
    Index idx[kNeighbours + 1];
    float d2[kNeighbours + 1];
    const std::size_t found = tree.knn(sample[j], k, idx, d2);
    radius[q] = found > 1 ? std::sqrt(d2[found - 1]) : 0.0f;
    if (normals.empty()) continue;
    const Vec3f& nq = normals[ids[j]];
    if (nq.squaredNorm() == 0) continue;
    for (std::size_t m = 1; m < found; ++m) {
      const float dot = nq.dot(normals[ids[idx[m]]]);
      if (dot == 0) continue;
      ++pairs[q];
      flipped[q] += dot < 0 ? 1 : 0;
    }
  }
  long long total_pairs = 0, total_flipped = 0;
  for (std::size_t q = 0; q < queries; ++q)
    total_pairs += pairs[q], total_flipped += flipped[q];
  out.flipped_fraction = total_pairs ? double(total_flipped) / double(total_pairs) : 0.0;
  std::erase(radius, 0.0f);  // queries on duplicated points
  if (radius.empty()) return out;
  auto mid = radius.begin() + radius.size() / 2;
  std::nth_element(radius.begin(), mid, radius.end());
  const double d = *mid;
  const double neighbours = double(k - 1);
  out.spacing = float(d * std::sqrt(std::numbers::pi * keep / neighbours));
  return out;
}

}  // namespace render_detail

float estimate_point_spacing(std::span<const Vec3f> positions) {
  return render_detail::sample_cloud(positions, {}).spacing;
}

}  // namespace scanmend
