#include "scanmend/select/local_frame.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "scanmend/core/error.h"

namespace scanmend {

namespace {

// The PCA frame from the centre of mass `mean` (already summed over `indices`).
LocalFrame fit_around(std::span<const Vec3f> positions, std::span<const Index> indices,
                      const Vec3d& mean, const Vec3f& up) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Index i : indices) {
    const Vec3d d = positions[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= double(indices.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  LocalFrame f;
  f.origin = mean.cast<float>();
  Vec3d w = eig.eigenvectors().col(0), u = eig.eigenvectors().col(2);
  if (up.squaredNorm() > 0 && w.dot(up.cast<double>()) < 0) w = -w;
  // Fix u's sign deterministically (largest |component| positive) so that frames of
  // equal patches agree; any sign is correct, the rotation search absorbs it.
  int axis = 0;
  u.cwiseAbs().maxCoeff(&axis);
  if (u[axis] < 0) u = -u;
  const Vec3d v = w.cross(u);
  f.u = u.cast<float>();
  f.v = v.normalized().cast<float>();
  f.w = w.cast<float>();
  f.eigenvalues =
      Vec3f(float(eig.eigenvalues()[2]), float(eig.eigenvalues()[1]), float(eig.eigenvalues()[0]));
  f.rms_height = float(std::sqrt(std::max(0.0, eig.eigenvalues()[0])));
  f.count = indices.size();
  return f;
}

}  // namespace

LocalFrame fit_local_frame(std::span<const Vec3f> positions, std::span<const Index> indices,
                           const Vec3f& up) {
  SCANMEND_CHECK(indices.size() >= 3, "fit_local_frame needs at least 3 points");
  Vec3d mean = Vec3d::Zero();
  for (Index i : indices)
    mean += positions[i].cast<double>();
  mean /= double(indices.size());
  return fit_around(positions, indices, mean, up);
}

LocalFrame fit_local_frame(std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                           std::span<const Index> indices, Vec3f& mean_normal_out) {
  SCANMEND_CHECK(indices.size() >= 3, "fit_local_frame needs at least 3 points");
  SCANMEND_CHECK(normals.size() == positions.size(), "fit_local_frame: one normal per point");
  // The sums of mean_normal() and of the centre of mass, in one pass: each in its own order.
  Vec3d mean = Vec3d::Zero(), s = Vec3d::Zero();
  for (Index i : indices) {
    mean += positions[i].cast<double>();
    s += normals[i].cast<double>();
  }
  mean /= double(indices.size());
  mean_normal_out = Vec3f((s / double(indices.size())).cast<float>());
  return fit_around(positions, indices, mean, mean_normal_out);
}

LocalFrame recenter_frame(const LocalFrame& frame, const Vec3f& point) {
  LocalFrame f = frame;
  f.origin = point - (point - frame.origin).dot(frame.w) * frame.w;
  return f;
}

Vec3f mean_normal(std::span<const Vec3f> normals, std::span<const Index> indices) {
  Vec3d s = Vec3d::Zero();
  if (normals.empty()) return Vec3f::Zero();
  for (Index i : indices)
    s += normals[i].cast<double>();
  return indices.empty() ? Vec3f::Zero() : Vec3f((s / double(indices.size())).cast<float>());
}

}  // namespace scanmend
