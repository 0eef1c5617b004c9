#include "scanmend/align/icp.h"

#include "icp_loop.h"

namespace scanmend {

RegistrationResult icp(std::span<const Vec3f> source, const KdTree& target_tree,
                       const Eigen::Matrix4f& initial, const IcpOptions& options,
                       std::span<const Vec3f> target_normals) {
  const std::span<const Vec3f> target = target_tree.points();
  const float max_d2 = options.max_correspondence_distance * options.max_correspondence_distance;
  std::vector<Neighbor> nearest(source.size());
  auto find = [&](std::span<const Vec3f> moved, std::vector<detail::Correspondence>& pairs) {
#pragma omp parallel for schedule(static, 256) if (moved.size() >= 4096)
    for (std::int64_t i = 0; i < std::int64_t(moved.size()); ++i)
      nearest[std::size_t(i)] = target_tree.nearest(moved[std::size_t(i)]);
    pairs.clear();
    for (Index i = 0; i < source.size(); ++i)
      if (nearest[i].sq_distance <= max_d2)
        pairs.push_back({i, nearest[i].index, nearest[i].sq_distance});
  };
  return detail::run_icp(source, target, target_normals, initial, options.metric,
                         options.trim_fraction, options.convergence, find)
      .registration;
}

}  // namespace scanmend
