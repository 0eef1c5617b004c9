// PCA normals, MST orientation, and the whole normals pipeline (tree, k = 16 graph, normals,
// orientation with k = 10) on the 1M-point benchmark surface. Argument: OpenMP thread count.

#include <benchmark/benchmark.h>
#include <omp.h>

#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "surface_sample.h"

namespace scanmend {
namespace {

struct Prepared {
  bench::SurfaceSample sample;
  std::unique_ptr<KdTree> tree;
  KnnGraph graph;
  std::vector<Vec3f> normals;  // unoriented PCA normals
};

const Prepared& prepared() {
  static const Prepared p = [] {
    Prepared q;
    q.sample = bench::sample_benchmark_surface();
    q.tree = std::make_unique<KdTree>(q.sample.cloud.positions);
    q.graph = build_knn_graph(*q.tree, 16);
    q.normals = estimate_normals(q.sample.cloud, q.graph).normals;
    return q;
  }();
  return p;
}

void BM_Normals16(benchmark::State& state) {
  const Prepared& p = prepared();
  omp_set_num_threads(int(state.range(0)));
  for (auto _ : state) {
    const auto result = estimate_normals(p.sample.cloud, p.graph);
    benchmark::DoNotOptimize(result.normals.data());
  }
  state.SetLabel(p.sample.source);
  state.SetItemsProcessed(std::int64_t(state.iterations() * p.sample.cloud.size()));
}

void BM_OrientMst10(benchmark::State& state) {
  const Prepared& p = prepared();
  omp_set_num_threads(int(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<Vec3f> normals = p.normals;
    state.ResumeTiming();
    const auto result = orient_normals_mst(p.sample.cloud, p.graph, normals);
    benchmark::DoNotOptimize(normals.data());
    state.counters["components"] = double(result.components);
  }
  state.SetLabel(p.sample.source);
  state.SetItemsProcessed(std::int64_t(state.iterations() * p.sample.cloud.size()));
}

// What `scanmend normals` does after reading: the comparison with Open3D's estimate_normals
// plus orient_normals_consistent_tangent_plane.
void BM_NormalsPipeline(benchmark::State& state) {
  const Prepared& p = prepared();
  omp_set_num_threads(int(state.range(0)));
  for (auto _ : state) {
    const KdTree tree(p.sample.cloud.positions);
    const KnnGraph graph = build_knn_graph(tree, 16);
    auto result = estimate_normals(p.sample.cloud, graph);
    orient_normals_mst(p.sample.cloud, graph, result.normals);
    benchmark::DoNotOptimize(result.normals.data());
  }
  state.SetLabel(p.sample.source);
  state.SetItemsProcessed(std::int64_t(state.iterations() * p.sample.cloud.size()));
}

// The same on the points in random order: the cost of an incoherent file.
void BM_NormalsPipelineShuffled(benchmark::State& state) {
  static const PointCloud shuffled = [] {
    PointCloud c = prepared().sample.cloud;
    bench::shuffle_points(c);
    return c;
  }();
  omp_set_num_threads(int(state.range(0)));
  for (auto _ : state) {
    const KdTree tree(shuffled.positions);
    const KnnGraph graph = build_knn_graph(tree, 16);
    auto result = estimate_normals(shuffled, graph);
    orient_normals_mst(shuffled, graph, result.normals);
    benchmark::DoNotOptimize(result.normals.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * shuffled.size()));
}

BENCHMARK(BM_Normals16)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_OrientMst10)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_NormalsPipeline)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_NormalsPipelineShuffled)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
