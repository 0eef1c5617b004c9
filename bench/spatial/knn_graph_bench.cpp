// kd-tree construction and the k = 16 kNN graph on the 1M-point benchmark surface.
// Argument: OpenMP thread count.

#include <benchmark/benchmark.h>
#include <omp.h>

#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"
#include "surface_sample.h"

namespace scanmend {
namespace {

const bench::SurfaceSample& input() {
  static const bench::SurfaceSample sample = bench::sample_benchmark_surface();
  return sample;
}

void BM_KdTreeBuild(benchmark::State& state) {
  const auto& points = input().cloud.positions;
  for (auto _ : state) {
    KdTree tree(points);
    benchmark::DoNotOptimize(tree.size());
  }
  state.SetLabel(input().source);
  state.SetItemsProcessed(std::int64_t(state.iterations() * points.size()));
}

void BM_KnnGraph16(benchmark::State& state) {
  omp_set_num_threads(int(state.range(0)));
  const auto& points = input().cloud.positions;
  const KdTree tree(points);
  for (auto _ : state) {
    const KnnGraph graph = build_knn_graph(tree, 16);
    benchmark::DoNotOptimize(graph.indices.data());
  }
  state.SetLabel(input().source);
  state.SetItemsProcessed(std::int64_t(state.iterations() * points.size()));
}

// Queries in file order rather than the tree's leaf order: what leaf_order() buys.
void BM_KnnQueriesFileOrder16(benchmark::State& state) {
  omp_set_num_threads(int(state.range(0)));
  const auto& points = input().cloud.positions;
  const KdTree tree(points);
  std::vector<Index> idx(points.size() * 17);
  std::vector<float> d2(points.size() * 17);
  for (auto _ : state) {
#pragma omp parallel for schedule(dynamic, 512)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(points.size()); ++i)
      tree.knn(points[std::size_t(i)], 17, &idx[std::size_t(i) * 17], &d2[std::size_t(i) * 17]);
    benchmark::DoNotOptimize(idx.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * points.size()));
}

void BM_Spacing(benchmark::State& state) {
  const KdTree tree(input().cloud.positions);
  for (auto _ : state) {
    const SpacingStats s = estimate_spacing(tree);
    benchmark::DoNotOptimize(s.median_kth);
    state.counters["median_kth"] = s.median_kth;
    state.counters["mean_nn"] = s.mean_nn;
  }
}

BENCHMARK(BM_KdTreeBuild)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_KnnGraph16)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_KnnQueriesFileOrder16)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_Spacing)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
