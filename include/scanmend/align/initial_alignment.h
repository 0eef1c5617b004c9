#pragma once
// The coarse alignment ICP starts from (paper §6.1): centroids matched, the principal frames
// (the axes of the oriented bounding boxes) matched, and the normals checked so that the copy is
// not turned over. The in-plane axes of a round band are arbitrary and every axis has a sign
// ambiguity, so instead of guessing signs from skewness we score every candidate frame pairing
// by its nearest-neighbour RMS distance and keep the best one whose normals agree.

#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {

struct InitialAlignmentOptions {
  /// Also try mirrored pairings (det −1). Off by default: a mirror is the user's choice (§6.1).
  bool allow_reflection = false;
  /// Rotations about the least-variance axis tried per axis-sign choice (every 360°/n): the
  /// in-plane principal axes of a near-round band are unreliable. 12 leaves ICP ≤ 15° to fix.
  int in_plane_rotations = 12;
  /// Source points (evenly spread by index) that score each candidate.
  std::size_t max_samples = 1000;
};

struct InitialAlignmentResult {
  Eigen::Matrix4f transformation = Eigen::Matrix4f::Identity();  ///< source → target
  double rms_distance = 0;  ///< RMS nearest-target distance of the scored samples
  bool reflected = false;   ///< det of the rotation block is −1
  /// The mean dot product of transformed source normals with their nearest target normals is
  /// positive (the copy is not turned over). False when normals are missing or no candidate
  /// passed, in which case the best candidate by distance alone is returned.
  bool normals_agree = false;
  int candidates = 0;  ///< frame pairings scored
};

/// Coarse source → target alignment by centroids, principal frames and a normal flip check.
/// @param[in] source          #S points (≥ 3)
/// @param[in] source_normals  empty or #S unit normals
/// @param[in] target_tree     kd-tree over the #T target points (≥ 3)
/// @param[in] target_normals  empty or #T unit normals
InitialAlignmentResult initial_alignment(std::span<const Vec3f> source,
                                         std::span<const Vec3f> source_normals,
                                         const KdTree& target_tree,
                                         std::span<const Vec3f> target_normals,
                                         const InitialAlignmentOptions& options = {});

}  // namespace scanmend
