#include "scanmend/align/rigid_transform.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "scanmend/core/error.h"

namespace scanmend {

Eigen::Matrix4d estimate_rigid_motion(std::span<const Vec3f> source, std::span<const Vec3f> target,
                                      std::span<const double> weights) {
  SCANMEND_CHECK(source.size() == target.size(), "source and target must pair up");
  SCANMEND_CHECK(weights.empty() || weights.size() == source.size(),
                 "weights must be empty or one per pair");
  const std::size_t n = source.size();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  if (n < 3) return T;
  // Sequential sums in double: deterministic and exact enough for 10^6 pairs.
  double wsum = 0;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    wsum += w;
    cs += w * source[i].cast<double>();
    ct += w * target[i].cast<double>();
  }
  if (!(wsum > 0)) return T;
  cs /= wsum;
  ct /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    H += w * (source[i].cast<double>() - cs) * (target[i].cast<double>() - ct).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  // Force det R = +1: the least-squares reflection is never wanted here (Umeyama's correction).
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = ct - R * cs;
  return T;
}

std::vector<Vec3f> transform_points(const Eigen::Matrix4f& transform,
                                    std::span<const Vec3f> points) {
  std::vector<Vec3f> out(points.size());
  const Eigen::Matrix3f A = transform.topLeftCorner<3, 3>();
  const Vec3f t = transform.topRightCorner<3, 1>();
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = A * points[i] + t;
  return out;
}

std::vector<Vec3f> transform_normals(const Eigen::Matrix4f& transform,
                                     std::span<const Vec3f> normals) {
  std::vector<Vec3f> out(normals.size());
  const Eigen::Matrix3f A = transform.topLeftCorner<3, 3>();
  for (std::size_t i = 0; i < normals.size(); ++i)
    out[i] = (A * normals[i]).normalized();
  return out;
}

Eigen::Matrix4f mirror_transform(const Vec3f& point, const Vec3f& normal) {
  const Vec3f n = normal.normalized();
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  const Eigen::Matrix3f A = Eigen::Matrix3f::Identity() - 2.f * n * n.transpose();
  T.topLeftCorner<3, 3>() = A;
  T.topRightCorner<3, 1>() = point - A * point;
  return T;
}

}  // namespace scanmend
