#pragma once
// The ICP iteration shared by geometric and coloured ICP: only how correspondences are found
// differs between them (3-D or 6-D nearest neighbours).

#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/align/icp.h"
#include "scanmend/align/registration_result.h"
#include "scanmend/core/types.h"

namespace scanmend::detail {

struct Correspondence {
  Index source;
  Index target;
  float sq_distance;  ///< in the space the pair was found in (3-D or 6-D)
};

/// Fills `pairs` with the correspondences of the #S source points moved by the current transform
/// (`moved`), in source order, leaving out those beyond the maximum distance.
using FindCorrespondences =
    std::function<void(std::span<const Vec3f> moved, std::vector<Correspondence>& pairs)>;

struct IcpLoopResult {
  RegistrationResult registration;
  std::vector<Correspondence> pairs;  ///< the (trimmed) correspondences at the final transform
};

IcpLoopResult run_icp(std::span<const Vec3f> source, std::span<const Vec3f> target,
                      std::span<const Vec3f> target_normals, const Eigen::Matrix4f& initial,
                      IcpMetric metric, float trim_fraction, const IcpConvergence& convergence,
                      const FindCorrespondences& find);

}  // namespace scanmend::detail
