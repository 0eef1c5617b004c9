#include "scanmend/fill/laplace_warp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "scanmend/core/error.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

using Matrix = Eigen::SparseMatrix<double>;

constexpr std::int64_t kUnconstrained = -1;

}  // namespace

struct LaplaceSolver::Impl {
  std::size_t n = 0;
  std::vector<Index> fixed;
  std::vector<Index> free;         // constrained free points, in index order
  std::vector<std::int64_t> slot;  // per point: its row in `free`, or kUnconstrained
  std::size_t unconstrained = 0;
  Matrix A;  // D − W on the free block (SPD), both triangles stored
  Matrix B;  // W from free to fixed points: b = B g
  Eigen::DiagonalPreconditioner<double> jacobi;
  double tolerance = 0;
  int max_iterations = 0;
};

LaplaceSolver::LaplaceSolver(std::span<const Vec3f> points, const KnnGraph& graph,
                             std::span<const Index> fixed, const LaplaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = points.size();
  SCANMEND_CHECK(!fixed.empty(), "a Dirichlet problem needs at least one fixed point");
  SCANMEND_CHECK(options.tolerance > 0 && options.max_iterations > 0,
                 "CG needs a positive tolerance and iteration cap");
  m.fixed.assign(fixed.begin(), fixed.end());
  std::vector<std::int64_t> fixed_slot(m.n, -1);
  for (std::size_t j = 0; j < fixed.size(); ++j) {
    SCANMEND_CHECK(fixed[j] < m.n, "fixed index out of range");
    SCANMEND_CHECK(fixed_slot[fixed[j]] < 0, "fixed indices must be distinct");
    fixed_slot[fixed[j]] = std::int64_t(j);
  }
  UmbrellaOptions umbrella = options.umbrella;
  umbrella.form = UmbrellaForm::Symmetric;
  const Eigen::SparseMatrix<double> U = umbrella_laplacian(points, graph, umbrella);

  // Free points reach the Dirichlet data only through the graph: flood from the fixed points.
  std::vector<char> reached(m.n, 0);
  std::vector<Index> stack(fixed.begin(), fixed.end());
  for (const Index f : fixed)
    reached[f] = 1;
  while (!stack.empty()) {
    const Index i = stack.back();
    stack.pop_back();
    for (Eigen::SparseMatrix<double>::InnerIterator it(U, Eigen::Index(i)); it; ++it) {
      const Index j = Index(it.row());
      if (!reached[j]) {
        reached[j] = 1;
        stack.push_back(j);
      }
    }
  }
  m.slot.assign(m.n, kUnconstrained);
  for (Index i = 0; i < m.n; ++i) {
    if (fixed_slot[i] >= 0) continue;
    if (reached[i]) {
      m.slot[i] = std::int64_t(m.free.size());
      m.free.push_back(i);
    } else {
      ++m.unconstrained;
    }
  }

  std::vector<Eigen::Triplet<double>> a, b;
  for (Eigen::Index c = 0; c < U.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(U, c); it; ++it) {
      const std::int64_t row = m.slot[std::size_t(it.row())];
      if (row < 0) continue;  // fixed or unconstrained rows are not equations
      const std::int64_t col = m.slot[std::size_t(c)];
      if (col >= 0)
        a.emplace_back(row, col, -it.value());
      else if (fixed_slot[std::size_t(c)] >= 0)
        b.emplace_back(row, fixed_slot[std::size_t(c)], it.value());
    }
  }
  const auto nf = Eigen::Index(m.free.size());
  m.A.resize(nf, nf);
  m.A.setFromTriplets(a.begin(), a.end());
  m.B.resize(nf, Eigen::Index(fixed.size()));
  m.B.setFromTriplets(b.begin(), b.end());
  m.tolerance = options.tolerance;
  m.max_iterations = options.max_iterations;
  if (nf > 0) m.jacobi.compute(m.A);
}

LaplaceSolver::~LaplaceSolver() = default;
LaplaceSolver::LaplaceSolver(LaplaceSolver&&) noexcept = default;
LaplaceSolver& LaplaceSolver::operator=(LaplaceSolver&&) noexcept = default;

std::size_t LaplaceSolver::size() const {
  return impl_->n;
}
std::size_t LaplaceSolver::fixed_count() const {
  return impl_->fixed.size();
}
std::size_t LaplaceSolver::unconstrained() const {
  return impl_->unconstrained;
}

LaplaceSolveResult LaplaceSolver::solve(const Eigen::MatrixXf& fixed_values,
                                        const Eigen::MatrixXf& initial_guess) const {
  const Impl& m = *impl_;
  SCANMEND_CHECK(fixed_values.rows() == Eigen::Index(m.fixed.size()),
                 "fixed_values needs one row per fixed point");
  const Eigen::Index cols = fixed_values.cols();
  SCANMEND_CHECK(initial_guess.size() == 0 ||
                     (initial_guess.rows() == Eigen::Index(m.n) && initial_guess.cols() == cols),
                 "initial_guess must be empty or #P × m");
  LaplaceSolveResult out;
  out.values.resize(Eigen::Index(m.n), cols);
  std::vector<int> iterations(std::size_t(cols), 0);
  std::vector<double> residuals(std::size_t(cols), 0.0);
  // One column per thread: each column's CG runs single-threaded (a column-major product is not
  // split by Eigen), so the values do not depend on the thread count, and the m = 3 columns of a
  // displacement or colour solve keep both cores busy without a barrier per CG iteration.
#pragma omp parallel for schedule(static) if (cols > 1 && m.free.size() >= 2000)
  for (Eigen::Index c = 0; c < cols; ++c) {
    const Eigen::VectorXd g = fixed_values.col(c).cast<double>();
    const double mean = g.mean();
    Eigen::VectorXd x(Eigen::Index(m.free.size()));
    if (!m.free.empty()) {
      const Eigen::VectorXd rhs = m.B * g;
      for (std::size_t r = 0; r < m.free.size(); ++r)
        x[Eigen::Index(r)] =
            initial_guess.size() ? double(initial_guess(Eigen::Index(m.free[r]), c)) : mean;
      // Eigen's own CG kernel (what ConjugateGradient::solveWithGuess runs), called directly
      // because the solver object keeps per-solve state and cannot be shared across threads.
      Eigen::Index its = m.max_iterations;
      double error = m.tolerance;
      Eigen::internal::conjugate_gradient(m.A, rhs, x, m.jacobi, its, error);
      iterations[std::size_t(c)] = int(its);
      residuals[std::size_t(c)] = error;
    }
    for (Index i = 0; i < m.n; ++i) {
      const std::int64_t s = m.slot[i];
      out.values(Eigen::Index(i), c) = s >= 0 ? float(x[s]) : float(mean);
    }
    for (std::size_t j = 0; j < m.fixed.size(); ++j)
      out.values(Eigen::Index(m.fixed[j]), c) = fixed_values(Eigen::Index(j), c);
  }
  for (Eigen::Index c = 0; c < cols; ++c) {
    out.iterations = std::max(out.iterations, iterations[std::size_t(c)]);
    out.residual = std::max(out.residual, residuals[std::size_t(c)]);
  }
  out.converged = out.residual <= m.tolerance;
  return out;
}

WarpResult warp_patch(std::span<const Vec3f> points, std::span<const Vec3f> colors,
                      std::span<const Index> band, std::span<const Vec3f> band_target_positions,
                      std::span<const Vec3f> band_target_colors, const WarpOptions& options) {
  SCANMEND_CHECK(colors.empty() || colors.size() == points.size(),
                 "colors must be empty or one per point");
  SCANMEND_CHECK(band_target_positions.size() == band.size(), "one target position per band point");
  SCANMEND_CHECK(colors.empty() || band_target_colors.size() == band.size(),
                 "a coloured patch needs one target colour per band point");
  WarpResult out;
  out.positions.assign(points.begin(), points.end());
  if (points.empty()) return out;
  const KdTree tree(points);
  const KnnGraph graph = build_knn_graph(tree, options.k);
  const LaplaceSolver solver(points, graph, band, options.laplace);
  out.unconstrained = solver.unconstrained();

  Eigen::MatrixXf fixed(Eigen::Index(band.size()), 3);
  for (std::size_t j = 0; j < band.size(); ++j)
    fixed.row(Eigen::Index(j)) = (band_target_positions[j] - points[band[j]]).transpose();
  out.geometry = solver.solve(fixed);
  for (Index i = 0; i < points.size(); ++i)
    out.positions[i] += out.geometry.values.row(Eigen::Index(i)).transpose();
  // Band points land exactly on their targets (p + (t − p) can differ from t in the last bit).
  for (std::size_t j = 0; j < band.size(); ++j)
    out.positions[band[j]] = band_target_positions[j];

  if (colors.empty()) return out;
  for (std::size_t j = 0; j < band.size(); ++j)
    fixed.row(Eigen::Index(j)) = (band_target_colors[j] - colors[band[j]]).transpose();
  out.color = solver.solve(fixed);
  out.colors.resize(points.size());
  for (Index i = 0; i < points.size(); ++i) {
    Vec3f c = colors[i] + out.color.values.row(Eigen::Index(i)).transpose();
    if (options.clamp_colors) c = c.cwiseMax(0.f).cwiseMin(1.f);
    out.colors[i] = c;
  }
  for (std::size_t j = 0; j < band.size(); ++j)
    out.colors[band[j]] = band_target_colors[j];
  return out;
}

RimTargets nearest_rim_targets(std::span<const Vec3f> points, std::span<const Index> band,
                               std::span<const Vec3f> rim_points,
                               std::span<const Vec3f> rim_colors) {
  SCANMEND_CHECK(!rim_points.empty(), "the hole rim has no points");
  SCANMEND_CHECK(rim_colors.empty() || rim_colors.size() == rim_points.size(),
                 "rim colours must be empty or one per rim point");
  const KdTree tree(rim_points);
  RimTargets out;
  out.rim_index.resize(band.size());
  out.positions.resize(band.size());
  out.distances.resize(band.size());
  if (!rim_colors.empty()) out.colors.resize(band.size());
  for (const Index b : band)
    SCANMEND_CHECK(b < points.size(), "band index out of range");
#pragma omp parallel for schedule(static) if (band.size() >= 4096)
  for (std::int64_t jj = 0; jj < std::int64_t(band.size()); ++jj) {
    const std::size_t j = std::size_t(jj);
    const Neighbor nb = tree.nearest(points[band[j]]);
    out.rim_index[j] = nb.index;
    out.positions[j] = rim_points[nb.index];
    out.distances[j] = std::sqrt(nb.sq_distance);
    if (!rim_colors.empty()) out.colors[j] = rim_colors[nb.index];
  }
  return out;
}

}  // namespace scanmend
