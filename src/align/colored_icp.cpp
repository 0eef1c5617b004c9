#include "scanmend/align/colored_icp.h"

#include <cmath>

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include "icp_loop.h"
#include "scanmend/core/error.h"

namespace scanmend {
namespace {

using Point6 = std::array<float, 6>;

struct Adaptor6 {
  const std::vector<Point6>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree6 = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor6>,
                                                  Adaptor6, 6, Index>;

}  // namespace

float default_color_scale(std::span<const Vec3f> points) {
  if (points.empty()) return 1.f;
  Eigen::AlignedBox3f box;
  for (const auto& p : points)
    box.extend(p);
  const float diagonal = box.diagonal().norm();
  return diagonal > 0 ? 0.25f * diagonal : 1.f;
}

RegistrationResult colored_icp(std::span<const Vec3f> source_points,
                               std::span<const Vec3f> source_colors,
                               std::span<const Vec3f> target_points,
                               std::span<const Vec3f> target_colors, const Eigen::Matrix4f& initial,
                               const ColoredIcpOptions& options) {
  SCANMEND_CHECK(source_colors.size() == source_points.size(), "one colour per source point");
  SCANMEND_CHECK(target_colors.size() == target_points.size(), "one colour per target point");
  const float s =
      options.color_scale > 0 ? options.color_scale : default_color_scale(source_points);
  Eigen::Array3f channel;
  for (int c = 0; c < 3; ++c) {
    SCANMEND_CHECK(options.color_weights[c] >= 0, "colour weights must be non-negative");
    channel[c] = s * std::sqrt(options.color_weights[c]);
  }
  auto lift = [&](const Vec3f& p, const Vec3f& rgb) {
    const Eigen::Array3f c = rgb.array() * channel;
    return Point6{p.x(), p.y(), p.z(), c[0], c[1], c[2]};
  };
  std::vector<Point6> target6(target_points.size());
  for (std::size_t i = 0; i < target6.size(); ++i)
    target6[i] = lift(target_points[i], target_colors[i]);
  Adaptor6 adaptor{&target6};
  Tree6 tree(6, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (!target6.empty()) tree.buildIndex();

  const float max_d2 = options.max_correspondence_distance * options.max_correspondence_distance;
  std::vector<Index> nearest(source_points.size());
  std::vector<float> nearest_d2(source_points.size());
  auto find = [&](std::span<const Vec3f> moved, std::vector<detail::Correspondence>& pairs) {
#pragma omp parallel for schedule(static, 256) if (moved.size() >= 4096)
    for (std::int64_t i = 0; i < std::int64_t(moved.size()); ++i) {
      const std::size_t u = std::size_t(i);
      const Point6 q = lift(moved[u], source_colors[u]);
      tree.knnSearch(q.data(), 1, &nearest[u], &nearest_d2[u]);
    }
    pairs.clear();
    for (Index i = 0; i < moved.size(); ++i)
      if (nearest_d2[i] <= max_d2) pairs.push_back({i, nearest[i], nearest_d2[i]});
  };
  detail::IcpLoopResult loop =
      detail::run_icp(source_points, target_points, {}, initial, IcpMetric::PointToPoint,
                      options.trim_fraction, options.convergence, find);
  double sum = 0;
  for (const auto& p : loop.pairs)
    sum += (source_colors[p.source] - target_colors[p.target]).squaredNorm();
  loop.registration.color_rmse =
      loop.pairs.empty() ? 0.0 : std::sqrt(sum / double(loop.pairs.size()));
  return loop.registration;
}

}  // namespace scanmend
