#include "scanmend/fill/smooth_fill.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "scanmend/fill/laplace_warp.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {
namespace {

double tps_kernel(double r2) {
  return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0;
}  // r² log r

}  // namespace

ThinPlateSpline::ThinPlateSpline(std::span<const Vec3f> local, float scale, double lambda)
    : scale_(scale > 0 ? scale : 1) {
  const std::size_t n = local.size();
  if (n == 0) {
    plane_only_ = true;
    return;
  }
  centers_.reserve(n);
  for (const Vec3f& p : local)
    centers_.emplace_back(p.x() / scale_, p.y() / scale_);
  // [K + λI  P; Pᵀ 0] [w; a] = [h; 0], the standard thin-plate system.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      a(i, j) = tps_kernel((centers_[i] - centers_[j]).squaredNorm());
    a(i, i) += lambda;
    a(i, n) = a(n, i) = 1;
    a(i, n + 1) = a(n + 1, i) = centers_[i].x();
    a(i, n + 2) = a(n + 2, i) = centers_[i].y();
    b(i) = local[i].z();
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (n >= 3 && lu.rank() == Eigen::Index(n + 3)) {
    const Eigen::VectorXd x = lu.solve(b);
    weights_ = x.head(n);
    affine_ = x.tail(3);
    return;
  }
  // Degenerate (collinear or too few points): the least-squares plane, or the mean height.
  Eigen::MatrixXd p(n, 3);
  for (std::size_t i = 0; i < n; ++i)
    p.row(i) << 1, centers_[i].x(), centers_[i].y();
  affine_ = p.colPivHouseholderQr().solve(b.head(n));
  if (!affine_.allFinite()) affine_ = Eigen::Vector3d(b.head(n).mean(), 0, 0);
  centers_.clear();
  plane_only_ = true;
}

bool ThinPlateSpline::add(const ThinPlateSpline& other) {
  if (other.empty()) return true;
  if (empty()) return *this = other, true;
  if (other.scale_ != scale_) return false;
  const Eigen::Index n = weights_.size(), m = other.weights_.size();
  Eigen::VectorXd w(n + m);
  w << weights_, other.weights_;
  weights_ = std::move(w);
  centers_.insert(centers_.end(), other.centers_.begin(), other.centers_.end());
  affine_ += other.affine_;
  plane_only_ = centers_.empty();
  return true;
}

float ThinPlateSpline::height(float x, float y) const {
  const Eigen::Vector2d q(x / scale_, y / scale_);
  double h = affine_(0) + affine_(1) * q.x() + affine_(2) * q.y();
  for (std::size_t i = 0; i < centers_.size(); ++i)
    h += weights_(Eigen::Index(i)) * tps_kernel((q - centers_[i]).squaredNorm());
  return float(h);
}

Eigen::Vector2f ThinPlateSpline::gradient(float x, float y) const {
  const Eigen::Vector2d q(x / scale_, y / scale_);
  Eigen::Vector2d g(affine_(1), affine_(2));
  for (std::size_t i = 0; i < centers_.size(); ++i) {
    const Eigen::Vector2d d = q - centers_[i];
    const double r2 = d.squaredNorm();
    if (r2 > 0) g += weights_(Eigen::Index(i)) * (std::log(r2) + 1) * d;  // ∇(½ r² log r²)
  }
  return (g / scale_).cast<float>();  // h is in world units, the argument was scaled
}

double gcv_lambda(std::span<const Vec3f> local, float scale, double min_lambda) {
  const Eigen::Index n = Eigen::Index(local.size());
  if (n < 5) return min_lambda;
  const double sc = scale > 0 ? scale : 1;
  Eigen::MatrixXd p(n, 3), k(n, n);
  Eigen::VectorXd h(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.row(i) << 1, local[std::size_t(i)].x() / sc, local[std::size_t(i)].y() / sc;
    h(i) = local[std::size_t(i)].z();
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      k(i, j) = tps_kernel((p.row(i).tail(2) - p.row(j).tail(2)).squaredNorm());
  // With w = Q2 γ (Q2 spanning the complement of the affine part, so Pᵀw = 0), the system is
  // (Q2ᵀ K Q2 + λ I) γ = Q2ᵀ h; with Q2ᵀ K Q2 = V D Vᵀ the residual h − fit = λ w has
  // norm λ ‖(D + λ)⁻¹ Vᵀ Q2ᵀ h‖.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(p);
  const Eigen::MatrixXd q2 = (qr.householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - 3);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(q2.transpose() * k * q2);
  if (eig.info() != Eigen::Success) return min_lambda;
  const Eigen::VectorXd d = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::VectorXd c = eig.eigenvectors().transpose() * (q2.transpose() * h);
  // Generalized cross-validation (Craven & Wahba): V(λ) = N ‖r‖² / tr(I − A)², with
  // r = λ w and tr(I − A) = Σ λ / (d_i + λ) (the affine part is fitted exactly).
  auto gcv = [&](double lambda) {
    const Eigen::ArrayXd f = lambda / (d.array() + lambda);
    return (f * c.array()).matrix().squaredNorm() / std::max(f.sum() * f.sum(), 1e-300);
  };
  const double lo = std::log(min_lambda),
               hi = std::log(std::max(1e3 * (d.maxCoeff() + 1), min_lambda));
  double best = lo, best_v = gcv(min_lambda);
  constexpr int kSteps = 120;
  for (int i = 1; i <= kSteps; ++i) {
    const double l = lo + (hi - lo) * i / kSteps;
    const double v = gcv(std::exp(l));
    if (v < best_v) best_v = v, best = l;
  }
  return std::exp(best);
}

HarmonicColors harmonic_colors(std::span<const Vec3f> fixed_points,
                               std::span<const Vec3f> fixed_colors,
                               std::span<const Vec3f> free_points) {
  HarmonicColors out;
  if (free_points.empty()) return out;
  if (fixed_points.empty()) {
    out.colors.assign(free_points.size(), Vec3f::Constant(0.5f));
    return out;
  }
  std::vector<Vec3f> all(fixed_points.begin(), fixed_points.end());
  all.insert(all.end(), free_points.begin(), free_points.end());
  const KdTree tree(all);
  const KnnGraph graph = build_knn_graph(tree, 8);
  std::vector<Index> fixed(fixed_points.size());
  Eigen::MatrixXf values(Eigen::Index(fixed.size()), 3);
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    fixed[i] = Index(i);
    values.row(Eigen::Index(i)) = fixed_colors[i].transpose();
  }
  const LaplaceSolver solver(all, graph, fixed);
  const LaplaceSolveResult r = solver.solve(values);
  out.iterations = r.iterations;
  out.residual = r.residual;
  out.colors.resize(free_points.size());
  for (std::size_t i = 0; i < free_points.size(); ++i)
    out.colors[i] =
        r.values.row(Eigen::Index(fixed.size() + i)).transpose().cwiseMax(0.f).cwiseMin(1.f);
  return out;
}

}  // namespace scanmend
