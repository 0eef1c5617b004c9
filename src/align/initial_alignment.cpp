#include "scanmend/align/initial_alignment.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

struct Frame {
  Eigen::Vector3d centroid;
  Eigen::Matrix3d axes;  // columns: principal axes by decreasing variance, right-handed
};

Frame principal_frame(std::span<const Vec3f> points) {
  Frame f;
  f.centroid.setZero();
  for (const auto& p : points)
    f.centroid += p.cast<double>();
  f.centroid /= double(points.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - f.centroid;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  // Eigen sorts ascending; reorder to decreasing variance.
  f.axes.col(0) = eig.eigenvectors().col(2);
  f.axes.col(1) = eig.eigenvectors().col(1);
  f.axes.col(2) = f.axes.col(0).cross(f.axes.col(1));
  return f;
}

}  // namespace

InitialAlignmentResult initial_alignment(std::span<const Vec3f> source,
                                         std::span<const Vec3f> source_normals,
                                         const KdTree& target_tree,
                                         std::span<const Vec3f> target_normals,
                                         const InitialAlignmentOptions& options) {
  const std::span<const Vec3f> target = target_tree.points();
  SCANMEND_CHECK(source.size() >= 3 && target.size() >= 3, "alignment needs 3 points a side");
  SCANMEND_CHECK(source_normals.empty() || source_normals.size() == source.size(),
                 "source normals must be empty or one per point");
  SCANMEND_CHECK(target_normals.empty() || target_normals.size() == target.size(),
                 "target normals must be empty or one per point");
  SCANMEND_CHECK(options.in_plane_rotations >= 1, "in_plane_rotations must be at least 1");
  const bool use_normals = !source_normals.empty() && !target_normals.empty();
  const Frame fs = principal_frame(source), ft = principal_frame(target);

  const std::size_t samples =
      std::min(source.size(), std::max<std::size_t>(1, options.max_samples));
  std::vector<Index> sample(samples);
  for (std::size_t j = 0; j < samples; ++j)
    sample[j] = Index(j * source.size() / samples);

  InitialAlignmentResult best;
  double best_score = std::numeric_limits<double>::infinity();
  bool best_agrees = false;
  for (int sign = 0; sign < 8; ++sign) {
    const Eigen::Vector3d d(sign & 1 ? -1 : 1, sign & 2 ? -1 : 1, sign & 4 ? -1 : 1);
    const bool mirrored = d.prod() < 0;
    if (mirrored && !options.allow_reflection) continue;
    // A sign pair on the two in-plane axes is a 180° turn, which the rotations already cover.
    if (d.x() < 0 && d.y() < 0) continue;
    for (int r = 0; r < options.in_plane_rotations; ++r) {
      const double angle = 2 * std::numbers::pi * r / options.in_plane_rotations;
      const Eigen::Matrix3d spin =
          Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d A = ft.axes * spin * d.asDiagonal() * fs.axes.transpose();
      const Eigen::Vector3d t = ft.centroid - A * fs.centroid;
      double sum = 0, agreement = 0;
      for (const Index i : sample) {
        const Vec3f p = (A * source[i].cast<double>() + t).cast<float>();
        const Neighbor nb = target_tree.nearest(p);
        sum += nb.sq_distance;
        if (use_normals)
          agreement +=
              (A * source_normals[i].cast<double>()).dot(target_normals[nb.index].cast<double>());
      }
      ++best.candidates;
      const double score = std::sqrt(sum / double(samples));
      const bool agrees = use_normals && agreement > 0;
      // Candidates whose normals agree beat any that are turned over.
      if ((agrees && !best_agrees) || (agrees == best_agrees && score < best_score)) {
        best_score = score;
        best_agrees = agrees;
        best.transformation.setIdentity();
        best.transformation.topLeftCorner<3, 3>() = A.cast<float>();
        best.transformation.topRightCorner<3, 1>() = t.cast<float>();
        best.reflected = mirrored;
      }
    }
  }
  best.rms_distance = best_score;
  best.normals_agree = best_agrees;
  return best;
}

}  // namespace scanmend
