#pragma once
// Iterative closest point refinement of a rigid alignment (paper §6.1, Eqs. 10–11): pair each
// source point with its nearest target point, move the source by the closed-form best rigid
// motion for those pairs, repeat.

#include <limits>
#include <span>

#include <Eigen/Core>

#include "scanmend/align/registration_result.h"
#include "scanmend/core/types.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {

enum class IcpMetric {
  /// Σ |T s − q|² (Eq. 10), solved in closed form per iteration (estimate_rigid_motion).
  PointToPoint,
  /// Σ ((T s − q) · n_q)², linearized per iteration (Chen & Medioni); needs target normals.
  /// Converges in fewer iterations on smooth surfaces and lets flat regions slide.
  PointToPlane,
};

struct IcpOptions {
  /// Pairs farther apart than this are not correspondences: the guard against partial overlap.
  float max_correspondence_distance = std::numeric_limits<float>::infinity();
  /// Of the pairs within the maximum distance, only this closest fraction moves the source
  /// (trimmed ICP); 1 keeps all. Below 1 when the overlap is unknown.
  float trim_fraction = 1.f;
  IcpMetric metric = IcpMetric::PointToPoint;
  IcpConvergence convergence;
};

/// Refines `initial` so that the transformed `source` fits the target of `target_tree`.
/// @param[in] source          #S source points (source coordinates)
/// @param[in] target_tree     kd-tree over the #T target points
/// @param[in] initial         source → target transform to start from; may be mirrored (det −1),
///                            the mirror is kept
/// @param[in] options         rejection, trimming, metric and stopping criteria
/// @param[in] target_normals  empty, or #T unit normals (required by PointToPlane)
/// Not converging is reported in the result, not thrown. Deterministic whatever the thread count.
RegistrationResult icp(std::span<const Vec3f> source, const KdTree& target_tree,
                       const Eigen::Matrix4f& initial = Eigen::Matrix4f::Identity(),
                       const IcpOptions& options = {}, std::span<const Vec3f> target_normals = {});

}  // namespace scanmend
