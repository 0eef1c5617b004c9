// The Laplace warp on ~5k and ~50k points (a jittered-grid disc, rim band of 3 spacings): the
// precompute (graph, operator, preconditioner), one 3-column solve, and warp_patch end to end.
// Counters: CG iterations (max over columns), relative residual.
#include <cmath>
#include <map>
#include <random>

#include <benchmark/benchmark.h>

#include "scanmend/fill/laplace_warp.h"
#include "scanmend/spatial/kd_tree.h"

namespace scanmend {
namespace {

struct Patch {
  std::vector<Vec3f> points, colors, targets, target_colors;
  std::vector<Index> band;
};

// About `n` points on the unit disc (50 335 for n = 50 000).
const Patch& patch(std::int64_t n) {
  static std::map<std::int64_t, Patch> cache;
  auto [it, inserted] = cache.try_emplace(n);
  if (!inserted) return it->second;
  it->second = [n] {
    Patch p;
    const float h = 0.0079f * std::sqrt(50000.f / float(n));
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-0.15f, 0.15f);
    const int m = int(1.f / h) + 1;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j) {
        const Vec3f q(h * (float(i) + u(rng)), h * (float(j) + u(rng)), 0);
        if (q.norm() >= 1.f) continue;
        p.points.push_back(q + Vec3f(0, 0, 0.02f * std::sin(20 * q.x()) * std::cos(17 * q.y())));
        p.colors.emplace_back(0.5f, 0.4f + 0.2f * q.x(), 0.3f);
      }
    for (Index i = 0; i < p.points.size(); ++i) {
      const Vec3f& q = p.points[i];
      if (q.head<2>().norm() < 1.f - 3 * h) continue;
      p.band.push_back(i);
      const float a = std::atan2(q.y(), q.x());
      p.targets.push_back(q + Vec3f(0.01f * std::cos(3 * a), 0, 0.02f * std::sin(2 * a)));
      p.target_colors.push_back(p.colors[i] + Vec3f(0.05f * std::sin(a), 0, 0));
    }
    return p;
  }();
  return it->second;
}

void BM_LaplacePrecompute(benchmark::State& state) {
  const Patch& p = patch(state.range(0));
  const KdTree tree(p.points);
  const KnnGraph graph = build_knn_graph(tree, 8);
  for (auto _ : state) {
    LaplaceSolver solver(p.points, graph, p.band);
    benchmark::DoNotOptimize(solver.size());
  }
  state.counters["points"] = double(p.points.size());
  state.counters["band"] = double(p.band.size());
}
BENCHMARK(BM_LaplacePrecompute)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_LaplaceSolve3(benchmark::State& state) {
  const Patch& p = patch(state.range(0));
  const KdTree tree(p.points);
  const LaplaceSolver solver(p.points, build_knn_graph(tree, 8), p.band);
  Eigen::MatrixXf fixed(Eigen::Index(p.band.size()), 3);
  for (std::size_t j = 0; j < p.band.size(); ++j)
    fixed.row(Eigen::Index(j)) = (p.targets[j] - p.points[p.band[j]]).transpose();
  LaplaceSolveResult r;
  for (auto _ : state)
    benchmark::DoNotOptimize(r = solver.solve(fixed));
  state.counters["points"] = double(p.points.size());
  state.counters["iterations"] = r.iterations;
  state.counters["residual"] = r.residual;
}
BENCHMARK(BM_LaplaceSolve3)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_WarpPatch(benchmark::State& state) {
  const Patch& p = patch(state.range(0));
  WarpResult w;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        w = warp_patch(p.points, p.colors, p.band, p.targets, p.target_colors));
  state.counters["points"] = double(p.points.size());
  state.counters["geometry_iterations"] = w.geometry.iterations;
  state.counters["color_iterations"] = w.color.iterations;
}
BENCHMARK(BM_WarpPatch)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
