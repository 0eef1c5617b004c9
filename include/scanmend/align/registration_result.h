#pragma once
// What every registration in the align module returns and how it decides to stop (after
// Open3D's RegistrationResult and ICPConvergenceCriteria).

#include <cstddef>

#include <Eigen/Core>

namespace scanmend {

/// ICP stops when an iteration changes both fitness and inlier RMSE by less than these (absolute
/// changes, as Open3D's "relative" criteria are), or the increment it applied is below
/// `min_step` (rotation in radians, translation relative to the source's RMS radius), or after
/// `max_iterations` updates.
struct IcpConvergence {
  int max_iterations = 50;
  double relative_fitness = 1e-6;
  double relative_rmse = 1e-6;
  double min_step = 1e-7;
};

struct RegistrationResult {
  /// Maps source coordinates to target coordinates; its 3 × 3 block is orthogonal and keeps the
  /// determinant (+1 or −1, a mirror) of the initial transform.
  Eigen::Matrix4f transformation = Eigen::Matrix4f::Identity();
  /// Fraction of source points with a correspondence within the maximum distance, at the final
  /// transform.
  double fitness = 0;
  /// RMS geometric distance of the correspondences used (after trimming), at the final transform.
  double inlier_rmse = 0;
  /// Coloured ICP only: RMS RGB distance (colour units, [0, √3]) of the correspondences used.
  double color_rmse = 0;
  std::size_t correspondences = 0;  ///< correspondences used at the final transform
  int iterations = 0;               ///< transform updates applied
  bool converged = false;           ///< a criterion of IcpConvergence other than max_iterations
};

}  // namespace scanmend
