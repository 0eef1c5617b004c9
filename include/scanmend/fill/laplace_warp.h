#pragma once
// The Poisson warp of paper §6.2–6.3. With the copied patch as guidance function g, the
// correction f̃ = f − g solves the Laplace equation ∇²f̃ = 0 with Dirichlet values on the
// patch's rim band (Eq. 15): there f̃ = target − copy, so the warped copy meets the hole's rim
// exactly while its interior keeps the copy's detail. Geometry (a displacement, 3 columns) and
// colour (a correction, 3 columns) are solved separately on the same operator.
//
// Discretization: the symmetric form of the umbrella operator (umbrella_laplacian.h) on a kNN
// graph; the free block D − W is SPD and solved by conjugate gradients with a diagonal (Jacobi)
// preconditioner, in double. The operator and preconditioner are set up once (LaplaceSolver) and
// reused for every right-hand side, in the manner of libigl's min_quad_with_fixed.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "scanmend/core/types.h"
#include "scanmend/fill/umbrella_laplacian.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {

struct LaplaceOptions {
  UmbrellaOptions umbrella;   ///< the operator (its form is always made Symmetric)
  double tolerance = 1e-6;    ///< CG stops at |b − A x| ≤ tolerance · |b|, per column
  int max_iterations = 2000;  ///< CG iteration cap per column
};

struct LaplaceSolveResult {
  /// #P × m: the fixed values on fixed points, the harmonic interpolation elsewhere.
  Eigen::MatrixXf values;
  int iterations = 0;     ///< CG iterations, the maximum over the m columns
  double residual = 0;    ///< relative residual |b − A x| / |b|, the maximum over the columns
  bool converged = true;  ///< every column reached the tolerance
};

/// Dirichlet Laplace solves on a fixed point set, graph and set of fixed points.
class LaplaceSolver {
 public:
  /// @param[in] points  #P points
  /// @param[in] graph   kNN graph of `points`
  /// @param[in] fixed   #F distinct indices into points: the Dirichlet (rim band) points
  /// @param[in] options operator and CG settings
  /// Free points in a graph component without a fixed point have no Dirichlet data; they are
  /// left out of the system and get the mean of the fixed values (`unconstrained()` counts them).
  LaplaceSolver(std::span<const Vec3f> points, const KnnGraph& graph, std::span<const Index> fixed,
                const LaplaceOptions& options = {});
  ~LaplaceSolver();
  LaplaceSolver(LaplaceSolver&&) noexcept;
  LaplaceSolver& operator=(LaplaceSolver&&) noexcept;

  /// Solves for m functions at once.
  /// @param[in] fixed_values   #F × m values at `fixed` (in the constructor's order)
  /// @param[in] initial_guess  empty, or #P × m values whose free rows start CG (a warm start
  ///                           from a previous solve); empty starts from each column's mean of
  ///                           the fixed values, which makes a constant boundary exact
  ///                           (0 iterations)
  /// Deterministic whatever the thread count.
  LaplaceSolveResult solve(const Eigen::MatrixXf& fixed_values,
                           const Eigen::MatrixXf& initial_guess = Eigen::MatrixXf()) const;

  std::size_t size() const;           ///< #P
  std::size_t fixed_count() const;    ///< #F
  std::size_t unconstrained() const;  ///< free points without a path to a fixed point

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct WarpOptions {
  std::size_t k = 8;  ///< neighbours of the patch's kNN graph
  LaplaceOptions laplace;
  bool clamp_colors = true;  ///< clamp corrected colours to [0, 1]
};

struct WarpResult {
  std::vector<Vec3f> positions;   ///< #P warped positions (band points land on their targets)
  std::vector<Vec3f> colors;      ///< #P corrected colours, or empty without colours
  LaplaceSolveResult geometry;    ///< the displacement solve (values #P × 3)
  LaplaceSolveResult color;       ///< the colour-correction solve (values #P × 3, or empty)
  std::size_t unconstrained = 0;  ///< patch points with no graph path to the band
};

/// Warps a copied, aligned patch onto the hole's rim (geometry first, then colour).
/// @param[in] points                 #P copied patch points, already rigidly aligned
/// @param[in] colors                 empty or #P copied colours
/// @param[in] band                   #B distinct indices into points: the copy's rim band
/// @param[in] band_target_positions  #B positions the band points must reach (for example
///                                   nearest_rim_targets); their displacement is the Dirichlet
///                                   value of the geometry solve
/// @param[in] band_target_colors     empty, or #B colours the band must take (required when
///                                   `colors` is given)
/// The kNN graph is built on the copied positions: the copy's own neighbourhoods carry its
/// detail, and the warp is smooth enough not to change them.
WarpResult warp_patch(std::span<const Vec3f> points, std::span<const Vec3f> colors,
                      std::span<const Index> band, std::span<const Vec3f> band_target_positions,
                      std::span<const Vec3f> band_target_colors, const WarpOptions& options = {});

/// The Dirichlet targets of §6.3: each band point mapped to its nearest rim point of the hole.
struct RimTargets {
  std::vector<Index> rim_index;  ///< #B index into rim_points of each band point's partner
  std::vector<Vec3f> positions;  ///< #B partner positions
  std::vector<Vec3f> colors;     ///< #B partner colours, or empty without rim colours
  std::vector<float> distances;  ///< #B distances to the partner
};

/// @param[in] points      #P copied patch points
/// @param[in] band        #B indices into points
/// @param[in] rim_points  #R hole rim (band) points of the target, #R ≥ 1
/// @param[in] rim_colors  empty or #R colours
RimTargets nearest_rim_targets(std::span<const Vec3f> points, std::span<const Index> band,
                               std::span<const Vec3f> rim_points,
                               std::span<const Vec3f> rim_colors = {});

}  // namespace scanmend
