#include "icp_loop.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "scanmend/align/rigid_transform.h"
#include "scanmend/core/error.h"

namespace scanmend::detail {
namespace {

// Trimmed ICP: keep the closest ceil(fraction · n) pairs (ties by source index, so the choice is
// deterministic), then restore source order.
void trim(std::vector<Correspondence>& pairs, float fraction) {
  if (fraction >= 1.f || pairs.empty()) return;
  const std::size_t keep =
      std::max<std::size_t>(1, std::size_t(std::ceil(double(fraction) * double(pairs.size()))));
  if (keep >= pairs.size()) return;
  auto closer = [](const Correspondence& a, const Correspondence& b) {
    return a.sq_distance < b.sq_distance || (a.sq_distance == b.sq_distance && a.source < b.source);
  };
  std::nth_element(pairs.begin(), pairs.begin() + std::ptrdiff_t(keep), pairs.end(), closer);
  pairs.resize(keep);
  std::sort(pairs.begin(), pairs.end(),
            [](const Correspondence& a, const Correspondence& b) { return a.source < b.source; });
}

Vec3f apply(const Eigen::Matrix4d& T, const Vec3f& p) {
  return (T.topLeftCorner<3, 3>() * p.cast<double>() + T.topRightCorner<3, 1>()).cast<float>();
}

// Point-to-plane step linearized about the centroid c of the moved source (better conditioned
// than about the origin): minimize Σ ((s + ω × (s − c) + t − q) · n)² over (ω, t).
Eigen::Matrix4d point_to_plane_step(std::span<const Vec3f> moved, std::span<const Vec3f> target,
                                    std::span<const Vec3f> normals,
                                    const std::vector<Correspondence>& pairs) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pairs)
    c += moved[p.source].cast<double>();
  c /= double(pairs.size());
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& p : pairs) {
    const Eigen::Vector3d s = moved[p.source].cast<double>() - c;
    const Eigen::Vector3d q = target[p.target].cast<double>() - c;
    const Eigen::Vector3d n = normals[p.target].cast<double>();
    Eigen::Matrix<double, 6, 1> J;
    J << s.cross(n), n;
    const double r = (s - q).dot(n);
    A += J * J.transpose();
    b -= J * r;
  }
  // A flat or cylindrical band leaves sliding motions unconstrained (A singular): a tiny ridge
  // keeps those components at zero instead of letting round-off pick them.
  A.diagonal().array() += 1e-9 * A.trace() + 1e-300;
  const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
  Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d w = x.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d R = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
  // x ↦ R (x − c) + c + t
  step.topLeftCorner<3, 3>() = R;
  step.topRightCorner<3, 1>() = c + x.tail<3>() - R * c;
  return step;
}

}  // namespace

IcpLoopResult run_icp(std::span<const Vec3f> source, std::span<const Vec3f> target,
                      std::span<const Vec3f> target_normals, const Eigen::Matrix4f& initial,
                      IcpMetric metric, float trim_fraction, const IcpConvergence& convergence,
                      const FindCorrespondences& find) {
  SCANMEND_CHECK(metric == IcpMetric::PointToPoint || target_normals.size() == target.size(),
                 "point-to-plane ICP needs one normal per target point");
  SCANMEND_CHECK(trim_fraction > 0.f && trim_fraction <= 1.f, "trim_fraction must be in (0, 1]");
  IcpLoopResult out;
  RegistrationResult& reg = out.registration;
  Eigen::Matrix4d T = initial.cast<double>();
  if (source.empty() || target.empty()) {
    reg.transformation = initial;
    return out;
  }
  // Source scale, to make the translation part of the step criterion unit-free.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : source)
    mean += p.cast<double>();
  mean /= double(source.size());
  double scale = 0;
  for (const auto& p : source)
    scale += (p.cast<double>() - mean).squaredNorm();
  scale = std::max(std::sqrt(scale / double(source.size())), 1e-30);

  std::vector<Correspondence>& pairs = out.pairs;
  std::vector<Vec3f> moved(source.size());
  std::vector<Vec3f> from, to;
  double fitness = 0, rmse = 0;
  auto evaluate = [&] {
#pragma omp parallel for schedule(static) if (source.size() >= 4096)
    for (std::int64_t i = 0; i < std::int64_t(source.size()); ++i)
      moved[std::size_t(i)] = apply(T, source[std::size_t(i)]);
    find(moved, pairs);
    fitness = double(pairs.size()) / double(source.size());
    trim(pairs, trim_fraction);
    double sum = 0;
    for (const auto& p : pairs)
      sum += (moved[p.source] - target[p.target]).squaredNorm();
    rmse = pairs.empty() ? 0.0 : std::sqrt(sum / double(pairs.size()));
  };
  evaluate();
  for (int it = 0; it < convergence.max_iterations; ++it) {
    if (pairs.size() < 3) break;
    Eigen::Matrix4d step;
    if (metric == IcpMetric::PointToPoint) {
      from.resize(pairs.size());
      to.resize(pairs.size());
      for (std::size_t j = 0; j < pairs.size(); ++j) {
        from[j] = moved[pairs[j].source];
        to[j] = target[pairs[j].target];
      }
      step = estimate_rigid_motion(from, to);
    } else {
      step = point_to_plane_step(moved, target, target_normals, pairs);
    }
    T = step * T;
    ++reg.iterations;
    const double prev_fitness = fitness, prev_rmse = rmse;
    evaluate();
    const Eigen::Matrix3d R = step.topLeftCorner<3, 3>();
    const double angle = std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
    const double shift = step.topRightCorner<3, 1>().norm() / scale;
    const bool small_step = angle < convergence.min_step && shift < convergence.min_step;
    if (small_step || (std::abs(fitness - prev_fitness) < convergence.relative_fitness &&
                       std::abs(rmse - prev_rmse) < convergence.relative_rmse)) {
      reg.converged = true;
      break;
    }
  }
  reg.transformation = T.cast<float>();
  reg.fitness = fitness;
  reg.inlier_rmse = rmse;
  reg.correspondences = pairs.size();
  return out;
}

}  // namespace scanmend::detail
