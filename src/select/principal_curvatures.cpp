#include "scanmend/select/principal_curvatures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Any unit vector orthogonal to the unit vector n.
Vec3f any_tangent(const Vec3f& n) {
  const Vec3f a = std::abs(n.x()) < 0.9f ? Vec3f::UnitX() : Vec3f::UnitY();
  return (a - a.dot(n) * n).normalized();
}

struct Vote {
  double angle;  // direction of T_i in the tangent frame (e1, e2)
  double c, s;   // T_i = c e1 + s e2
  double kappa;  // normal curvature along T_i (Eq. 4)
};

// Gap between two sorted angles on the circle, in [0, 2π).
double wrap_gap(double g) {
  return g < 0 ? g + kTwoPi : g;
}

// Fills `order` with the vote indices sorted by key(vote), ties by index.
template <class Key>
void sort_by_angle(const std::vector<Vote>& votes, std::vector<std::size_t>& order, Key key) {
  order.resize(votes.size());
  for (std::size_t j = 0; j < order.size(); ++j)
    order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ka = key(votes[a]), kb = key(votes[b]);
    return ka < kb || (ka == kb && a < b);
  });
}

// Eq. 2 integrated exactly for Euler's form κ(θ) = A + B cos 2θ + C sin 2θ fitted to the votes
// by weighted least squares: ∫ κ T Tᵀ dθ / 2π = A/2 I + 1/4 [[B, C], [C, −B]]. Returns false
// when the votes span fewer than three directions (the fit is then undetermined).
bool euler_fit_tensor(const std::vector<Vote>& votes, const std::vector<double>& weight,
                      Eigen::Matrix2d& M) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < votes.size(); ++j) {
    const Vote& v = votes[j];
    const Eigen::Vector3d row(1.0, v.c * v.c - v.s * v.s, 2 * v.c * v.s);
    AtA += weight[j] * row * row.transpose();
    Atb += weight[j] * v.kappa * row;
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
  // Directions clustered on fewer than three doubled angles leave AtA (nearly) singular.
  const double scale = AtA.trace();
  if (ldlt.info() != Eigen::Success ||
      !(std::abs(AtA.determinant()) > 1e-9 * scale * scale * scale))
    return false;
  const Eigen::Vector3d x = ldlt.solve(Atb);
  M << 0.5 * x(0) + 0.25 * x(1), 0.25 * x(2), 0.25 * x(2), 0.5 * x(0) - 0.25 * x(1);
  return true;
}

// Per-thread scratch of the voting.
struct VoteScratch {
  std::vector<Neighbor> nn;
  std::vector<Vote> votes;
  std::vector<std::size_t> order;
  std::vector<double> weight;
};

// Normal voting at point i from `neighbors` (nearest first; the point itself, when listed, and
// neighbours beyond the first options.k votes are skipped). Returns false when degenerate.
bool vote_at(const PointCloud& cloud, Index i, std::span<const Index> neighbors,
             const CurvatureOptions& options, VoteScratch& sc, PrincipalCurvatures& out) {
  const Vec3f& p = cloud.positions[i];
  const Vec3f np = cloud.normals[i].normalized();
  const Vec3f e1 = any_tangent(np);
  const Vec3f e2 = np.cross(e1);
  std::vector<Vote>& votes = sc.votes;
  votes.clear();
  for (Index q : neighbors) {
    if (q == i || votes.size() == options.k) continue;
    const Vec3f d = cloud.positions[q] - p;
    const Vec3f t = d - d.dot(np) * np;
    const float chord = d.norm();
    // A neighbour (nearly) on the normal line has no tangent direction to vote for.
    if (!(t.norm() > 1e-4f * chord)) continue;
    const Vec3f tu = t.normalized();
    // Eq. 5: the angle between N_p and N_q projected onto the plane Π_i = span(N_p, T_i);
    // positive when the normal turns toward q_i (convex for outward normals).
    const Vec3f& nq = cloud.normals[q];
    const double theta = std::atan2(double(nq.dot(tu)), double(nq.dot(np)));
    double ds = chord;
    if (options.arc_length == ArcLength::CircularArc && std::abs(theta) > 1e-6)
      ds = chord * (0.5 * std::abs(theta)) / std::sin(0.5 * std::abs(theta));
    const double c = tu.dot(e1), s = tu.dot(e2);
    votes.push_back({std::atan2(s, c), c, s, theta / ds});
  }
  if (votes.size() < 2) {
    out.d1[i] = e1;
    out.d2[i] = e2;
    return false;
  }
  // Weights ω_i, Σ ω_i = 2π (Eq. 6).
  const std::size_t m = votes.size();
  std::vector<double>& weight = sc.weight;
  weight.assign(m, kTwoPi / double(m));
  if (options.estimator != CurvatureEstimator::VotingUniform) {
    sort_by_angle(votes, sc.order, [](const Vote& v) { return v.angle; });
    const std::vector<std::size_t>& order = sc.order;
    for (std::size_t j = 0; j < m; ++j) {
      const double prev = votes[order[(j + m - 1) % m]].angle;
      const double next = votes[order[(j + 1) % m]].angle;
      const double here = votes[order[j]].angle;
      weight[order[j]] = 0.5 * (wrap_gap(here - prev) + wrap_gap(next - here));
    }
  }
  // M̃_p in the tangent frame: N_p is its null direction, so only the 2 × 2 block matters.
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  if (options.estimator != CurvatureEstimator::EulerFit || !euler_fit_tensor(votes, weight, M)) {
    for (std::size_t j = 0; j < m; ++j) {
      const Vote& v = votes[j];
      const double w = weight[j] * v.kappa / kTwoPi;
      M(0, 0) += w * v.c * v.c;
      M(0, 1) += w * v.c * v.s;
      M(1, 1) += w * v.s * v.s;
    }
  }
  M(1, 0) = M(0, 1);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  const double m2 = eig.eigenvalues()(0), m1 = eig.eigenvalues()(1);
  out.k1[i] = float(3.0 * m1 - m2);  // Eq. 3
  out.k2[i] = float(3.0 * m2 - m1);
  const Eigen::Vector2d v1 = eig.eigenvectors().col(1);
  out.d1[i] = (float(v1.x()) * e1 + float(v1.y()) * e2).normalized();
  out.d2[i] = np.cross(out.d1[i]);
  return true;
}

PrincipalCurvatures empty_result(std::size_t n) {
  PrincipalCurvatures out;
  out.k1.assign(n, 0.f);
  out.k2.assign(n, 0.f);
  out.d1.assign(n, Vec3f::Zero());
  out.d2.assign(n, Vec3f::Zero());
  return out;
}

}  // namespace

PrincipalCurvatures estimate_principal_curvatures(const PointCloud& cloud, const KdTree& tree,
                                                  const CurvatureOptions& options) {
  SCANMEND_CHECK(cloud.has_normals(), "normal voting needs oriented normals");
  SCANMEND_CHECK(tree.size() == cloud.size(), "the kd-tree must index cloud.positions");
  SCANMEND_CHECK(options.k >= 2, "normal voting needs at least two neighbours");
  const std::size_t n = cloud.size();
  PrincipalCurvatures out = empty_result(n);
  std::size_t degenerate = 0;
#pragma omp parallel reduction(+ : degenerate)
  {
    VoteScratch sc;
    std::vector<Index> idx;
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t ii = 0; ii < std::int64_t(n); ++ii) {
      const Index i = Index(ii);
      tree.knn(cloud.positions[i], options.k + 1, sc.nn);
      idx.resize(sc.nn.size());
      for (std::size_t j = 0; j < sc.nn.size(); ++j)
        idx[j] = sc.nn[j].index;
      degenerate += !vote_at(cloud, i, idx, options, sc, out);
    }
  }
  out.degenerate = degenerate;
  return out;
}

PrincipalCurvatures estimate_principal_curvatures(const PointCloud& cloud, const KnnGraph& graph,
                                                  const CurvatureOptions& options) {
  SCANMEND_CHECK(cloud.has_normals(), "normal voting needs oriented normals");
  SCANMEND_CHECK(graph.size() == cloud.size(), "the kNN graph must be the cloud's");
  SCANMEND_CHECK(options.k >= 2, "normal voting needs at least two neighbours");
  SCANMEND_CHECK(graph.k >= options.k, "the kNN graph has fewer neighbours than options.k");
  const std::size_t n = cloud.size();
  PrincipalCurvatures out = empty_result(n);
  std::size_t degenerate = 0;
#pragma omp parallel reduction(+ : degenerate)
  {
    VoteScratch sc;
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t ii = 0; ii < std::int64_t(n); ++ii) {
      const Index i = Index(ii);
      // A row is the query of k + 1 points without the point itself, and a k-query is the
      // prefix of a larger one (KdTree::knn breaks ties by index): the tree version's
      // neighbours, in its order.
      degenerate += !vote_at(cloud, i, graph.neighbors(i).first(options.k), options, sc, out);
    }
  }
  out.degenerate = degenerate;
  return out;
}

}  // namespace scanmend
