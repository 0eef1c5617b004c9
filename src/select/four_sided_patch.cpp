#include "scanmend/select/four_sided_patch.h"

#include <limits>

#include "scanmend/core/error.h"
#include "scanmend/select/region_grow.h"

namespace scanmend {

FourSidedPatch select_four_sided_patch(std::span<const Vec3f> positions,
                                       std::span<const Vec3f> normals, const KnnGraph& graph,
                                       Index seed, const FourSidedPatchOptions& options) {
  SCANMEND_CHECK(options.half_length > 0, "four-sided patch needs L > 0");
  SCANMEND_CHECK(seed < positions.size() && graph.size() == positions.size(),
                 "seed or graph does not match the positions");
  const float L = options.half_length;
  RegionGrower grower(positions.size());
  FourSidedPatch patch;
  // First frame: the graph-connected ball of radius L around the seed.
  const Vec3f s = positions[seed];
  const Index seeds[1] = {seed};
  grower.grow(
      graph, seeds, [&](Index i) { return (positions[i] - s).squaredNorm() <= L * L; },
      patch.indices);
  if (patch.indices.size() < 3) {
    patch.frame.origin = s;
    patch.frame.count = patch.indices.size();
    patch.corners.fill(seed);
    return patch;
  }
  patch.frame = fit_local_frame(positions, patch.indices, mean_normal(normals, patch.indices));
  for (int it = 0; it < std::max(1, options.iterations); ++it) {
    // Start from the point nearest the centre of mass o, as §5.1 does.
    Index start = seed;
    float best = std::numeric_limits<float>::max();
    for (Index i : patch.indices) {
      const float d = (positions[i] - patch.frame.origin).squaredNorm();
      if (d < best) best = d, start = i;
    }
    const LocalFrame f = patch.frame;
    std::vector<Index> square;
    const Index starts[1] = {start};
    grower.grow(
        graph, starts,
        [&](Index i) {
          const Vec3f l = f.to_local(positions[i]);
          return std::abs(l.x()) <= L && std::abs(l.y()) <= L && std::abs(l.z()) <= 2 * L;
        },
        square);
    if (square.size() < 3) break;
    patch.indices = std::move(square);
    patch.frame = fit_local_frame(positions, patch.indices, mean_normal(normals, patch.indices));
  }
  // Farthest corners: maximal ±x ± y in the final frame.
  const float sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int c = 0; c < 4; ++c) {
    float best = -std::numeric_limits<float>::max();
    for (Index i : patch.indices) {
      const Vec3f l = patch.frame.to_local(positions[i]);
      const float score = sx[c] * l.x() + sy[c] * l.y();
      if (score > best) best = score, patch.corners[c] = i;
    }
  }
  return patch;
}

}  // namespace scanmend
