#include "scanmend/select/parameterize_patch.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include "scanmend/core/error.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

using Vec2d = Eigen::Vector2d;

// Rotation taking unit n onto unit w by the shortest arc (Rodrigues).
Eigen::Matrix3d minimal_rotation(const Vec3d& n, const Vec3d& w) {
  const double c = n.dot(w);
  const Vec3d a = n.cross(w);
  if (c < -0.999999)
    return -Eigen::Matrix3d::Identity();  // opposite: any half-turn; rejected later
  Eigen::Matrix3d k;
  k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return Eigen::Matrix3d::Identity() + k + k * k / (1.0 + c);
}

struct Edge {
  std::size_t i, j;
  Vec2d e;  // target offset U_j − U_i in the reference plane
};

// Per-point least-squares Jacobian of the map (surface offsets a → parameter offsets b);
// returns (det, L2 stretch of its inverse). Points with a degenerate neighbourhood give (1, 1).
std::pair<double, double> jacobian_stats(std::span<const Edge> edges,
                                         const std::vector<Vec2d>& uv) {
  Eigen::Matrix2d aa = Eigen::Matrix2d::Zero(), ba = Eigen::Matrix2d::Zero();
  for (const Edge& e : edges) {
    const Vec2d b = uv[e.j] - uv[e.i];
    aa += e.e * e.e.transpose();
    ba += b * e.e.transpose();
  }
  if (std::abs(aa.determinant()) < 1e-12 * std::max(1e-30, aa.squaredNorm())) return {1.0, 1.0};
  const Eigen::Matrix2d j = ba * aa.inverse();
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(j);
  const Vec2d s = svd.singularValues();
  if (s[1] <= 1e-12) return {j.determinant(), 1e6};
  return {j.determinant(), std::sqrt(0.5 * (1.0 / (s[0] * s[0]) + 1.0 / (s[1] * s[1])))};
}

}  // namespace

std::vector<UvConstraint> project_constraints(std::span<const Vec3f> positions,
                                              std::span<const Index> indices,
                                              std::span<const std::size_t> points,
                                              const LocalFrame& frame) {
  std::vector<UvConstraint> out;
  out.reserve(points.size());
  for (std::size_t local : points) {
    SCANMEND_CHECK(local < indices.size(), "constraint outside the patch");
    const Vec3f l = frame.to_local(positions[indices[local]]);
    out.push_back({local, Eigen::Vector2f(l.x(), l.y())});
  }
  return out;
}

PatchParameterization parameterize_patch(std::span<const Vec3f> positions,
                                         std::span<const Vec3f> normals,
                                         std::span<const Index> indices, const LocalFrame& frame,
                                         std::span<const UvConstraint> fixed,
                                         const ParameterizeOptions& options) {
  const std::size_t n = indices.size();
  SCANMEND_CHECK(n >= 3, "parameterize_patch needs at least 3 points");
  SCANMEND_CHECK(normals.empty() || normals.size() == positions.size(),
                 "normals must be empty or one per point");
  PatchParameterization res;
  const Vec3d w = frame.w.cast<double>(), u = frame.u.cast<double>(), v = frame.v.cast<double>();
  std::vector<Vec3f> local_points(n);
  std::vector<Vec2d> proj(n);
  double radius = 0;
  for (std::size_t a = 0; a < n; ++a) {
    local_points[a] = positions[indices[a]];
    const Vec3f l = frame.to_local(positions[indices[a]]);
    proj[a] = Vec2d(l.x(), l.y());
    radius = std::max(radius, proj[a].norm());
    if (!normals.empty())
      res.min_normal_dot = std::min(res.min_normal_dot, normals[indices[a]].dot(frame.w));
  }
  res.relative_rms_height = radius > 0 ? float(frame.rms_height / radius) : 0.f;

  // Edges of the smoothness term: each point's kNN within the patch, laid into its tangent
  // plane at full 3-D length and carried onto the reference plane.
  const KdTree tree(local_points);
  const std::size_t k = std::min(options.neighbors + 1, n);
  std::vector<Edge> edges;
  edges.reserve(n * (k - 1));
  std::vector<std::size_t> first(n + 1, 0);
  std::vector<Neighbor> nb;
  for (std::size_t a = 0; a < n; ++a) {
    first[a] = edges.size();
    const Vec3d na = normals.empty() ? w : normals[indices[a]].cast<double>().normalized();
    const Eigen::Matrix3d rot = minimal_rotation(na, w);
    tree.knn(local_points[a], k, nb);
    for (const Neighbor& q : nb) {
      if (q.index == a) continue;
      const Vec3d d = (local_points[q.index] - local_points[a]).cast<double>();
      const Vec3d t = rot * (d - d.dot(na) * na);
      const Vec2d e2(t.dot(u), t.dot(v));
      if (e2.norm() < 1e-12 * (1 + d.norm())) continue;
      edges.push_back({a, q.index, e2 * (d.norm() / e2.norm())});
    }
  }
  first[n] = edges.size();

  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(edges.size() * 4 + n + fixed.size());
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(Eigen::Index(n), 2);
  for (const Edge& e : edges) {
    const auto i = Eigen::Index(e.i), j = Eigen::Index(e.j);
    trip.emplace_back(i, i, 1.0);
    trip.emplace_back(j, j, 1.0);
    trip.emplace_back(i, j, -1.0);
    trip.emplace_back(j, i, -1.0);
    rhs.row(i) -= e.e.transpose();
    rhs.row(j) += e.e.transpose();
  }
  for (const UvConstraint& c : fixed) {
    SCANMEND_CHECK(c.local < n, "constraint outside the patch");
    trip.emplace_back(Eigen::Index(c.local), Eigen::Index(c.local), options.constraint_weight);
    rhs.row(Eigen::Index(c.local)) += options.constraint_weight * c.uv.cast<double>().transpose();
  }
  // A weak pull toward the projection pins the translation (and keeps isolated points put);
  // with constraints given it is negligible against them.
  const double eps = fixed.empty() ? 1e-4 : 1e-8;
  for (std::size_t a = 0; a < n; ++a) {
    trip.emplace_back(Eigen::Index(a), Eigen::Index(a), eps);
    rhs.row(Eigen::Index(a)) += eps * proj[a].transpose();
  }
  const auto dim = Eigen::Index(n);
  Eigen::SparseMatrix<double> mat(dim, dim);
  mat.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(mat);
  std::vector<Vec2d> uv(n);
  if (solver.info() == Eigen::Success) {
    const Eigen::MatrixX2d sol = solver.solve(rhs);
    for (std::size_t a = 0; a < n; ++a)
      uv[a] = sol.row(Eigen::Index(a)).transpose();
  } else {
    uv = proj;  // cannot happen for a constrained SPD system; keep the projection
  }

  double sum = 0, sum_p = 0, mx = 0, mx_p = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const std::span<const Edge> es(edges.data() + first[a], first[a + 1] - first[a]);
    const auto [det, stretch] = jacobian_stats(es, uv);
    const auto [det_p, stretch_p] = jacobian_stats(es, proj);
    (void)det_p;
    if (det <= 0) ++res.flipped;
    sum += stretch, sum_p += stretch_p;
    mx = std::max(mx, stretch), mx_p = std::max(mx_p, stretch_p);
  }
  res.mean_stretch = float(sum / double(n)), res.max_stretch = float(mx);
  res.projection_mean_stretch = float(sum_p / double(n)), res.projection_max_stretch = float(mx_p);
  res.uv.resize(n);
  for (std::size_t a = 0; a < n; ++a)
    res.uv[a] = uv[a].cast<float>();

  if (res.min_normal_dot < options.min_normal_dot) {
    res.reason = "fold: the surface turns away from the reference plane (min n·w " +
                 std::to_string(res.min_normal_dot) + ")";
  } else if (res.relative_rms_height > options.max_relative_rms_height) {
    res.reason =
        "poor plane fit (rms height / radius " + std::to_string(res.relative_rms_height) + ")";
  } else if (double(res.flipped) > options.max_flipped_fraction * double(n)) {
    res.reason =
        "parameterization not injective (" + std::to_string(res.flipped) + " points flipped)";
  }
  res.valid = res.reason.empty();
  return res;
}

}  // namespace scanmend
