#pragma once
// The pieces of a candidate patch that rank_candidates builds for every centre (paper §5.2): the
// cloud renumbered for the patches' reads, a patch's ball and disc, the hole's polar profile
// and the per-rotation signature statistics of a patch outside that profile. Internal to the
// select module.

#include <array>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/select/ball_graph.h"
#include "scanmend/select/hole_region.h"
#include "scanmend/select/local_frame.h"
#include "scanmend/select/rank_candidates.h"
#include "scanmend/select/region_grow.h"

namespace scanmend::select_detail {

inline constexpr int kRotations = 24;
inline constexpr double kStep = 2 * std::numbers::pi / kRotations;

/// The 15° sector (0..23) of the in-plane direction (x, y).
int sector_of(float x, float y);

/// The hole region in its frame as a star-shaped polar profile: per 15° sector, the smallest
/// in-plane distance of a rim point (a detector's rim may be a band several points deep; its
/// innermost points mark the edge of the void). Sectors without rim points are interpolated
/// around the circle.
std::array<float, kRotations> hole_profile(std::span<const Vec3f> positions, const HoleRegion& hole,
                                           const LocalFrame& frame);

/// Per-rotation whole-patch statistics of κ1, κ2, R, G, B over the candidate points that fall
/// outside the hole region once rotated by i × 15°.
struct RotatedStats {
  std::array<std::array<float, 15>, kRotations> geometry_color{};  // f1..f6 then g1..g9
  std::array<std::size_t, kRotations> count{};
};

/// One cover centre's outcome.
struct Evaluated {
  bool ok = false;
  int reject = 0;  // 1 excluded, 2 sparse, 3 fold
  LocalFrame frame;
  std::size_t points = 0;
  // Only for the centres that pass (often a minority: the Kinect frame's small holes keep 25 k
  // of 86 k), so that the ranking's memory follows the evaluated patches.
  std::unique_ptr<RotatedStats> stats;
};

/// The cloud as the candidate patches read it, renumbered in the kd-tree's leaf order so that a
/// patch's points lie nearly contiguous in memory (the patches of one ranking visit ~70 M points
/// on the dragon; in the scan's own order each visit was a cache miss). The same points are
/// visited in the same order and summed in it, so every figure is the original's; indices
/// outside the patches (centres) stay the cloud's.
struct PatchCloud {
  BallGraph graph;  // graph.positions, renumbered
  std::vector<Vec3f> normals, colors;
  std::vector<float> k1, k2;
  std::vector<std::uint8_t> excluded;

  std::span<const Vec3f> positions() const { return graph.positions; }
};

PatchCloud make_patch_cloud(const PointCloud& cloud, const SelectContext& ctx);

/// A patch point as the rotated statistics sort it within its sector.
struct SectorItem {
  float rho;
  std::array<float, 5> v;  // κ1, κ2, R, G, B
};

/// One thread's buffers for building candidate patches and their statistics.
struct PatchScratch {
  explicit PatchScratch(std::size_t n) : grower(n) {}
  RegionGrower grower;
  std::vector<Index> ball, disc, annulus;
  std::vector<Eigen::Vector2f> xy;  // the disc's in-plane coordinates
  std::array<std::vector<SectorItem>, kRotations> by_sector;
  std::vector<double> psum;
  std::vector<float> pmax, pmin;
};

/// The graph-connected points within `radius` of the centre point (a cloud index), in
/// breadth-first order from it (a fixed order: sums over them do not depend on which thread grew
/// them), as PatchCloud indices.
void grow_ball(const PatchCloud& pc, const PointCloud& cloud, RegionGrower& grower, Index center,
               float radius, std::vector<Index>& out);

/// The compared disc: the points of `ball` within `radius` of the frame's origin in the plane and
/// within `radius` of it in height (a cylinder, so that relief does not thin the outer rings as a
/// 3-D ball would). `xy`, when given, receives the kept points' in-plane coordinates.
void keep_disc(std::span<const Vec3f> pos, const LocalFrame& f, float radius,
               std::span<const Index> ball, std::vector<Index>& out,
               std::vector<Eigen::Vector2f>* xy = nullptr);

/// The statistics of the patch `disc` (PatchCloud indices) in frame `f` at each of the 24
/// rotations against the hole's `profile` (§5.2.2, Eqs. 8–9's f1–f6 and g1–g9).
RotatedStats rotated_stats(const PatchCloud& pc, std::span<const Index> disc, const LocalFrame& f,
                           const std::array<float, kRotations>& profile, bool has_color,
                           PatchScratch& sc);

}  // namespace scanmend::select_detail
